#include "flm/plant/table1_variables.hpp"

#include <string>

#include "flm/plant/table1.hpp"

namespace flm::plant {

void declare_table1(fmu::variable_table& table, plant_parameters& p, const table1_naming& naming) {
    for (const parameter_descriptor& d : table1()) {
        const bool length = d.value == &plant_parameters::L;
        const std::string_view name = length ? naming.length_name : d.name;
        const std::string_view text =
            length && !naming.length_description.empty() ? naming.length_description : d.description;
        auto v =
            table.add(std::string(name), &(p.*d.value), fmu::causality::parameter, fmu::variability::fixed);
        v.min(d.min).max(d.max).describe(std::string(naming.description_prefix) + std::string(text));
        if (!d.unit.empty())
            v.unit(std::string(d.unit));
        if (!d.display_unit.empty())
            v.display_unit(std::string(d.display_unit));
    }
}

} // namespace flm::plant
