#include "common_elements.hpp"

#include <utility>

#include "flm/fmu/number_format.hpp"
#include "flm/fmu/rules.hpp"
#include "flm/fmu/units.hpp"
#include "model_description_writer.hpp"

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
            throw declaration_error("unit '" + name + "' has no definition in modelDescription/src/units.cpp");
        o.open("Unit");
        o.attr("name", name);
        o.open("BaseUnit");
        const std::pair<const char*, int> exps[] = {{"kg", u->kg}, {"m", u->m},    {"s", u->s},   {"A", u->A},
                                                    {"K", u->K},   {"mol", u->mol}, {"cd", u->cd}, {"rad", u->rad}};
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

std::string bound_text(const variable_spec& s, double bound) {
    return s.type == var_type::integer ? std::to_string(static_cast<long long>(bound)) : format_double(bound);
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
