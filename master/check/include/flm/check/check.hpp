#pragma once
// flm_check: an FMI 2.0 co-simulation validator (`flm-cosim check`). Reports findings against a
// numbered rule catalogue instead of stopping at the first problem, wherever the standard allows.

#include <filesystem>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

namespace flm::check {

enum class severity { warning, error };
const char* to_string(severity s) noexcept;

/// One rule of the catalogue. The id is stable: tools and tests rely on it.
struct rule {
    const char* id;       ///< "MD-012"
    severity level;       ///< the severity of its findings
    const char* title;    ///< one line: what must hold
    const char* standard; ///< one line: FMI 2.0 section it comes from
};

/// The whole catalogue, in id order.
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
    std::optional<std::filesystem::path> schema_dir; ///< folder with fmi2ModelDescription.xsd
    std::optional<double> stop_time;                 ///< run to this time (default: a few steps)
    std::optional<double> step_size;                 ///< communication step (default: DefaultExperiment)
    bool load_binary = true;        ///< false: archive and XML rules only (no code of the FMU is loaded)
    std::size_t default_steps = 10; ///< steps of the default experiment when no stop time is given
};

struct report {
    std::filesystem::path file;
    std::vector<finding> findings;
    std::vector<std::string> skipped; ///< stages not run and why ("runtime: binary not loadable")
    std::size_t errors() const noexcept;
    std::size_t warnings() const noexcept;
    bool clean() const noexcept { return errors() == 0; }
};

/// Checks `fmu_file`. Never throws for problems of the FMU (they are findings); throws
/// flm::master::error(usage) for a bad --schema folder.
report run_check(const std::filesystem::path& fmu_file, const options& opts = {});

/// "ERROR MD-012 modelDescription.xml:42: ...", one line per finding, then a summary line.
void write_text(std::ostream& out, const report& r);
/// {"file":..., "findings":[{"id","severity","location","message","standard"}], "errors":n, ...}
void write_json(std::ostream& out, const report& r);
/// The catalogue as a Markdown table (for the README).
void write_catalogue_markdown(std::ostream& out);

} // namespace flm::check
