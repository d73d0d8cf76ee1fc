#pragma once
// The cost of building a large system: a chain of n null-FMU components (each y1 feeding the next
// one's u1) written as a .ssd, then read (read_system_file), built (build_system: instances,
// parameters, connections) and set up for stepping (fixed_step_algorithm's constructor: the
// Gauss-Seidel transfer order and its batches). Instances are made outside the timed span, as in
// the overhead loop. Building must scale linearly: twice the components, about twice the time.

#include <cstddef>
#include <filesystem>

namespace flm::bench {

struct system_build_result {
    std::size_t components = 0;
    double seconds = 0.0;       ///< wall time of read + build + setup (the minimum over the repeats)
    double cpu_seconds = 0.0;   ///< process CPU time of the same span (the minimum over the repeats)
    double read_seconds = 0.0;  ///< wall time of read_system_file alone (of the fastest repeat)
    double build_seconds = 0.0; ///< build_system alone
    double setup_seconds = 0.0; ///< fixed_step_algorithm's constructor alone
};

/// Writes `dir`/chain<n>.ssd beside a copy of `null_fmu` and times it `repeat` times. Throws what
/// the master throws (a missing or wrong null FMU, an unwritable folder as error(io_error)).
system_build_result measure_system_build(const std::filesystem::path& null_fmu,
                                         const std::filesystem::path& dir, std::size_t n, int repeat);

} // namespace flm::bench
