#pragma once
// The whole-process yardstick: `flm-cosim simulate` of the dahlquist fixture FMU (x' = -k x, one
// explicit Euler step per fmi2DoStep), every step recorded to CSV, against a plain C program
// (master/bench/c_loop/dahlquist_loop.c) that dlopens the same binary, calls fmi2DoStep and
// fmi2GetReal every step and prints each row with printf("%.16g"). Both run as child processes,
// start-up (and for flm-cosim the FMU's extraction and XML) included.

#include <filesystem>

namespace flm::bench {

struct yardstick_result {
    long long steps = 0;
    double simulate_seconds = 0.0;     ///< median wall time of flm-cosim simulate
    double simulate_cpu_seconds = 0.0; ///< median CPU time (user + system)
    double loop_seconds = 0.0;         ///< the C loop, the same
    double loop_cpu_seconds = 0.0;
    double wall_ratio() const { return loop_seconds > 0 ? simulate_seconds / loop_seconds : 0.0; }
    double cpu_ratio() const { return loop_cpu_seconds > 0 ? simulate_cpu_seconds / loop_cpu_seconds : 0.0; }
};

/// Runs each program `repeat` times (alternating) with `steps` steps of 1e-3 s, the files in
/// `scratch`. `cosim` is flm-cosim, `c_loop` the C program, `fmu` the dahlquist fixture. Throws
/// master::error when a run fails or the two outputs do not have the same number of rows.
yardstick_result measure_dahlquist_yardstick(const std::filesystem::path& cosim,
                                             const std::filesystem::path& c_loop,
                                             const std::filesystem::path& fmu,
                                             const std::filesystem::path& scratch, long long steps,
                                             int repeat);

} // namespace flm::bench
