// Model-description and model-structure rules (XS-, MD-, MS-, CS-001): the master's reader
// reports every finding; here they become findings located at modelDescription.xml:<line>.

#include "flm/master/model_description.hpp"
#include "internal.hpp"

namespace flm::check::detail {

namespace {

class to_findings final : public master::diagnostics_sink {
public:
    to_findings(sink& out, std::string display) : out_(out), display_(std::move(display)) {}
    void report(const master::diagnostic& d) override {
        out_.add(d.rule_id(), d.line > 0 ? display_ + ":" + std::to_string(d.line) : display_, d.message);
    }

private:
    sink& out_;
    std::string display_;
};

} // namespace

description_result check_model_description(const std::filesystem::path& xml, const std::string& display,
                                           const options& opts, sink& out) {
    description_result result;
    to_findings findings(out, display);
    master::reader_options reader;
    if (opts.schema_dir)
        reader.schema = *opts.schema_dir / "fmi2ModelDescription.xsd";
    else
        out.note("XSD validation (XS-001) skipped: no --schema DIR");
    reader.fmi3 = false; // the rules are FMI 2.0's
    result.md = master::read_model_description(xml, display, findings, reader);
    if (result.md.is_fmi3()) {
        out.note("an FMI 3.0 FMU: flm-cosim check has rules for FMI 2.0 only, so nothing else was checked "
                 "(flm-cosim info, simulate and run import FMI 3.0 co-simulation FMUs: docs/fmi3.md)");
        return result; // not usable: no binary or run stage
    }
    result.usable = !result.md.co_simulation.model_identifier.empty() && out.count("MD-001") == 0 &&
                    out.count("MD-006") == 0 && out.count("MD-008") == 0;
    return result;
}

} // namespace flm::check::detail
