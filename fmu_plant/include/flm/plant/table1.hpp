#pragma once
// Table 1 as the FMUs declare it, written once: the plant FMU's parameters and every controller's
// "design plant" come from this table (names, units, admitted ranges, descriptions); the start values
// are plant_parameters' defaults. FMI-free: the FMUs turn each entry into a variable declaration.

#include <span>
#include <string_view>

#include "flm/plant/plant_parameters.hpp"

namespace flm::plant {

struct parameter_descriptor {
    std::string_view name;           ///< the FMU variable's name, e.g. "K_s"
    double plant_parameters::*value; ///< where the value lives; its default is the start value
    std::string_view unit;           ///< FMI unit name, e.g. "N.m/rad"; empty: dimensionless
    std::string_view display_unit;   ///< empty: none
    double min;                      ///< admitted range [min, max] (fmu_plant/README.md, "Admitted ranges")
    double max;
    std::string_view description;
};

/// The eleven parameters of Table 1 in declaration order (which fixes the FMUs' value references).
[[nodiscard]] std::span<const parameter_descriptor> table1();

} // namespace flm::plant
