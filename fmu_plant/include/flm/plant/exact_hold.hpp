#pragma once
// Exact solution of paper Eq. (1) with both inputs held over a step (the FMU's zero-order hold):
//   x(t + h) = Phi(h) x(t) + Gamma(h) [V_m; tau_d],  [Phi, Gamma] from zoh_discretise(A, [B E], h).
// Exact to round-off for this linear plant, and a 4x4 product per step instead of a restarted
// multistep integration: the fast alternative to cvode_integrator (plant parameter solver).

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "flm/plant/state_space.hpp"

namespace flm::plant {

class exact_hold_stepper {
public:
    /// @throws std::invalid_argument on non-finite model entries.
    explicit exact_hold_stepper(const state_space_model& m);

    /// x <- x(t + h) with V_m and tau_d held. Phi and Gamma are computed once per distinct h and kept
    /// for the last few (a fixed step, plus the two parts of a step split at a disturbance).
    /// @throws std::invalid_argument unless h is finite and > 0 and the inputs are finite.
    void advance(double h, double V_m, double tau_d, Eigen::Vector4d& x);

    /// Matrix exponentials computed so far (each distinct h not in the cache costs one).
    [[nodiscard]] std::size_t discretisations() const noexcept { return discretisations_; }

private:
    struct hold {
        double h = 0.0; ///< 0: empty slot
        Eigen::Matrix4d Phi;
        Eigen::Matrix<double, 4, 2> Gamma;
    };
    const hold& hold_for(double h);

    Eigen::Matrix4d A_;
    Eigen::Matrix<double, 4, 2> BE_;
    std::array<hold, 4> cache_{};
    std::size_t next_slot_ = 0;
    std::size_t discretisations_ = 0;
};

} // namespace flm::plant
