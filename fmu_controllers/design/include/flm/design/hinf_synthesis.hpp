#pragma once
// H-infinity output-feedback synthesis, paper Eq. (9)-(15) with the corrections of docs/paper-notes.md: gamma
// iteration on the two Riccati equations and the Glover-Doyle central controller (Zhou, Doyle & Glover,
// Robust and Optimal Control, Thm. 16.4 / 17.1 form with its gamma^-2 factors).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "flm/design/errors.hpp"

namespace flm::design {

/// Eq. (9): x' = A x + B1 w + B2 u,  z = C1 x + D11 w + D12 u,  y = C2 x + D21 w + D22 u.
struct generalised_plant {
    Eigen::MatrixXd A, B1, B2, C1, C2, D11, D12, D21, D22;
};

/// A strictly proper or proper LTI controller x_k' = A_k x_k + B_k y, u = C_k x_k + D_k y.
struct state_space_controller {
    Eigen::MatrixXd A_k, B_k, C_k, D_k;
};

struct hinf_options {
    double gamma_rel_tol = 1e-6; ///< bisection stops when gamma_hi / gamma_lo - 1 <= this
    double delta = 0.05;         ///< final design at gamma = (1 + delta) * gamma_opt_estimate (backs off from
                                 ///< the optimum, where Z = (I - gamma^-2 Y X)^-1 blows up)
    double gamma_start = 1.0;    ///< first gamma tried; doubled/halved to bracket the optimum
    double gamma_max = 1e8;      ///< no feasible gamma up to this throws design_error
    double psd_tol = 1e-9;       ///< relative tolerance of the X_inf >= 0, Y_inf >= 0 tests
};

/// Why a gamma failed, one distinct reason per check (STYLE.md 6.5).
enum class hinf_failure {
    none,                         ///< feasible
    x_hamiltonian_imaginary_axis, ///< X Hamiltonian has eigenvalues on the imaginary axis
    x_riccati_failed, ///< X Riccati: no stabilising solution (subspace not a graph, residual, ...)
    x_not_psd,        ///< X_inf is not positive semidefinite
    y_hamiltonian_imaginary_axis, ///< Y Hamiltonian has eigenvalues on the imaginary axis
    y_riccati_failed,             ///< Y Riccati: no stabilising solution
    y_not_psd,                    ///< Y_inf is not positive semidefinite
    spectral_radius,              ///< rho(X_inf Y_inf) >= gamma^2
};

/// Short fixed text of a failure reason, e.g. "X_inf is not positive semidefinite".
[[nodiscard]] const char* to_string(hinf_failure reason);

/// One gamma test of the iteration (the log of hinf_result).
struct gamma_iteration {
    double gamma = 0.0;
    hinf_failure failure = hinf_failure::none;
    std::string message; ///< to_string(failure) plus the numbers (eigenvalue, rho, ...)
    [[nodiscard]] bool feasible() const { return failure == hinf_failure::none; }
};

struct hinf_result {
    double gamma = 0.0;              ///< gamma of the returned controller, (1 + delta) gamma_opt_estimate
    double gamma_opt_estimate = 0.0; ///< smallest feasible gamma found (within gamma_rel_tol of the optimum)
    Eigen::MatrixXd X_inf, Y_inf;    ///< Eq. (14)-(15) at gamma, for the normalised plant
    state_space_controller controller; ///< central controller from y to u (in the caller's units)
    std::vector<gamma_iteration> log;  ///< every gamma tested, in order, with its failure reason
};

/// Checks the assumptions of the central-controller formulas and throws design_error naming the first that
/// fails: (A, B2) stabilisable; (C2, A) detectable; D12 full column rank; D21 full row rank; D12'C1 = 0;
/// B1 D21' = 0; D11 = 0; D22 = 0; no imaginary-axis mode of A unobservable from C1 or uncontrollable from B1
/// (with the orthogonality conditions these are the two j-omega-axis rank conditions).
/// @throws std::invalid_argument if the blocks' sizes are inconsistent or an entry is not finite.
void check_hinf_assumptions(const generalised_plant& P);

/// One gamma test of Eq. (14)-(15) plus the coupling condition, on a plant that satisfies the assumptions.
/// X_inf / Y_inf are filled when computed. Never throws for an infeasible gamma; that is the failure field.
[[nodiscard]] gamma_iteration hinf_test_gamma(const generalised_plant& P, double gamma,
                                              Eigen::MatrixXd* X_inf = nullptr,
                                              Eigen::MatrixXd* Y_inf = nullptr, double psd_tol = 1e-9);

/// Eq. (9)-(15): gamma bisection and the Glover-Doyle central controller
///   F = -B2'X, L = -Y C2', Z = (I - gamma^-2 Y X)^-1,
///   A_k = A + gamma^-2 B1 B1' X + B2 F + Z L C2,  B_k = -Z L,  C_k = F,  D_k = 0,
/// on the plant normalised to D12'D12 = I, D21 D21' = I (u and y rescaled by the inverse square roots of
/// D12'D12 and D21 D21', and the controller scaled back). The closed loop is stable with
/// ||T_zw||_inf < gamma.
/// @throws std::invalid_argument for inconsistent sizes or bad options; design_error if an assumption
///         fails (check_hinf_assumptions), or no gamma <= gamma_max is feasible.
[[nodiscard]] hinf_result hinf_synthesis(const generalised_plant& P, const hinf_options& options = {});

} // namespace flm::design
