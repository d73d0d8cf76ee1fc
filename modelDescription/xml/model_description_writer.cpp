#include "model_description_writer.hpp"

#include <memory>
#include <set>
#include <stdexcept>

#include <libxml/xmlwriter.h>

#include "flm/fmu/guid.hpp"
#include "flm/fmu/number_format.hpp"
#include "flm/fmu/rules.hpp"
#include "flm/fmu/units.hpp"

namespace flm::fmu {
namespace {

struct buffer_deleter {
    void operator()(xmlBuffer* b) const { xmlBufferFree(b); }
};
struct writer_deleter {
    void operator()(xmlTextWriter* w) const { xmlFreeTextWriter(w); }
};

const xmlChar* x(const char* s) {
    return reinterpret_cast<const xmlChar*>(s);
}

class xml_out {
public:
    xml_out() : buf_(xmlBufferCreate()) {
        if (!buf_)
            throw std::runtime_error("libxml2: cannot create a buffer");
        w_.reset(xmlNewTextWriterMemory(buf_.get(), 0));
        if (!w_)
            throw std::runtime_error("libxml2: cannot create a writer");
        check(xmlTextWriterSetIndent(w_.get(), 1));
        check(xmlTextWriterSetIndentString(w_.get(), x("  ")));
        check(xmlTextWriterStartDocument(w_.get(), "1.0", "UTF-8", nullptr));
    }
    void open(const char* name) { check(xmlTextWriterStartElement(w_.get(), x(name))); }
    void close() { check(xmlTextWriterEndElement(w_.get())); }
    void attr(const char* name, const std::string& value) {
        check(xmlTextWriterWriteAttribute(w_.get(), x(name), x(value.c_str())));
    }
    void attr(const char* name, bool value) { attr(name, std::string(value ? "true" : "false")); }
    void attr(const char* name, double value) { attr(name, format_double(value)); }
    std::string finish() {
        check(xmlTextWriterEndDocument(w_.get()));
        w_.reset(); // flushes into the buffer
        return std::string(reinterpret_cast<const char*>(xmlBufferContent(buf_.get())),
                           static_cast<std::size_t>(xmlBufferLength(buf_.get())));
    }

private:
    static void check(int rc) {
        if (rc < 0)
            throw std::runtime_error("libxml2 writer failed");
    }
    std::unique_ptr<xmlBuffer, buffer_deleter> buf_;
    std::unique_ptr<xmlTextWriter, writer_deleter> w_;
};

std::string index_list(const variable_table& table, const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) {
        if (!out.empty())
            out += ' ';
        out += std::to_string(table.find(n) + 1);
    }
    return out;
}

} // namespace

generation_info flm_generation_info(const std::string& version) {
    return {version, "flm-fmu " + version, "Copyright (c) 2025, the flm-fmu authors",
            "BSD-2-Clause (documentation/licenses/LICENSE.txt); notices of the libraries linked into the "
            "binaries in documentation/licenses/"};
}

bool is_initial_unknown(const variable_spec& s) {
    if (s.causality == causality::calculated_parameter)
        return true;
    if (s.causality != causality::output)
        return false;
    const auto e = effective_initial(s.causality, s.variability, s.initial);
    return e == initial_kind::approx || e == initial_kind::calculated;
}

