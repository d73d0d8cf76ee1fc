#include "flm/fmu/units.hpp"

#include <array>
#include <numbers>

namespace flm::fmu {
namespace {

unit_def make(const char* name, int kg, int m, int s, int A, int rad,
              std::vector<display_unit_def> disp = {}) {
    unit_def u;
    u.name = name;
    u.kg = kg;
    u.m = m;
    u.s = s;
    u.A = A;
    u.rad = rad;
    u.display_units = std::move(disp);
    return u;
}

} // namespace

std::optional<unit_def> find_unit(std::string_view name) {
    constexpr double deg_per_rad = 180.0 / std::numbers::pi;
    // Exponents of kg, m, s, A, rad. Names follow FMI's examples ("N.m", "kg.m2").
    const std::array<unit_def, 18> units = {
        make("rad", 0, 0, 0, 0, 1, {{"deg", deg_per_rad, 0.0}}),
        make("rad/s", 0, 0, -1, 0, 1, {{"deg/s", deg_per_rad, 0.0}}),
        make("rad/s2", 0, 0, -2, 0, 1),
        make("s", 0, 0, 1, 0, 0),
        make("1/s", 0, 0, -1, 0, 0),
        make("m", 0, 1, 0, 0, 0, {{"cm", 100.0, 0.0}}),
        make("kg/m", 1, -1, 0, 0, 0),
        make("kg.m2", 1, 2, 0, 0, 0),
        make("V", 1, 2, -3, -1, 0),
        make("A", 0, 0, 0, 1, 0),
        make("Ohm", 1, 2, -3, -2, 0),
        make("N.m", 1, 2, -2, 0, 0),
        make("N.m/rad", 1, 2, -2, 0, -1),
        make("N.m.s/rad", 1, 2, -1, 0, -1),
        make("N.m/A", 1, 2, -2, -1, 0),
        make("V.s/rad", 1, 2, -2, -1, -1),
        make("V/rad", 1, 2, -3, -1, -1),
        make("1/rad", 0, 0, 0, 0, -1),
    };
    for (const auto& u : units) {
        if (u.name == name)
            return u;
    }
    return std::nullopt;
}

} // namespace flm::fmu
