#pragma once
// Peak memory of a null-FMU run: constant in run length when nothing accumulates per step.

#include <filesystem>

#include "flm/bench/null_loop.hpp"

namespace flm::bench {

struct memory_result {
    long long steps = 0;
    long long samples = 0;
    long long peak_kib = 0;      ///< peak RSS during the run (since the reset), KiB
    bool peak_was_reset = false; ///< false: peak_kib is the process's peak so far
    double seconds = 0.0;
};

/// Resets the peak RSS, runs the null loop with `options`, and reads the peak RSS.
memory_result measure_peak(const null_loop& loop, const loop_options& options);

/// The long run of the memory target: `steps` steps recording every `record_every`-th step to `csv_file`
/// (removed afterwards).
memory_result measure_long_run(const null_loop& loop, long long steps, long long record_every,
                               const std::filesystem::path& csv_file);

} // namespace flm::bench
