#pragma once
// flm_check: an FMI 2.0 and FMI 3.0 co-simulation validator (`flm-cosim check`). Reports findings
// against a numbered rule catalogue (an FMI 2.0 family and its FMI 3.0 twin, ids + 300) instead of
// stopping at the first problem, wherever the standard allows.
// The model-description rules are the master's reader's (flm/master/diagnostics.hpp); this
// library adds the archive, platform, binary and run rules.

#include <filesystem>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "flm/master/diagnostics.hpp"

namespace flm::check {

using master::rule;
using master::severity;
using master::to_string;

/// The whole catalogue: the FMI 2.0 rules in stage order (AR, XS, MD, MS, CS, BI, PL, RT), ids
/// ascending in each, then the FMI 3.0 ones in the same order.
std::span<const rule> catalogue() noexcept;
/// The rule with `id`, or nullptr.
const rule* find_rule(std::string_view id) noexcept;

struct finding {
    std::string rule_id; ///< catalogue id
    severity level = severity::error;
    std::string location; ///< "modelDescription.xml:42", an entry name, an fmi2 function, or empty
    std::string message;  ///< names the variable or element
};

struct options {
    /// Folder with fmi2ModelDescription.xsd and/or fmi3ModelDescription.xsd (the FMU's version's is used).
    std::optional<std::filesystem::path> schema_dir;
    std::optional<double> stop_time;   ///< run to this time (default: DefaultExperiment)
    std::optional<double> step_size;   ///< communication step (default: DefaultExperiment)
    std::size_t max_steps = 1'000'000; ///< the run stage stops after this many steps
    std::optional<double> timeout;     ///< wall-clock seconds, checked between steps
    /// Linux binaries needing a newer GLIBC_x.y are an error (PL-004, PL-304); without it the
    /// newest version needed is only reported.
    std::optional<std::pair<int, int>> glibc_floor;
    bool load_binary = true; ///< false: archive and XML rules only (no code of the FMU is loaded)
};

/// What the run stage did.
struct run_summary {
    double start_time = 0.0;
    double stop_time = 0.0; ///< where the experiment ends
    double end_time = 0.0;  ///< where the run ended
    std::size_t steps = 0;  ///< fmi2DoStep / fmi3DoStep calls that completed
    /// The whole experiment ran: to its stop time, or to where the FMU asked to stop (fmi2Discard
    /// with fmi2Terminated, fmi3DoStep's terminateSimulation). False after an error, --max-steps or
    /// --timeout.
    bool completed = false;
    std::string ended; ///< "stop time", "the FMU asked to stop", "--max-steps", "--timeout", "error"
};

struct report {
    std::filesystem::path file;
    bool fmi3 = false; ///< judged by the FMI 3.0 rule family (fmiVersion 3.0 or 3.0.x)
    std::vector<finding> findings;
    /// Stages not run and why, limits hit, and facts worth knowing ("binaries/linux64/m.so needs
    /// GLIBC_2.34"): printed as NOTE lines.
    std::vector<std::string> notes;
    std::optional<run_summary> run; ///< nullopt: the run stage did not start
    std::size_t errors() const noexcept;
    std::size_t warnings() const noexcept;
    bool clean() const noexcept { return errors() == 0; }
};

/// Checks `fmu_file`. Never throws for problems of the FMU (they are findings); throws
/// flm::master::error(usage) for a bad --schema folder or a --stop-time not after the start time.
report run_check(const std::filesystem::path& fmu_file, const options& opts = {});

/// "ERROR MD-012 modelDescription.xml:42: ...", one line per finding, the NOTE lines, then a
/// summary line with the number of rules of the family applied.
void write_text(std::ostream& out, const report& r);
/// {"file", "findings": [{"id", "severity", "location", "message", "rule", "standard"}], "notes",
/// "run": {...} or null, "errors", "warnings", "clean"}
void write_json(std::ostream& out, const report& r);
/// The catalogue as a Markdown table (for the README).
void write_catalogue_markdown(std::ostream& out);

} // namespace flm::check
