#include "flm/fmu/variable_table.hpp"

#include <cmath>
#include <string>

#include "flm/fmu/errors.hpp"
#include "flm/fmu/number_format.hpp"
#include "flm/fmu/rules.hpp"
#include "flm/fmu/units.hpp"

namespace flm::fmu {

var_type type_of(const binding& b) {
    switch (b.index()) {
    case 0:
        return var_type::real;
    case 1:
        return var_type::integer;
    case 2:
        return var_type::boolean;
    default:
        return var_type::string;
    }
}

std::string value_text(const binding& b) {
    switch (b.index()) {
    case 0:
        return format_double(*std::get<double*>(b));
    case 1:
        return std::to_string(*std::get<int*>(b));
    case 2:
        return *std::get<bool*>(b) ? "true" : "false";
    default:
        return *std::get<std::string*>(b);
    }
}

variable_spec& variable_builder::spec() {
    return table_->entries_[index_].spec;
}
variable_builder& variable_builder::unit(std::string u) {
    spec().unit = std::move(u);
    return *this;
}
variable_builder& variable_builder::display_unit(std::string u) {
    spec().display_unit = std::move(u);
    return *this;
}
variable_builder& variable_builder::describe(std::string text) {
    spec().description = std::move(text);
    return *this;
}
variable_builder& variable_builder::min(double v) {
    spec().min = v;
    return *this;
}
variable_builder& variable_builder::max(double v) {
    spec().max = v;
    return *this;
}
variable_builder& variable_builder::initial(initial_kind i) {
    spec().initial = i;
    return *this;
}
variable_builder& variable_builder::variability(enum variability v) {
    spec().variability = v;
    return *this;
}
variable_builder& variable_builder::depends_on(std::initializer_list<std::string_view> inputs) {
    for (auto name : inputs)
        spec().dependencies.emplace_back(name);
    return *this;
}

variable_builder variable_table::add(std::string name, binding ref, enum causality c, enum variability v) {
    if (name.empty())
        throw declaration_error("a variable needs a name");
    if (find(name) != npos)
        throw declaration_error("variable '" + name + "' is declared twice");
    const auto vr = static_cast<unsigned>(entries_.size());
    variable var;
    var.spec.name = std::move(name);
    var.spec.value_reference = vr;
    var.spec.type = type_of(ref);
    var.spec.causality = c;
    var.spec.variability = v;
    var.ref = ref;
    entries_.push_back(std::move(var));
    by_vr_[vr] = entries_.size() - 1;
    return {*this, entries_.size() - 1};
}

std::size_t variable_table::find(unsigned value_reference) const {
    const auto it = by_vr_.find(value_reference);
    return it == by_vr_.end() ? npos : it->second;
}

std::size_t variable_table::find(std::string_view name) const {
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        if (entries_[i].spec.name == name)
            return i;
    }
    return npos;
}

void variable_table::validate() const {
    for (const auto& v : entries_) {
        validate_declaration(v.spec);
        for (const auto* u : {&v.spec.unit, &v.spec.display_unit}) {
            if (u->empty())
                continue;
            if (u == &v.spec.unit && !find_unit(*u)) {
                throw declaration_error("variable '" + v.spec.name + "': unit '" + *u +
                                        "' has no definition in modelDescription/src/units.cpp");
            }
        }
        if (!v.spec.display_unit.empty()) {
            const auto def = find_unit(v.spec.unit);
            bool known = false;
            for (const auto& d : def->display_units)
                known = known || d.name == v.spec.display_unit;
            if (!known) {
                throw declaration_error("variable '" + v.spec.name + "': displayUnit '" +
                                        v.spec.display_unit + "' is not defined for unit '" + v.spec.unit +
                                        "'");
            }
        }
        for (const auto& dep : v.spec.dependencies) {
            const auto i = find(dep);
            if (i == npos || entries_[i].spec.causality != causality::input) {
                throw declaration_error("variable '" + v.spec.name + "': dependency '" + dep +
                                        "' is not an input of this model");
            }
        }
        if (type_of(v.ref) == var_type::string && !is_xml_text(*std::get<std::string*>(v.ref))) {
            throw declaration_error("variable '" + v.spec.name +
                                    "': start value contains a control character (XML 1.0 forbids it)");
        }
        const bool has_start = start_required(v.spec.causality, v.spec.variability, v.spec.initial);
        if (type_of(v.ref) == var_type::real && has_start && !std::isfinite(*std::get<double*>(v.ref)))
            throw declaration_error("variable '" + v.spec.name + "': start value is not finite");
        // A start value outside [min, max] could be neither set nor restored from an FMU state.
        if (has_start && (type_of(v.ref) == var_type::real || type_of(v.ref) == var_type::integer)) {
            const double start = type_of(v.ref) == var_type::real
                                     ? *std::get<double*>(v.ref)
                                     : static_cast<double>(*std::get<int*>(v.ref));
            if ((v.spec.min && start < *v.spec.min) || (v.spec.max && start > *v.spec.max)) {
                throw declaration_error("variable '" + v.spec.name + "': start value " + value_text(v.ref) +
                                        " lies outside [min, max]");
            }
        }
    }
}

std::optional<variable_spec> implicit_time(const variable_table& table) {
    for (const auto& v : table.entries()) {
        if (v.spec.causality == causality::independent)
            return std::nullopt;
    }
    if (table.find("time") != variable_table::npos) {
        throw declaration_error(
            "variable 'time' is not the independent variable, but FMI 3.0 needs one and "
            "the framework names it 'time': rename the variable or declare it independent");
    }
    // Built in one initialiser: GCC 12 warns falsely (-Wrestrict) on assigning short literals.
    variable_spec s{.name = std::string("time"),
                    .value_reference = static_cast<unsigned>(table.entries().size()),
                    .type = var_type::real,
                    .causality = causality::independent,
                    .variability = variability::continuous,
                    .initial = initial_kind::unspecified,
                    .unit = std::string("s"),
                    .display_unit = {},
                    .description = std::string("Simulation time (the independent variable)"),
                    .min = std::nullopt,
                    .max = std::nullopt,
                    .dependencies = {}};
    return s;
}

} // namespace flm::fmu
