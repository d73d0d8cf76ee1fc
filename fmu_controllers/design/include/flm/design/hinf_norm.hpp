#pragma once
// H-infinity norm of a stable LTI system, the quantity of paper Eq. (13) and Fig. 6.

#include <Eigen/Core>

#include "flm/design/errors.hpp"

namespace flm::design {

/// Largest singular value of C (j omega I - A)^-1 B + D at one frequency omega (rad/s).
/// @throws std::invalid_argument on inconsistent sizes.
[[nodiscard]] double sigma_max_at(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                  const Eigen::Ref<const Eigen::MatrixXd>& B,
                                  const Eigen::Ref<const Eigen::MatrixXd>& C,
                                  const Eigen::Ref<const Eigen::MatrixXd>& D, double omega);

/// Eq. (13), corrected (docs/paper-notes.md): ||C (sI - A)^-1 B + D||_inf. gamma > ||G||_inf iff the
/// Hamiltonian
///   H = [A - B R^-1 D'C, -gamma B R^-1 B'; gamma C' S^-1 C, -A' + C'D R^-1 B'],
///   R = D'D - gamma^2 I, S = DD' - gamma^2 I (for D = 0 this is [A, B B'/gamma; -C'C/gamma, -A'], similar
///   to the printed Eq. 13 with -C'C), has no imaginary-axis eigenvalues. The two-step iteration of Boyd,
///   Balakrishnan & Bruinsma-Steinbuch raises a lower bound (sigma_max at the midpoints of the crossing
///   frequencies) until gamma = (1 + 2 rel_tol) lb has no crossings; the midpoint of [lb, gamma] is
///   returned, so the relative error is <= rel_tol.
/// @return the norm, or +infinity if A has an eigenvalue with Re >= 0 (the norm of an unstable system is
///         not finite; uncontrollable or unobservable unstable modes also give +infinity, by design).
///         For an empty A the result is sigma_max(D).
/// @throws std::invalid_argument on inconsistent sizes or non-finite entries or rel_tol <= 0.
/// @throws design_error if the iteration does not converge in 100 steps.
[[nodiscard]] double hinf_norm(const Eigen::Ref<const Eigen::MatrixXd>& A,
                               const Eigen::Ref<const Eigen::MatrixXd>& B,
                               const Eigen::Ref<const Eigen::MatrixXd>& C,
                               const Eigen::Ref<const Eigen::MatrixXd>& D, double rel_tol = 1e-8);

} // namespace flm::design
