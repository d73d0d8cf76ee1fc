#pragma once
// Sweep measurements, each a `flm-cosim sweep` child process on one of the paper's systems: throughput
// (runs per second) with a plant solver and a number of jobs; the resident memory after two numbers of
// finished runs of a huge grid (stopped with SIGTERM: the sweep would take hours); and the peak memory
// of one long run.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "flm/bench/child_process.hpp"

namespace flm::bench {

/// What every sweep of the bench shares.
struct sweep_setup {
    std::filesystem::path flm_cosim;
    std::filesystem::path system;     ///< e.g. <ssp-dir>/LQR_L050_nodist.ssp
    std::filesystem::path scratch;    ///< a folder per sweep is made in it
    std::vector<std::string> options; ///< more sweep options (--set plant.solver=..., --stop-time ...)
};

struct sweep_timing {
    std::size_t runs = 0;
    std::size_t jobs = 1;
    child_result child;
    [[nodiscard]] double runs_per_second() const {
        return child.seconds > 0 ? static_cast<double>(runs) / child.seconds : 0.0;
    }
};

/// A sweep of `runs` lengths (plant.L from 0.3 to 1.2 m) with `jobs` threads, to its end.
[[nodiscard]] sweep_timing time_sweep(const sweep_setup& s, std::size_t runs, std::size_t jobs,
                                      const std::string& name);

struct sweep_memory {
    std::size_t first = 0;   ///< finished runs at the first reading
    std::size_t second = 0;  ///< ... and at the second
    long long first_kib = 0; ///< resident set size then
    long long second_kib = 0;
    bool reached = false; ///< both readings were taken (else the sweep ended or failed first)
    child_result child;   ///< after the SIGTERM
};

/// Starts a sweep of a `points`-point grid, reads its resident set size when `first` and then `second`
/// rows are in its sweep.partial.csv, and stops it with SIGTERM.
[[nodiscard]] sweep_memory measure_sweep_memory(const sweep_setup& s, std::size_t points, std::size_t first,
                                                std::size_t second, std::size_t jobs);

/// One run (a one-point sweep) to its end; max_rss_kib is the child's own peak (VmHWM, polled every 10 ms).
[[nodiscard]] child_result one_run(const sweep_setup& s, const std::string& name);

} // namespace flm::bench
