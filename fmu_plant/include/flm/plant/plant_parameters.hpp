#pragma once
// Physical parameters of the rotary flexible link, paper Table 1, with the readings of
// docs/paper-notes.md (K_g = 70 for "14:5"; K_t = 0.00768; M is a mass per unit length).
// Units, admitted ranges and descriptions: flm/plant/table1.hpp.

namespace flm::plant {

struct plant_parameters {
    double B_eq = 0.004;   ///< high-gear viscous damping
    double J_eq = 0.00208; ///< equivalent high-gear inertia without load
    double eta_m = 0.69;   ///< motor efficiency
    double eta_g = 0.90;   ///< gearbox efficiency
    double K_m = 0.00768;  ///< back-emf constant
    double K_g = 70.0;     ///< high-gear ratio ("14:5" read as 14 x 5)
    double K_t = 0.00768;  ///< motor torque constant (Table 1 prints 0.00767; Eq. 3 needs 0.00768)
    double R_m = 2.6;      ///< armature resistance
    double M = 0.0549;     ///< link mass per unit length
    double K_s = 1.4;      ///< link stiffness
    double L = 0.5;        ///< link length (0.50, 0.75, 1.00 in the paper)

    /// Link inertia about the hub, J_link = M L^3 / 3 (uniform slender rod).
    [[nodiscard]] double J_link() const { return M * L * L * L / 3.0; }
};

} // namespace flm::plant
