#include "flm/fmu/rules.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "flm/fmu/errors.hpp"

namespace flm::fmu {
namespace {

// The cells of FMI 2.0's causality x variability table (section 2.2.7), letters as there.
enum class cell { illegal, A, B, C, D, E, F };

cell classify(causality c, variability v) {
    using C = causality;
    using V = variability;
    switch (v) {
    case V::constant:
        return (c == C::output || c == C::local) ? cell::A : cell::illegal;
    case V::fixed:
    case V::tunable:
        if (c == C::parameter)
            return cell::B;
        if (c == C::calculated_parameter || c == C::local)
            return cell::C;
        return cell::illegal;
    case V::discrete:
        if (c == C::input)
            return cell::D;
        if (c == C::output || c == C::local)
            return cell::E;
        return cell::illegal;
    case V::continuous:
        if (c == C::input)
            return cell::D;
        if (c == C::output || c == C::local)
            return cell::E;
        if (c == C::independent)
            return cell::F;
        return cell::illegal;
    }
    return cell::illegal;
}

} // namespace

bool is_xml_text(std::string_view text) {
    for (const unsigned char c : text) {
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r')
            return false;
    }
    return true;
}

bool is_legal_combination(causality c, variability v) {
    return classify(c, v) != cell::illegal;
}

initial_kind default_initial(causality c, variability v) {
    switch (classify(c, v)) {
    case cell::A:
    case cell::B:
        return initial_kind::exact;
    case cell::C:
    case cell::E:
        return initial_kind::calculated;
    default:
        return initial_kind::unspecified;
    }
}

bool is_allowed_initial(causality c, variability v, initial_kind i) {
    if (i == initial_kind::unspecified)
        return is_legal_combination(c, v);
    switch (classify(c, v)) {
    case cell::A:
    case cell::B:
        return i == initial_kind::exact;
    case cell::C:
        return i == initial_kind::approx || i == initial_kind::calculated;
    case cell::E:
        return true;
    default:
        return false; // D, F: initial must not be given
    }
}

initial_kind effective_initial(causality c, variability v, initial_kind i) {
    return i == initial_kind::unspecified ? default_initial(c, v) : i;
}

bool start_required(causality c, variability v, initial_kind i) {
    if (c == causality::input)
        return true;
    if (c == causality::independent)
        return false;
    const initial_kind e = effective_initial(c, v, i);
    return e == initial_kind::exact || e == initial_kind::approx;
}

void validate_declaration(const variable_spec& s) {
    const std::string who = "variable '" + s.name + "': ";
    if (!is_legal_combination(s.causality, s.variability)) {
        throw declaration_error(who + "causality=\"" + std::string(to_string(s.causality)) +
                                "\" with variability=\"" + std::string(to_string(s.variability)) +
                                "\" is not allowed by FMI 2.0 (section 2.2.7)");
    }
    if (!is_allowed_initial(s.causality, s.variability, s.initial)) {
        throw declaration_error(who + "initial=\"" + std::string(to_string(s.initial)) +
                                "\" is not allowed for causality=\"" + std::string(to_string(s.causality)) +
                                "\", variability=\"" + std::string(to_string(s.variability)) + "\"");
    }
    if (s.causality == causality::independent && s.type != var_type::real) {
        throw declaration_error(who + "the independent variable must be of type Real");
    }
    if (s.type != var_type::real && s.variability == variability::continuous) {
        throw declaration_error(who + "only Real variables can be continuous (FMI 2.0 section 2.2.7)");
    }
    if (s.type != var_type::real && (!s.unit.empty() || !s.display_unit.empty())) {
        throw declaration_error(who + "only Real variables have units");
    }
    if (!s.display_unit.empty() && s.unit.empty()) {
        throw declaration_error(who + "a displayUnit needs a unit");
    }
    if ((s.min || s.max) && (s.type == var_type::boolean || s.type == var_type::string)) {
        throw declaration_error(who + "min and max apply to Real and Integer variables only");
    }
    if (s.type == var_type::integer) {
        for (const auto& bound : {s.min, s.max}) {
            if (bound && (std::trunc(*bound) != *bound || *bound < std::numeric_limits<int>::min() ||
                          *bound > std::numeric_limits<int>::max())) {
                throw declaration_error(who +
                                        "an Integer bound must be a whole number within the range of int");
            }
        }
    }
    if (!is_xml_text(s.name) || !is_xml_text(s.description) || !is_xml_text(s.unit) ||
        !is_xml_text(s.display_unit)) {
        throw declaration_error(who + "name, description and units must not contain control characters "
                                      "(XML 1.0 forbids them)");
    }
    if (s.min && s.max && *s.min > *s.max) {
        throw declaration_error(who + "min is greater than max");
    }
    if (!s.dependencies.empty() && s.causality != causality::output) {
        throw declaration_error(who + "only outputs declare dependencies in this framework");
    }
}

} // namespace flm::fmu
