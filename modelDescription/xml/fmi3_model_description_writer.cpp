// The FMI 3.0 co-simulation modelDescription.xml (standard section 2.4 and 4.3) from the same
// table as the FMI 2.0 one. Differences from FMI 2.0: typed elements (<Float64>, <Int32>,
// <Boolean>, <String> with a <Start> child) instead of <ScalarVariable>, the instantiationToken,
// FMU-state flags spelled with a capital S, <Output>/<InitialUnknown> by value reference, and the
// independent variable the standard requires.

#include "common_elements.hpp"
#include "flm/fmu/guid.hpp"
#include "flm/fmu/rules.hpp"
#include "model_description_writer.hpp"
#include "xml_out.hpp"

namespace flm::fmu {
namespace {

std::string reference_list(const variable_table& table, const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) {
        if (!out.empty())
            out += ' ';
        out += std::to_string(table.entries()[table.find(n)].spec.value_reference);
    }
    return out;
}

/// One typed variable element; `start` is the start value's text or nothing.
void write_variable(xml_out& o, const variable_spec& s, const std::optional<std::string>& start) {
    o.open(std::string(fmi3_type_name(s.type)).c_str());
    write_variable_attributes(o, s);
    write_value_attributes(o, s);
    if (start && s.type != var_type::string)
        o.attr("start", *start);
    if (start && s.type == var_type::string) {
        o.open("Start");
        o.attr("value", *start);
        o.close();
    }
    o.close();
}

} // namespace

std::string write_fmi3_model_description(const model_info& info, const variable_table& table,
                                         const generation_info& gen) {
    table.validate();
    check_model_text(info);
    const std::optional<variable_spec> time = implicit_time(table);
    xml_out o;
    o.open("fmiModelDescription");
    write_root_attributes(o, "3.0", "instantiationToken", interface_guid(info, table, fmi_standard::fmi3),
                          info, gen);

    const auto& c = info.caps;
    o.open("CoSimulation");
    o.attr("modelIdentifier", info.model_identifier);
    o.attr("needsExecutionTool", false);
    o.attr("canBeInstantiatedOnlyOncePerProcess", false);
    o.attr("canGetAndSetFMUState", c.can_get_and_set_fmu_state);
    o.attr("canSerializeFMUState", c.can_serialize_fmu_state);
    o.attr("providesDirectionalDerivatives", false);
    o.attr("providesAdjointDerivatives", false);
    o.attr("providesPerElementDependencies", false);
    o.attr("canHandleVariableCommunicationStepSize", c.can_handle_variable_step);
    o.attr("maxOutputDerivativeOrder", std::to_string(c.max_output_derivative_order));
    o.attr("providesIntermediateUpdate", false);
    o.attr("mightReturnEarlyFromDoStep", false);
    o.attr("canReturnEarlyAfterIntermediateUpdate", false);
    o.attr("hasEventMode", false);
    o.attr("providesEvaluateDiscreteStates", false);
    o.close();

    std::set<std::string> units = used_units(table);
    if (time)
        units.insert(time->unit);
    write_unit_definitions(o, units);
    write_log_categories(o, info);
    write_default_experiment(o, info);

    o.open("ModelVariables");
    if (time)
        write_variable(o, *time, std::nullopt);
    for (const auto& v : table.entries()) {
        const auto& s = v.spec;
        write_variable(o, s,
                       start_required(s.causality, s.variability, s.initial)
                           ? std::optional(value_text(v.ref))
                           : std::nullopt);
    }
    o.close();

    o.open("ModelStructure");
    for (const auto& v : table.entries()) {
        if (v.spec.causality != causality::output)
            continue;
        o.open("Output");
        o.attr("valueReference", std::to_string(v.spec.value_reference));
        o.attr("dependencies", reference_list(table, v.spec.dependencies));
        o.close();
    }
    for (const auto& v : table.entries()) {
        if (!is_initial_unknown(v.spec))
            continue;
        o.open("InitialUnknown"); // no dependencies attribute: depends on all knowns
        o.attr("valueReference", std::to_string(v.spec.value_reference));
        o.close();
    }
    o.close();
    o.close();
    return o.finish();
}

} // namespace flm::fmu
