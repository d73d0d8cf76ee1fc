#pragma once
// Stabilising solution of the continuous algebraic Riccati equation A'X + XA - X G X + Q = 0 for any
// symmetric G (positive semidefinite for LQR, Eq. 5; indefinite for H-infinity, Eq. 14-15), from the stable
// invariant subspace of the Hamiltonian H = [A, -G; -Q, -A'] (STYLE.md 6.5).
//
// Method: Eigen has no reordered real Schur form, so the stable subspace comes from the matrix sign
// function sign(H), computed by the Newton iteration Z <- (c Z + (c Z)^-1) / 2 with determinant scaling
// c = |det Z|^(-1/2n) (Byers 1987; Kenney & Laub 1995). With W = sign(H), (W + I) [I; X] = 0, which is
// solved for X in the least-squares sense; X is then refined by Newton (Kleinman) steps on the residual,
// each a Lyapunov equation solved by a complex Schur (Bartels-Stewart) back substitution.

#include <Eigen/Core>

#include "flm/design/errors.hpp"

namespace flm::design {

struct care_options {
    double sign_tol = 1e-13; ///< relative change |Z_k+1 - Z_k|_1 / |Z_k+1|_1 that ends the sign iteration
    int max_sign_iterations = 100;    ///< the scaled iteration typically needs 6-15
    int max_newton_steps = 10;        ///< refinement steps; stops early when the residual stops decreasing
    double residual_tol = 1e-10;      ///< accepted relative residual (see relative_care_residual)
    double imaginary_axis_tol = 1e-9; ///< |Re(lambda)| <= tol * max(1, |H|_1) counts as on the axis
};

/// Result of solve_care.
struct care_result {
    Eigen::MatrixXd X;     ///< stabilising solution (symmetric; A - G X Hurwitz)
    double residual = 0.0; ///< relative residual |A'X + XA - XGX + Q|_F / (|Q| + 2|A||X| + |G||X|^2)
    double condition_estimate = 0.0; ///< estimate of the relative condition number of X (see below)
    int sign_iterations = 0;         ///< Newton iterations of the sign function
    int newton_steps = 0;            ///< Kleinman refinement steps applied
};

/// The Hamiltonian [A, -G; -Q, -A'] of A'X + XA - XGX + Q = 0. Preconditions: A, G, Q n x n.
[[nodiscard]] Eigen::MatrixXd hamiltonian_matrix(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& G,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& Q);

/// Smallest |Re(lambda)| over the eigenvalues of H, divided by max(1, |H|_1). A value <= imaginary_axis_tol
/// means H has (numerically) imaginary-axis eigenvalues and the Riccati equation has no stabilising solution.
[[nodiscard]] double hamiltonian_axis_distance(const Eigen::Ref<const Eigen::MatrixXd>& H);

/// Solves A' X + X A + C = 0 (C symmetric) for A with no two eigenvalues summing to zero (e.g. A Hurwitz).
/// @throws std::invalid_argument on size mismatch, design_error if A' X + X A is (numerically) singular.
[[nodiscard]] Eigen::MatrixXd solve_lyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                             const Eigen::Ref<const Eigen::MatrixXd>& C);

/// Stabilising solution X of A'X + XA - X G X + Q = 0 (Eq. 5 with G = B R^-1 B'; Eq. 14-15).
/// condition_estimate = |Omega^-1| (|Q| + 2 |A| |X| + |G| |X|^2) / |X| (Frobenius norms), with Omega the
/// Lyapunov operator of A - G X and |Omega^-1| from 8 power iterations: a first-order relative
/// perturbation bound (Kenney & Hewer), an estimate rather than a guaranteed bound.
/// @throws std::invalid_argument if A, G, Q are not n x n, not finite, or G, Q not symmetric.
/// @throws design_error "Hamiltonian has eigenvalues on the imaginary axis" (no stabilising solution:
///         check stabilisability of (A, G) and detectability of (Q, A), or gamma too small), if the sign
///         iteration does not converge, if [I; X] is not a graph basis, if the residual exceeds
///         residual_tol, or if A - G X is not Hurwitz.
[[nodiscard]] care_result solve_care(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                     const Eigen::Ref<const Eigen::MatrixXd>& G,
                                     const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                     const care_options& options = {});

} // namespace flm::design
