#include "common_elements.hpp"

#include <utility>

#include "flm/fmu/number_format.hpp"
#include "flm/fmu/rules.hpp"
#include "flm/fmu/units.hpp"

namespace flm::fmu {

void check_model_text(const model_info& info) {
    for (const auto* text : {&info.model_identifier, &info.model_name, &info.description}) {
        if (!is_xml_text(*text))
            throw declaration_error("model information contains a control character");
    }
}

std::set<std::string> used_units(const variable_table& table) {
    std::set<std::string> names;
    for (const auto& v : table.entries()) {
        if (!v.spec.unit.empty())
            names.insert(v.spec.unit);
    }
    return names;
}

void write_unit_definitions(xml_out& o, const std::set<std::string>& unit_names) {
    if (unit_names.empty())
        return;
    o.open("UnitDefinitions");
    for (const auto& name : unit_names) {
        const auto u = find_unit(name);
        if (!u)
            throw declaration_error("unit '" + name +
                                    "' has no definition in modelDescription/src/units.cpp");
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

void write_log_categories(xml_out& o, const model_info& info) {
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
}

void write_default_experiment(xml_out& o, const model_info& info) {
    o.open("DefaultExperiment");
    o.attr("startTime", info.experiment.start_time);
    o.attr("stopTime", info.experiment.stop_time);
    if (info.experiment.tolerance)
        o.attr("tolerance", *info.experiment.tolerance);
    o.attr("stepSize", info.experiment.step_size);
    o.close();
}

void write_root_attributes(xml_out& o, const std::string& fmi_version, const char* token_name,
                           const std::string& token, const model_info& info, const generation_info& gen) {
    o.attr("fmiVersion", fmi_version);
    o.attr("modelName", info.model_name);
    o.attr(token_name, token);
    o.attr("description", info.description);
    o.attr("author", std::string("flm-fmu"));
    o.attr("version", gen.version);
    if (!gen.copyright.empty())
        o.attr("copyright", gen.copyright);
    if (!gen.license.empty())
        o.attr("license", gen.license);
    o.attr("generationTool", gen.generation_tool);
    o.attr("variableNamingConvention", std::string("structured"));
}

void write_variable_attributes(xml_out& o, const variable_spec& s) {
    o.attr("name", s.name);
    o.attr("valueReference", std::to_string(s.value_reference));
    if (!s.description.empty())
        o.attr("description", s.description);
    o.attr("causality", std::string(to_string(s.causality)));
    o.attr("variability", std::string(to_string(s.variability)));
    if (s.initial != initial_kind::unspecified)
        o.attr("initial", std::string(to_string(s.initial)));
}

void write_value_attributes(xml_out& o, const variable_spec& s) {
    if (!s.unit.empty())
        o.attr("unit", s.unit);
    if (!s.display_unit.empty())
        o.attr("displayUnit", s.display_unit);
    auto bound = [&](double b) {
        return s.type == var_type::integer ? std::to_string(static_cast<long long>(b)) : format_double(b);
    };
    if (s.min)
        o.attr("min", bound(*s.min));
    if (s.max)
        o.attr("max", bound(*s.max));
}

bool is_initial_unknown(const variable_spec& s) {
    if (s.causality == causality::calculated_parameter)
        return true;
    if (s.causality != causality::output)
        return false;
    const auto e = effective_initial(s.causality, s.variability, s.initial);
    return e == initial_kind::approx || e == initial_kind::calculated;
}

} // namespace flm::fmu
