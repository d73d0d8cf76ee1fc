#pragma once
// Table 1 (flm/plant/table1.hpp) declared as FMU parameters: the one loop that turns the descriptor
// table into variables, used by the plant FMU and by every controller's design plant.

#include <string_view>

#include "flm/fmu/variable_table.hpp"
#include "flm/plant/plant_parameters.hpp"

namespace flm::plant {

/// How a model names and describes its copy of Table 1.
struct table1_naming {
    std::string_view description_prefix; ///< put before every description, e.g. "Plant for the design: "
    std::string_view length_name = "L";  ///< the name of L (a controller's design length: "L_design")
    std::string_view length_description; ///< empty: Table 1's description of L
};

/// Declares each Table 1 entry as a fixed Real parameter bound to its member of p, with its unit,
/// display unit, admitted range (min/max) and description. p's values are the start values.
void declare_table1(fmu::variable_table& table, plant_parameters& p, const table1_naming& naming = {});

} // namespace flm::plant
