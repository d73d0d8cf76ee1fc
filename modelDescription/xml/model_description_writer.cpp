#include "model_description_writer.hpp"

#include "common_elements.hpp"
#include "flm/fmu/guid.hpp"
#include "flm/fmu/rules.hpp"
#include "xml_out.hpp"

namespace flm::fmu {
namespace {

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

std::string write_model_description(const model_info& info, const variable_table& table,
                                    const generation_info& gen) {
    table.validate();
    check_model_text(info);
    xml_out o;
    o.open("fmiModelDescription");
    write_root_attributes(o, "2.0", "guid", interface_guid(info, table, fmi_standard::fmi2), info, gen);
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

    write_unit_definitions(o, used_units(table));
    write_log_categories(o, info);
    write_default_experiment(o, info);

    o.open("ModelVariables");
    for (const auto& v : table.entries()) {
        const auto& s = v.spec;
        o.open("ScalarVariable");
        write_variable_attributes(o, s);
        o.open(std::string(to_string(s.type)).c_str());
        write_value_attributes(o, s);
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
