#pragma once
// The units our models use, with their SI base-unit exponents for <UnitDefinitions>.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flm::fmu {

struct display_unit_def {
    std::string name;
    double factor = 1.0;
    double offset = 0.0;
};

struct unit_def {
    std::string name;
    int kg = 0, m = 0, s = 0, A = 0, K = 0, mol = 0, cd = 0, rad = 0;
    double factor = 1.0;
    std::vector<display_unit_def> display_units;
};

/// The definition of a unit name, or nothing if the framework does not know it.
[[nodiscard]] std::optional<unit_def> find_unit(std::string_view name);

} // namespace flm::fmu
