// Model-description and model-structure rules (XS-, MD-, MS-, CS-001 and their FMI 3.0 twins): the
// master's reader reports every finding; here they become findings located at
// modelDescription.xml:<line>, under the rule family of the document's FMI version.

#include <map>
#include <string_view>

#include "flm/master/errors.hpp"
#include "flm/master/model_description.hpp"
#include "internal.hpp"

namespace flm::check::detail {

namespace {

/// Holds the reader's findings until the FMI version, and with it the rule family, is known.
class to_findings final : public master::diagnostics_sink {
public:
    explicit to_findings(std::string display) : display_(std::move(display)) {}
    void report(const master::diagnostic& d) override {
        if (counts_[d.rule_id()]++ > sink::max_per_rule)
            return; // the sink shows no more of them either
        held_.push_back({d.rule_id(), d.line > 0 ? display_ + ":" + std::to_string(d.line) : display_,
                         d.message, d.not_imported});
    }
    /// Files the findings under the FMI 2.0 ids, or the FMI 3.0 ones. FMI 3.0: a feature the master
    /// cannot run is not a violation of the standard (MD-325, a warning); the reader skips the
    /// elements it refuses (Clock and Enumeration variables and types), so references to them are
    /// not judged. Returns whether a feature was refused.
    bool flush(bool fmi3, sink& out) {
        bool refused = false;
        if (fmi3)
            for (const auto& f : held_)
                refused = refused || f.not_imported;
        std::size_t skipped = 0;
        for (const auto& f : held_) {
            if (!fmi3) {
                out.add(f.id.data(), f.where, f.message);
            } else if (f.not_imported) {
                out.add("MD-325", f.where, f.message + ": the master cannot run this FMU");
            } else if (const std::string id = fmi3_rule_id(f.id);
                       refused && (id == "MS-303" || id == "MD-318")) {
                ++skipped;
            } else {
                out.add(id.c_str(), f.where, f.message);
            }
        }
        if (skipped > 0)
            out.note(std::to_string(skipped) +
                     " MS-303/MD-318 findings not shown: the reader skips the elements of MD-325, so "
                     "ModelStructure entries and declaredType attributes naming them cannot be resolved");
        held_.clear();
        return refused;
    }

private:
    struct held {
        std::string_view id; // the reader's catalogue entry: static storage
        std::string where, message;
        bool not_imported = false; // the reader's mark: a valid feature the master does not import
    };
    std::string display_;
    std::map<std::string, std::size_t, std::less<>> counts_;
    std::vector<held> held_;
};

/// Discards findings: the first read of a description validated against a schema only learns the
/// FMI version, which names the XSD.
class ignore final : public master::diagnostics_sink {
public:
    void report(const master::diagnostic&) override {}
};

} // namespace

description_result check_model_description(const std::filesystem::path& xml, const std::string& display,
                                           const options& opts, sink& out) {
    description_result result;
    master::reader_options reader; // reads FMI 2.0 and FMI 3.0 documents
    if (opts.schema_dir) {
        ignore none;
        const auto version = master::read_model_description(xml, display, none, reader).fmi_version;
        const bool fmi3 = version == "3.0" || version.starts_with("3.0.");
        const char* xsd = fmi3 ? "fmi3ModelDescription.xsd" : "fmi2ModelDescription.xsd";
        reader.schema = *opts.schema_dir / xsd;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(*reader.schema, ec))
            throw master::error(master::errc::usage, "--schema: " + opts.schema_dir->string() + " has no " +
                                                         xsd + " (the FMU is FMI " + (fmi3 ? "3.0" : "2.0") +
                                                         ")");
    }
    to_findings findings(display);
    result.md = master::read_model_description(xml, display, findings, reader);
    // The reader reads fmiVersion 3.0 and 3.0.x as FMI 3.0; another version is its MD-002 finding,
    // and the rest is read (and judged) as FMI 2.0.
    result.fmi3 = result.md.fmi_version == "3.0" || result.md.fmi_version.starts_with("3.0.");
    result.refused = findings.flush(result.fmi3, out);
    if (!opts.schema_dir)
        out.note(std::string("XSD validation (") + (result.fmi3 ? "XS-301" : "XS-001") +
                 ") skipped: no --schema DIR");
    const auto* cs = result.fmi3 ? "MD-306" : "MD-006";
    const auto* id = result.fmi3 ? "MD-308" : "MD-008";
    result.usable = !result.md.co_simulation.model_identifier.empty() && out.count("MD-001") == 0 &&
                    out.count(cs) == 0 && out.count(id) == 0;
    return result;
}

} // namespace flm::check::detail
