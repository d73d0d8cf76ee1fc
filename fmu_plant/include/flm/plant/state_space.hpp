#pragma once
// The linear model of paper Eq. (1)-(2): x = [theta, alpha, theta_dot, alpha_dot].

#include <Eigen/Core>

#include "flm/plant/plant_parameters.hpp"

namespace flm::plant {

/// x' = A x + B V_m + E tau_d,  tip = C x.
struct state_space_model {
    Eigen::Matrix4d A;
    Eigen::Vector4d B;    ///< motor voltage V_m (V)
    Eigen::Vector4d E;    ///< external torque on the link tau_d (N.m)
    Eigen::RowVector4d C; ///< tip angle theta + alpha (paper's C)
};

/// Builds Eq. (1)-(2) from physical parameters. The disturbance torque enters the link's
/// equation only: J_link (theta'' + alpha'') = -K_s alpha + tau_d.
/// @throws std::invalid_argument if a parameter is not finite or a physical constant is not positive.
[[nodiscard]] state_space_model state_space(const plant_parameters& p);

} // namespace flm::plant
