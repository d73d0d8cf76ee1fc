#include "flm/bench/csv_rows.hpp"

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <string>
#include <unistd.h>
#include <vector>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/observers.hpp"

namespace flm::bench {

namespace {

double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

csv_rows_result per_row(long long rows, double cpu_seconds, std::chrono::steady_clock::duration wall) {
    csv_rows_result r;
    r.rows = rows;
    r.cpu_ns_per_row = 1e9 * cpu_seconds / static_cast<double>(rows);
    r.wall_ns_per_row = std::chrono::duration<double, std::nano>(wall).count() / static_cast<double>(rows);
    return r;
}

} // namespace

csv_rows_result measure_csv_rows(const std::filesystem::path& file, long long rows) {
    master::csv_writer csv(file);
    csv.started({"x"}, 0.0, static_cast<double>(rows) * 1e-3);
    std::vector<master::value> sample(1);
    double x = 1.0;
    const double cpu0 = thread_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < rows; ++k) {
        sample[0] = x;
        csv.sample(static_cast<double>(k) / 1000.0, sample); // t_k = k/N, as the algorithm's time
        x *= 0.999;
    }
    const auto t1 = std::chrono::steady_clock::now();
    const double cpu1 = thread_cpu_seconds();
    csv.finished();
    return per_row(rows, cpu1 - cpu0, t1 - t0);
}

csv_rows_result measure_format_floor(const std::filesystem::path& file, long long rows) {
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
        throw master::error(master::errc::io_error, file.string() + ": " + std::strerror(errno));
    std::vector<char> buffer(1 << 16);
    std::size_t used = 0;
    bool ok = true;
    auto flush = [&] {
        ok = ok && ::write(fd, buffer.data(), used) == static_cast<ssize_t>(used);
        used = 0;
    };
    double x = 1.0;
    const double cpu0 = thread_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < rows; ++k) {
        if (buffer.size() - used < 2 * master::max_real_chars + 2)
            flush();
        char* p = buffer.data() + used;
        p = std::to_chars(p, p + master::max_real_chars, static_cast<double>(k) / 1000.0).ptr;
        *p++ = ',';
        p = std::to_chars(p, p + master::max_real_chars, x).ptr;
        *p++ = '\n';
        used = static_cast<std::size_t>(p - buffer.data());
        x *= 0.999;
    }
    const auto t1 = std::chrono::steady_clock::now();
    const double cpu1 = thread_cpu_seconds();
    flush();
    ::close(fd);
    if (!ok)
        throw master::error(master::errc::io_error, file.string() + ": cannot write");
    return per_row(rows, cpu1 - cpu0, t1 - t0);
}

} // namespace flm::bench
