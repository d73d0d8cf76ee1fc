#pragma once
// Internal pieces of flm_check: the finding collector and the stages.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "flm/check/check.hpp"
#include "flm/master/model_description.hpp"
#include "flm/master/platform_binaries.hpp"

namespace flm::check::detail {

/// The FMI 3.0 rule family (ids: the FMI 2.0 rule's plus 300), in stage order.
std::span<const rule> fmi3_rules() noexcept;
/// The FMI 3.0 id of a reader finding ("MD-009" -> "MD-309"); the id itself when the rule has no
/// FMI 3.0 twin.
std::string fmi3_rule_id(std::string_view fmi2_id);

/// Control bytes and bytes that are not UTF-8 become \xNN (text from an FMU is hostile).
std::string sanitize(const std::string& s);

/// Collects findings and notes into a report; the severity comes from the catalogue.
class sink {
public:
    explicit sink(report& r) : report_(r) {}
    void add(const char* rule_id, const std::string& location, const std::string& message);
    /// Caps runaway files: at most this many findings per rule.
    static constexpr std::size_t max_per_rule = 200;
    std::size_t count(std::string_view rule_id) const;
    /// An error of any rule but the XSD's (a schema violation alone does not stop the run).
    bool any_blocking_error() const;
    void note(const std::string& text) { report_.notes.push_back(sanitize(text)); }
    report& result() { return report_; }

private:
    report& report_;
    std::map<std::string, std::size_t, std::less<>> counts_;
};

/// What the model-description stage learned, for the later stages: the reader's description
/// (unknown values keep their defaults), used only for the binary and the run.
struct description_result {
    bool usable = false;  ///< CoSimulation with a modelIdentifier that is a C identifier
    bool fmi3 = false;    ///< fmiVersion 3.0: the FMI 3.0 rule family
    bool refused = false; ///< FMI 3.0 features the master does not import (MD-325): no run
    master::model_description md;
};

description_result check_model_description(const std::filesystem::path& xml, const std::string& display,
                                           const options& opts, sink& out);

/// Platform, binary, capability and run stages; the run only when `run` (no error so far).
void check_binary_and_run(const std::filesystem::path& root, const master::model_description& md, bool run,
                          const options& opts, sink& out);
/// The same for an FMI 3.0 FMU (`fmu_file`, extracted at `root`): binaries/<platformTuple>, the
/// x86_64-linux library, and the run through the master's FMI 3.0 slave.
void check_binary_and_run3(const std::filesystem::path& root, const std::filesystem::path& fmu_file,
                           const description_result& md, bool run, const options& opts, sink& out);

// Pieces both binary stages use (check_binary.cpp).

/// PL-002, PL-302: the binary of a platform whose format the headers tell (win32, win64, linux32;
/// x86-windows, x86_64-windows, x86-linux, aarch64-linux) has that format; the host's is loaded instead.
void check_format(const std::string& platform, const std::string& rel, const master::binary_image& img,
                  const char* rule, sink& out);
/// "a, b, c, ... (n in all)" after `shown` items.
std::string list(const std::vector<std::string>& items, std::size_t shown);
/// The glibc an ELF binary needs: a NOTE, and with --glibc-floor the error `floor_rule` (PL-004,
/// PL-304) naming every symbol above the floor.
void check_glibc(const std::string& rel, const master::binary_image& img, const options& opts,
                 const char* floor_rule, sink& out);

/// What the platform stage needs of one FMI version: its folder names, rules and the functions a
/// Windows DLL of it exports.
struct platform_family {
    bool fmi3;                                      ///< binaries/<platformTuple>, else FMI 2.0's names
    std::string_view host;                          ///< the folder loaded here: linux64, x86_64-linux
    const char* windows;                            ///< for the message: win64, x86_64-windows
    const char* folder_kind;                        ///< for the message: "platform", "platform tuple"
    std::span<const char* const> dll_exports;       ///< what a win32/win64/x86(_64)-windows DLL exports
    const char* standard;                           ///< "FMI 2.0", "FMI 3.0"
    const char *no_file, *format, *exports, *glibc; ///< PL-001..PL-004, PL-301..PL-304
    const char* no_binary;                          ///< BI-001, BI-301
};
/// The platform stage: each platform folder's binary (name, format, DLL exports, glibc), and
/// BI-001/BI-301 without any binary. Returns the host's binary, when the FMU has one (else a NOTE).
std::optional<std::filesystem::path> check_platforms(const std::filesystem::path& root, const std::string& id,
                                                     const options& opts, const platform_family& family,
                                                     sink& out);

/// A dlopen handle, closed on destruction.
struct dl_closer {
    void operator()(void* h) const noexcept;
};
using library_handle = std::unique_ptr<void, dl_closer>;
/// dlopen(RTLD_NOW | RTLD_LOCAL) of the FMU's binary `so` (`rel` in the archive). When it does not
/// load: the finding `rule` (BI-002, BI-302) with dlerror's text from `rel` on (not the temporary
/// folder), a NOTE, and nullptr.
library_handle open_library(const std::filesystem::path& so, const std::string& rel, const char* rule,
                            sink& out);
/// A function a capability flag promises.
struct gated_function {
    bool flag;
    const char* flag_name;
    const char* function;
};
/// CS-002, CS-302: every function whose flag is set is exported by `handle`; false when one is not.
bool check_capability_functions(std::span<const gated_function> gated, void* handle, const std::string& rel,
                                const char* rule, sink& out);

/// The communication steps of the run: the DefaultExperiment or --stop-time / --step-size.
struct step_plan {
    double start = 0, stop = 0, h = 0;
    bool usable = false;   ///< else the run is skipped (a NOTE says why)
    bool on_grid = false;  ///< (stop - start) / h is a whole number up to rounding
    bool shorten = false;  ///< a shorter last step reaches the stop time
    double whole = 0;      ///< steps of the whole experiment
    bool too_many = false; ///< more than --max-steps
    std::size_t steps = 0; ///< the steps the run makes
    /// The step starting at `k`: h, or the shorter last one.
    double step(std::size_t k) const {
        return k + 1 == steps && shorten && !too_many ? stop - (start + static_cast<double>(k) * h) : h;
    }
};
step_plan plan_steps(const master::model_description& md, const options& opts, sink& out);
/// Ends the summary of a run that did not fail: completed unless a limit stopped it, and the NOTE
/// saying how it ended (`stop_reason`: how the FMU asks to stop, for its NOTE).
void finish_run(run_summary& summary, const step_plan& plan, bool stopped_by_fmu,
                const std::optional<std::string>& limit, const options& opts, const std::string& stop_reason,
                sink& out);

} // namespace flm::check::detail
