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

/// Collects findings; the severity comes from the catalogue.
class sink {
public:
    explicit sink(report& r) : report_(r) {}
    void add(const char* rule_id, std::string location, std::string message);
    /// Caps runaway files: at most this many findings per rule.
    static constexpr std::size_t max_per_rule = 200;
    std::size_t count(const char* rule_id) const;
    /// An error of any rule but the XSD's (a schema violation alone does not stop the run).
    bool any_blocking_error() const;
    void skip(std::string why) { report_.skipped.push_back(std::move(why)); }

private:
    report& report_;
    std::map<std::string, std::size_t, std::less<>> counts_;
};

/// Archive stage. Returns the extracted root, or nullopt when extraction is not possible.
struct archive_result {
    std::optional<std::filesystem::path> root;
};

/// What the model-description stage learned, for the later stages. `md` is filled leniently
/// (unknown values keep their defaults) and is only used for the binary and the run.
struct description_result {
    bool parsed = false; ///< well-formed and has a root element
    bool usable = false; ///< CoSimulation with a modelIdentifier that can name a file
    flm::master::model_description md;
};

description_result check_model_description(const std::filesystem::path& xml, const std::string& display,
                                           const options& opts, sink& out);

/// Binary, capability and runtime stages.
void check_binary_and_run(const std::filesystem::path& root, const flm::master::model_description& md,
                          bool run, const options& opts, sink& out);

} // namespace flm::check::detail
