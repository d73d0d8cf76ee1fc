#pragma once
// Exact zero-order-hold discretisation of x' = A x + B u with u held over [t, t + h]:
// x(t + h) = Phi x(t) + Gamma u(t), Phi = e^{A h}, Gamma = int_0^h e^{A s} ds B.
// Dynamic sizes: it serves the 4-state plant (Eq. 1), controllers and closed loops alike.
// Generic linear-systems code: it knows nothing of the plant or of FMI.

#include <Eigen/Core>

namespace flm::design {

struct zoh_result {
    Eigen::MatrixXd Phi;   ///< n x n state transition over one hold interval
    Eigen::MatrixXd Gamma; ///< n x m input matrix of the held input
};

/// Phi and Gamma from the exponential of the augmented matrix [[A, B], [0, 0]] h (Van Loan's form).
/// @param A n x n, n >= 1; @param B n x m (m may be 0); @param h hold interval, finite and > 0.
/// @throws std::invalid_argument on a non-square or empty A, mismatched B rows, non-finite entries,
///         or a bad h.
[[nodiscard]] zoh_result zoh_discretise(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                        const Eigen::Ref<const Eigen::MatrixXd>& B, double h);

} // namespace flm::design
