#include "flm/plant/table1.hpp"

#include <array>

namespace flm::plant {
namespace {

using p = plant_parameters;

// Admitted ranges: every physical constant within a factor of two of Table 1 either way (the
// efficiencies from 0.3 to 1, the damping from 0), the link length over the project's sweeps
// (examples/sweep: 0.30 to 1.20 m) with 5 cm either way, so that a computed grid point is never refused
// for a round-off (0.5 + 7 x 0.1 is 1.2000000000000002). Both plant solvers are verified against an
// independent solution at each end and at the corners of this box (tests/unit/plant/plant_accuracy_test.cpp).
constexpr std::array<parameter_descriptor, 11> entries{{
    {"B_eq", &p::B_eq, "N.m.s/rad", "", 0.0, 0.008, "High-gear viscous damping (Table 1)"},
    {"J_eq", &p::J_eq, "kg.m2", "", 0.00104, 0.00416, "Equivalent high-gear inertia without load"},
    {"eta_m", &p::eta_m, "", "", 0.3, 1.0, "Motor efficiency"},
    {"eta_g", &p::eta_g, "", "", 0.3, 1.0, "Gearbox efficiency"},
    {"K_m", &p::K_m, "V.s/rad", "", 0.00384, 0.01536, "Back-emf constant"},
    {"K_g", &p::K_g, "", "", 35.0, 140.0, "High-gear ratio (Table 1's \"14:5\" read as 14 x 5 = 70)"},
    {"K_t", &p::K_t, "N.m/A", "", 0.00384, 0.01536,
     "Motor torque constant (0.00768 reproduces Eq. 3's B; Table 1 prints 0.00767)"},
    {"R_m", &p::R_m, "Ohm", "", 1.3, 5.2, "Armature resistance"},
    {"M", &p::M, "kg/m", "", 0.02745, 0.1098, "Link mass per unit length"},
    {"K_s", &p::K_s, "N.m/rad", "", 0.7, 2.8, "Link stiffness"},
    {"L", &p::L, "m", "cm", 0.25, 1.25, "Link length (0.50, 0.75 or 1.00 in the paper)"},
}};

} // namespace

std::span<const parameter_descriptor> table1() {
    return entries;
}

} // namespace flm::plant
