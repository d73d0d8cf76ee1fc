#pragma once
// Linear-quadratic regulator, paper Eq. (4)-(7).

#include <Eigen/Core>

#include "flm/design/hamiltonian_care.hpp"

namespace flm::design {

struct lqr_result {
    Eigen::MatrixXd K; ///< Eq. (4): K = R^-1 B' P, u = -K x (m x n)
    Eigen::MatrixXd P; ///< Eq. (5): stabilising solution of A'P + PA - P B R^-1 B' P + Q = 0
    care_result care;  ///< residual, condition estimate and iteration counts of the Riccati solve
};

/// Eq. (4)-(5): LQR gain for x' = A x + B u minimising the integral of x'Qx + u'Ru.
/// @throws std::invalid_argument if sizes mismatch (A n x n, B n x m, Q n x n, R m x m), Q or R is not
///         symmetric, Q is not positive semidefinite, or R is not positive definite.
/// @throws design_error if (A, B) is not stabilisable or (Q, A) not detectable (the message names the mode),
///         or if the Riccati solve fails its checks.
[[nodiscard]] lqr_result lqr(const Eigen::Ref<const Eigen::MatrixXd>& A,
                             const Eigen::Ref<const Eigen::MatrixXd>& B,
                             const Eigen::Ref<const Eigen::MatrixXd>& Q,
                             const Eigen::Ref<const Eigen::MatrixXd>& R);

} // namespace flm::design