std::string write_model_description(const model_info& info, const variable_table& table,
                                    const generation_info& gen) {
    table.validate();
    for (const auto* text : {&info.model_identifier, &info.model_name, &info.description}) {
        if (!is_xml_text(*text))
            throw declaration_error("model information contains a control character");
    }
    xml_out o;
    o.open("fmiModelDescription");
    o.attr("fmiVersion", std::string("2.0"));
    o.attr("modelName", info.model_name);
    o.attr("guid", interface_guid(info, table));
    o.attr("description", info.description);
    o.attr("author", std::string("flm-fmu"));
    o.attr("version", gen.version);
    if (!gen.copyright.empty())
        o.attr("copyright", gen.copyright);
    if (!gen.license.empty())
        o.attr("license", gen.license);
    o.attr("generationTool", gen.generation_tool);
    o.attr("variableNamingConvention", std::string("structured"));
    o.attr("numberOfEventIndicators", std::string("0"));

    const auto& c = info.caps;
    o.open("CoSimulation");
    o.attr("modelIdentifier", info.model_identifier);
    o.attr("needsExecutionTool", false);
    o.attr("canHandleVariableCommunicationStepSize", c.can_handle_variable_step);
    o.attr("canInterpolateInputs", c.can_interpolate_inputs);
    o.attr("maxOutputDerivativeOrder", std::to_string(c.max_output_derivative_order));
    o.attr("canRunAsynchronuously", false); // the XSD's spelling
    o.attr("canBeInstantiatedOnlyOncePerProcess", false);
    o.attr("canNotUseMemoryManagementFunctions", true);
    o.attr("canGetAndSetFMUstate", c.can_get_and_set_fmu_state);
    o.attr("canSerializeFMUstate", c.can_serialize_fmu_state);
    o.attr("providesDirectionalDerivative", false);
    o.close();

    std::set<std::string> unit_names;
    for (const auto& v : table.entries()) {
        if (!v.spec.unit.empty())
            unit_names.insert(v.spec.unit);
    }
    if (!unit_names.empty()) {
        o.open("UnitDefinitions");
        for (const auto& name : unit_names) {
            const auto u = find_unit(name); // validate() guarantees it exists
            o.open("Unit");
            o.attr("name", name);
            o.open("BaseUnit");
            const std::pair<const char*, int> exps[] = {{"kg", u->kg}, {"m", u->m},    {"s", u->s},
                                                        {"A", u->A},   {"K", u->K},    {"mol", u->mol},
                                                        {"cd", u->cd}, {"rad", u->rad}};
            for (const auto& [sym, e] : exps) {
                if (e != 0)
                    o.attr(sym, std::to_string(e));
            }
            if (u->factor != 1.0)
                o.attr("factor", u->factor);
            o.close();
            for (const auto& d : u->display_units) {
                o.open("DisplayUnit");
                o.attr("name", d.name);
                o.attr("factor", d.factor);
                if (d.offset != 0.0)
                    o.attr("offset", d.offset);
                o.close();
            }
            o.close();
        }
        o.close();
    }

    o.open("LogCategories");
    std::vector<log_category> categories = framework_log_categories();
    categories.insert(categories.end(), info.extra_log_categories.begin(), info.extra_log_categories.end());
    for (const auto& cat : categories) {
        o.open("Category");
        o.attr("name", cat.name);
        o.attr("description", cat.description);
        o.close();
    }
    o.close();

    o.open("DefaultExperiment");
    o.attr("startTime", info.experiment.start_time);
    o.attr("stopTime", info.experiment.stop_time);
    if (info.experiment.tolerance)
        o.attr("tolerance", *info.experiment.tolerance);
    o.attr("stepSize", info.experiment.step_size);
    o.close();

    o.open("ModelVariables");
    for (const auto& v : table.entries()) {
        const auto& s = v.spec;
        o.open("ScalarVariable");
        o.attr("name", s.name);
        o.attr("valueReference", std::to_string(s.value_reference));
        if (!s.description.empty())
            o.attr("description", s.description);
        o.attr("causality", std::string(to_string(s.causality)));
        o.attr("variability", std::string(to_string(s.variability)));
        if (s.initial != initial_kind::unspecified)
            o.attr("initial", std::string(to_string(s.initial)));
        o.open(std::string(to_string(s.type)).c_str());
        if (!s.unit.empty())
            o.attr("unit", s.unit);
        if (!s.display_unit.empty())
            o.attr("displayUnit", s.display_unit);
        // Integer bounds are xs:int in the schema: whole numbers, never "1e+05".
        auto bound = [&](double b) {
            return s.type == var_type::integer ? std::to_string(static_cast<long long>(b)) : format_double(b);
        };
        if (s.min) {
            o.attr("min", bound(*s.min));
        }
        if (s.max) {
            o.attr("max", bound(*s.max));
        }
        if (start_required(s.causality, s.variability, s.initial))
            o.attr("start", value_text(v.ref));
        o.close();
        o.close();
    }
    o.close();

    o.open("ModelStructure");
    bool any_output = false;
    for (const auto& v : table.entries())
        any_output = any_output || v.spec.causality == causality::output;
    if (any_output) {
        o.open("Outputs");
        for (std::size_t i = 0; i < table.entries().size(); ++i) {
            const auto& s = table.entries()[i].spec;
            if (s.causality != causality::output)
                continue;
            o.open("Unknown");
            o.attr("index", std::to_string(i + 1));
            o.attr("dependencies", index_list(table, s.dependencies));
            o.close();
        }
        o.close();
    }
    bool any_initial = false;
    for (const auto& v : table.entries())
        any_initial = any_initial || is_initial_unknown(v.spec);
    if (any_initial) {
        o.open("InitialUnknowns");
        for (std::size_t i = 0; i < table.entries().size(); ++i) {
            if (!is_initial_unknown(table.entries()[i].spec))
                continue;
            o.open("Unknown");
            o.attr("index", std::to_string(i + 1)); // no dependencies attribute: depends on all knowns
            o.close();
        }
        o.close();
    }
    o.close();
    o.close();
    return o.finish();
}

} // namespace flm::fmu
