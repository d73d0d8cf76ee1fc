#pragma once
// Slave layer: one FMU instance. The only layer that sees fmi2Status and fmi3Status; above it,
// exceptions.

#include <cstdarg>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "flm/master/fmi2_library.hpp"
#include "flm/master/fmi3_library.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/model_description.hpp"

namespace flm::master {

enum class log_level { error = 0, warning = 1, info = 2, debug = 3 };
/// Parses "error", "warning", "info", "debug"; nullopt otherwise.
std::optional<log_level> parse_log_level(std::string_view text);

/// What a step did: it was completed, or the FMU asked to end the simulation instead (fmi2DoStep
/// returned fmi2Discard and fmi2GetBooleanStatus(fmi2Terminated) answered fmi2True), so the step was
/// not completed and the run ends at its start. A Discard without that answer is an error.
enum class step_result { done, terminated };

/// One co-simulation instance, as the algorithm sees it. An in-process FMU implements it
/// (fmu_slave), a mock implements it in tests, and an out-of-process proxy can implement it later.
/// Variables are addressed by their 0-based index into description().variables.
/// Every method throws fmu_error(model_error, ...) when the instance fails.
class slave {
public:
    virtual ~slave() = default;
    virtual const std::string& name() const = 0;
    virtual const model_description& description() const = 0;

    virtual void setup_experiment(double start, std::optional<double> stop,
                                  std::optional<double> tolerance) = 0;
    virtual void enter_initialization_mode() = 0;
    virtual void exit_initialization_mode() = 0;
    /// Advances from `t` by `h`.
    [[nodiscard]] virtual step_result do_step(double t, double h) = 0;
    /// fmi2Terminate, when the instance is in a state that allows it (Step Complete or Step Failed);
    /// otherwise nothing.
    virtual void terminate() = 0;

    /// Reads the variables `indices` into `out` (same length); enumerations come back as int.
    virtual void get(std::span<const std::size_t> indices, std::span<value> out) = 0;
    /// Writes `values` to the variables `indices`. A value of the wrong type is a usage error.
    virtual void set(std::span<const std::size_t> indices, std::span<const value> values) = 0;
};

/// Where FMU log messages and --trace-fmi lines go.
struct slave_options {
    log_level level = log_level::warning;
    bool trace_fmi = false;
    /// Log lines (default: stderr).
    std::function<void(log_level, const std::string&)> log_sink;
    /// Trace lines (default: stdout).
    std::function<void(const std::string&)> trace_sink;
};

/// An FMU file, extracted, described and loaded; shared by all instances made from it.
class fmu {
public:
    /// Extracts `fmu_file`, parses its modelDescription.xml and loads its library.
    /// Throws error(bad_archive | bad_model_description | dl_load_error).
    static std::shared_ptr<const fmu> load(const std::filesystem::path& fmu_file);

    const std::filesystem::path& file() const noexcept { return archive_.source(); }
    const std::filesystem::path& root() const noexcept { return archive_.root(); }
    const model_description& description() const noexcept { return md_; }
    /// The FMI 2.0 library. Precondition: !description().is_fmi3().
    const fmi2_library& library() const noexcept { return *lib_; }
    /// The FMI 3.0 library (binaries/x86_64-linux). Precondition: description().is_fmi3().
    const fmi3_library& library3() const noexcept { return *lib3_; }

private:
    explicit fmu(const std::filesystem::path& fmu_file);
    extracted_archive archive_; // destroyed last: the library is closed before its folder goes
    model_description md_;
    std::optional<fmi2_library> lib_;  ///< FMI 2.0 FMUs
    std::optional<fmi3_library> lib3_; ///< FMI 3.0 FMUs
};

/// Instantiates `f` under `instance_name` (fmi2Instantiate with calloc/free, stepFinished NULL, a
/// logger that formats printf-style messages, and a percent-encoded file:/// resource URI; an FMI 3.0
/// FMU: fmi3InstantiateCoSimulation without event mode, early return or intermediate update, and
/// the resources folder's path with a trailing '/').
/// Refuses a second live instance of an FMU that declares canBeInstantiatedOnlyOncePerProcess.
std::unique_ptr<slave> make_fmu_slave(std::shared_ptr<const fmu> f, const std::string& instance_name,
                                      const slave_options& options = {});

/// Formats an FMU log message (printf-style with C varargs); exposed for tests.
std::string format_fmu_message(const char* format, std::va_list args);

} // namespace flm::master
