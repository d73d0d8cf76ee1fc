#include "flm/bench/dahlquist_yardstick.hpp"

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "flm/bench/child_process.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/number_format.hpp"

namespace flm::bench {

namespace fs = std::filesystem;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

long long lines_of(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return static_cast<long long>(
        std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n'));
}

void check(const child_result& r, const fs::path& program, const fs::path& log) {
    if (r.exit_code != 0)
        throw master::error(master::errc::model_error, program.string() + " failed (exit " +
                                                           std::to_string(r.exit_code) + "):\n" +
                                                           tail_of(log, 8));
}

} // namespace

yardstick_result measure_dahlquist_yardstick(const fs::path& cosim, const fs::path& c_loop,
                                             const fs::path& fmu, const fs::path& scratch, long long steps,
                                             int repeat) {
    // The C loop loads the very binary that flm-cosim extracts from the FMU.
    const master::extracted_archive extracted(fmu, "modelDescription.xml");
    const fs::path so = extracted.root() / "binaries" / "linux64" / "dahlquist.so";
    const std::string h = "0.001";
    const std::string stop = master::format_real(static_cast<double>(steps) / 1000.0);
    const fs::path sim_csv = scratch / "yardstick_simulate.csv", loop_csv = scratch / "yardstick_loop.csv";
    const fs::path sim_log = scratch / "yardstick_simulate.log";
    std::vector<double> sim_wall, sim_cpu, loop_wall, loop_cpu;
    for (int i = 0; i < repeat; ++i) {
        std::error_code ec;
        fs::remove(loop_csv, ec);
        const auto l = run_timed(c_loop, {so.string(), std::to_string(steps), h}, loop_csv);
        check(l, c_loop, loop_csv);
        const auto s = run_timed(cosim,
                                 {"simulate", fmu.string(), "--stop-time", stop, "--step-size", h,
                                  "--output-file", sim_csv.string()},
                                 sim_log);
        check(s, cosim, sim_log);
        loop_wall.push_back(l.seconds);
        loop_cpu.push_back(l.cpu_seconds);
        sim_wall.push_back(s.seconds);
        sim_cpu.push_back(s.cpu_seconds);
    }
    if (lines_of(sim_csv) != steps + 2 || lines_of(loop_csv) != steps + 2)
        throw master::error(master::errc::model_error, "yardstick: expected " + std::to_string(steps + 2) +
                                                           " lines from both programs, got " +
                                                           std::to_string(lines_of(sim_csv)) + " and " +
                                                           std::to_string(lines_of(loop_csv)));
    yardstick_result r;
    r.steps = steps;
    r.simulate_seconds = median(sim_wall);
    r.simulate_cpu_seconds = median(sim_cpu);
    r.loop_seconds = median(loop_wall);
    r.loop_cpu_seconds = median(loop_cpu);
    return r;
}

} // namespace flm::bench
