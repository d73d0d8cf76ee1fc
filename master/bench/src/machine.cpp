#include "flm/bench/machine.hpp"

#include <ctime>
#include <fstream>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

namespace flm::bench {

namespace {

std::string first_line_with(const char* file, const std::string& key) {
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key, 0) == 0)
            return line;
    return {};
}

std::string after_colon(const std::string& line) {
    const auto colon = line.find(':');
    if (colon == std::string::npos)
        return {};
    const auto begin = line.find_first_not_of(" \t", colon + 1);
    return begin == std::string::npos ? std::string() : line.substr(begin);
}

} // namespace

std::string machine_description() {
    std::ostringstream s;
    const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    s << (cpus > 0 ? std::to_string(cpus) : std::string("unknown")) << " CPUs (nproc), ";
    const std::string model = after_colon(first_line_with("/proc/cpuinfo", "model name"));
    s << (model.empty() ? std::string("unknown CPU") : model) << ", load average ";
    std::ifstream load("/proc/loadavg");
    double l1 = 0, l5 = 0, l15 = 0;
    if (load >> l1 >> l5 >> l15)
        s << l1 << " " << l5 << " " << l15;
    else
        s << "unknown";
    return s.str();
}

long long peak_rss_kib() {
    const std::string line = first_line_with("/proc/self/status", "VmHWM:");
    if (!line.empty()) {
        std::istringstream in(after_colon(line));
        long long kib = 0;
        if (in >> kib)
            return kib;
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss; // KiB on Linux
}

bool reset_peak_rss() {
    std::ofstream out("/proc/self/clear_refs");
    if (!out)
        return false;
    out << "5";
    out.flush();
    return static_cast<bool>(out);
}

double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

} // namespace flm::bench
