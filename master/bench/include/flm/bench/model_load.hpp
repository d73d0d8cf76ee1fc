#pragma once
// Load time of a large modelDescription.xml: a generated, valid FMI 2.0 co-simulation description
// of N variables, read by the master's reader. Loading must scale as O(n log n) or better: twice
// the variables may cost at most 2.5 times the time.

#include <cstddef>
#include <filesystem>
#include <string>

namespace flm::bench {

/// A valid FMI 2.0 co-simulation modelDescription.xml with `variables` ScalarVariables (at least
/// 10) for `model_identifier`, DefaultExperiment 0..1 s with steps of 0.1 s: the independent
/// variable `time`; inputs `u<i>`; continuous states `x<i>` (outputs, start 0) with derivatives
/// `der_x<i>`; locals `x_alias<i>` sharing the value reference of `x<i>`; and one output `sum`
/// whose <Outputs> dependencies list every input and state (about 0.7 N indices in one
/// attribute, beyond libxml2's default limits at N = 200,000).
std::string large_model_description(std::size_t variables, const std::string& model_identifier);

struct load_result {
    std::size_t variables = 0;
    double seconds = 0.0;     ///< wall time of reading and looking up
    double cpu_seconds = 0.0; ///< CPU time of this thread over the same span
};

/// Reads `xml` with master::parse_model_description and looks every variable up by name once (as
/// `--set` and the recorder do); the time of both. Throws what the reader throws.
load_result time_model_load(const std::filesystem::path& xml);

/// Writes large_model_description(variables) to `scratch_xml`, loads it `repeat` times, removes
/// it, and returns the load with the least CPU time.
load_result measure_model_load(std::size_t variables, const std::filesystem::path& scratch_xml, int repeat);

} // namespace flm::bench
