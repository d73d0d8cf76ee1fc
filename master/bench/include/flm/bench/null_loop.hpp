#pragma once
// The master-overhead loop: two instances of the null FMU (tests/fixtures/null_fmu), each output
// y1..y4 of one connected to the input u1..u4 of the other (4 reals each way, 8 transfers per
// step), stepped by fixed_step_algorithm with an observer. The null FMU does no work, so the time
// per step is the master's own cost: transfer sweep, do_step calls, recording.

#include <filesystem>
#include <memory>

#include "flm/master/slave.hpp"

namespace flm::bench {

/// Where the recorded samples go.
enum class sink {
    none,   ///< no observer
    memory, ///< master::memory_recorder
    csv,    ///< master::csv_writer to a file
};

struct loop_options {
    long long steps = 1'000'000;
    long long record_every = 20; ///< record every n-th step (output_interval = n h)
    sink kind = sink::memory;
    std::filesystem::path csv_file; ///< for sink::csv
    double step_size = 1e-3;
};

struct loop_result {
    long long steps = 0;
    long long samples = 0;    ///< samples the observer received
    double seconds = 0.0;     ///< wall time of fixed_step_algorithm::run()
    double cpu_seconds = 0.0; ///< CPU time of this thread over the same span
    double ns_per_step() const { return steps > 0 ? 1e9 * seconds / static_cast<double>(steps) : 0.0; }
    double cpu_ns_per_step() const {
        return steps > 0 ? 1e9 * cpu_seconds / static_cast<double>(steps) : 0.0;
    }
};

/// The null FMU, extracted and loaded once; every run() makes two fresh instances of it.
class null_loop {
public:
    /// Throws master::error (bad_archive, bad_model_description, dl_load_error) naming the file, and
    /// error(bad_model_description) when the FMU lacks the variables u1..u4, y1..y4.
    explicit null_loop(const std::filesystem::path& null_fmu);

    /// Instantiates two instances (outside the timed span) and times fixed_step_algorithm::run().
    /// Throws what the master throws.
    loop_result run(const loop_options& options) const;

private:
    std::shared_ptr<const master::fmu> fmu_;
};

} // namespace flm::bench
