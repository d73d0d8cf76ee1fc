#include "flm/plant/state_space.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flm::plant {
namespace {

void require_positive(double value, const char* name) {
    if (!std::isfinite(value) || value <= 0.0) {
        throw std::invalid_argument(std::string("state_space: parameter ") + name +
                                    " must be finite and positive, got " + std::to_string(value));
    }
}

} // namespace

state_space_model state_space(const plant_parameters& p) {
    require_positive(p.J_eq, "J_eq");
    require_positive(p.R_m, "R_m");
    require_positive(p.M, "M");
    require_positive(p.L, "L");
    require_positive(p.K_s, "K_s");
    require_positive(p.K_g, "K_g");
    require_positive(p.K_t, "K_t");
    require_positive(p.K_m, "K_m");
    require_positive(p.eta_m, "eta_m");
    require_positive(p.eta_g, "eta_g");
    if (!std::isfinite(p.B_eq) || p.B_eq < 0.0) {
        throw std::invalid_argument("state_space: parameter B_eq must be finite and non-negative, got " +
                                    std::to_string(p.B_eq));
    }

    const double J_link = p.J_link();
    const double motor_gain = p.eta_m * p.eta_g * p.K_t * p.K_g / (p.J_eq * p.R_m);
    // Back-emf and viscous damping seen at the hub, Eq. (1) row 3, column 3.
    const double damping =
        (p.eta_m * p.eta_g * p.K_t * p.K_m * p.K_g * p.K_g + p.B_eq * p.R_m) / (p.J_eq * p.R_m);

    state_space_model m;
    m.A.setZero();
    m.A(0, 2) = 1.0;
    m.A(1, 3) = 1.0;
    m.A(2, 1) = p.K_s / p.J_eq; // Eq. (1): 673.07 at Table 1
    m.A(2, 2) = -damping;       // Eq. (1): -35.11 (Eq. 3 prints -35.1667)
    m.A(3, 1) = -p.K_s * (p.J_eq + J_link) / (p.J_eq * J_link);
    m.A(3, 2) = damping;
    m.B << 0.0, 0.0, motor_gain, -motor_gain; // Eq. (1): 61.7325 at K_t = 0.00768
    m.E << 0.0, 0.0, 0.0, 1.0 / J_link;
    m.C << 1.0, 1.0, 0.0, 0.0; // Eq. (2): tip = theta + alpha
    return m;
}

} // namespace flm::plant
