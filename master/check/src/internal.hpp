#pragma once
// Internal pieces of flm_check: the finding collector and the stages.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "flm/check/check.hpp"
#include "flm/master/model_description.hpp"

namespace flm::check::detail {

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
    bool usable = false; ///< CoSimulation with a modelIdentifier that is a C identifier
    master::model_description md;
};

description_result check_model_description(const std::filesystem::path& xml, const std::string& display,
                                           const options& opts, sink& out);

/// Platform, binary, capability and run stages; the run only when `run` (no error so far).
void check_binary_and_run(const std::filesystem::path& root, const master::model_description& md, bool run,
                          const options& opts, sink& out);

} // namespace flm::check::detail
