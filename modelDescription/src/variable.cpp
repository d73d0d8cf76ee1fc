#include "flm/fmu/variable.hpp"

namespace flm::fmu {

std::string_view to_string(var_type t) {
    switch (t) {
    case var_type::real:
        return "Real";
    case var_type::integer:
        return "Integer";
    case var_type::boolean:
        return "Boolean";
    case var_type::string:
        return "String";
    }
    return "?";
}

std::string_view fmi3_type_name(var_type t) {
    switch (t) {
    case var_type::real:
        return "Float64";
    case var_type::integer:
        return "Int32";
    case var_type::boolean:
        return "Boolean";
    case var_type::string:
        return "String";
    }
    return "?";
}

std::string_view to_string(causality c) {
    switch (c) {
    case causality::parameter:
        return "parameter";
    case causality::calculated_parameter:
        return "calculatedParameter";
    case causality::input:
        return "input";
    case causality::output:
        return "output";
    case causality::local:
        return "local";
    case causality::independent:
        return "independent";
    }
    return "?";
}

std::string_view to_string(variability v) {
    switch (v) {
    case variability::constant:
        return "constant";
    case variability::fixed:
        return "fixed";
    case variability::tunable:
        return "tunable";
    case variability::discrete:
        return "discrete";
    case variability::continuous:
        return "continuous";
    }
    return "?";
}

std::string_view to_string(initial_kind i) {
    switch (i) {
    case initial_kind::unspecified:
        return "";
    case initial_kind::exact:
        return "exact";
    case initial_kind::approx:
        return "approx";
    case initial_kind::calculated:
        return "calculated";
    }
    return "?";
}

} // namespace flm::fmu
