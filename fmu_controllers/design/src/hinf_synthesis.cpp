#include "flm/design/hinf_synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "flm/design/checks.hpp"
#include "flm/design/hamiltonian_care.hpp"

namespace flm::design {

const char* to_string(hinf_failure reason) {
    switch (reason) {
    case hinf_failure::none:
        return "feasible";
    case hinf_failure::x_hamiltonian_imaginary_axis:
        return "X Hamiltonian has eigenvalues on the imaginary axis";
    case hinf_failure::x_riccati_failed:
        return "X Riccati equation has no stabilising solution";
    case hinf_failure::x_not_psd:
        return "X_inf is not positive semidefinite";
    case hinf_failure::y_hamiltonian_imaginary_axis:
        return "Y Hamiltonian has eigenvalues on the imaginary axis";
    case hinf_failure::y_riccati_failed:
        return "Y Riccati equation has no stabilising solution";
    case hinf_failure::y_not_psd:
        return "Y_inf is not positive semidefinite";
    case hinf_failure::spectral_radius:
        return "rho(X_inf Y_inf) >= gamma^2";
    }
    return "unknown";
}

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

void check_sizes(const generalised_plant& P) {
    require_square(P.A, "A of the generalised plant");
    const Eigen::Index n = P.A.rows();
    FLM_DESIGN_THROW_UNLESS(P.B1.rows() == n && P.B1.cols() > 0,
                            "B1 must be n x m1 with m1 >= 1 (n = rows of A)");
    FLM_DESIGN_THROW_UNLESS(P.B2.rows() == n && P.B2.cols() > 0, "B2 must be n x m2 with m2 >= 1");
    FLM_DESIGN_THROW_UNLESS(P.C1.cols() == n && P.C1.rows() > 0, "C1 must be p1 x n with p1 >= 1");
    FLM_DESIGN_THROW_UNLESS(P.C2.cols() == n && P.C2.rows() > 0, "C2 must be p2 x n with p2 >= 1");
    const Eigen::Index m1 = P.B1.cols(), m2 = P.B2.cols(), p1 = P.C1.rows(), p2 = P.C2.rows();
    require_size(P.D11, p1, m1, "D11 (p1 x m1)");
    require_size(P.D12, p1, m2, "D12 (p1 x m2)");
    require_size(P.D21, p2, m1, "D21 (p2 x m1)");
    require_size(P.D22, p2, m2, "D22 (p2 x m2)");
    for (const auto* M : {&P.A, &P.B1, &P.B2, &P.C1, &P.C2, &P.D11, &P.D12, &P.D21, &P.D22}) {
        require_finite(*M, "a block of the generalised plant");
    }
}

double max_abs(const Eigen::MatrixXd& M) {
    return M.size() == 0 ? 0.0 : M.cwiseAbs().maxCoeff();
}

[[noreturn]] void assumption_failed(const std::string& assumption, const std::string& detail) {
    throw design_error("flm::design::hinf_synthesis: assumption " + assumption + " fails: " + detail);
}

// Plant scaled so that D12'D12 = I and D21 D21' = I; Su = (D12'D12)^-1/2, Sy = (D21 D21')^-1/2.
struct normalised {
    generalised_plant P;
    Eigen::MatrixXd Su, Sy;
};

normalised normalise(const generalised_plant& P) {
    normalised N{P, {}, {}};
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eu(P.D12.transpose() * P.D12);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ey(P.D21 * P.D21.transpose());
    N.Su = eu.operatorInverseSqrt();
    N.Sy = ey.operatorInverseSqrt();
    N.P.B2 = P.B2 * N.Su;
    N.P.D12 = P.D12 * N.Su;
    N.P.C2 = N.Sy * P.C2;
    N.P.D21 = N.Sy * P.D21;
    return N;
}

gamma_iteration test_normalised(const generalised_plant& P, double gamma, Eigen::MatrixXd* X_out,
                                Eigen::MatrixXd* Y_out, double psd_tol) {
    gamma_iteration it;
    it.gamma = gamma;
    const double g2 = 1.0 / (gamma * gamma);
    auto fail = [&](hinf_failure f, const std::string& detail) {
        it.failure = f;
        it.message = std::string(to_string(f)) + (detail.empty() ? "" : " (" + detail + ")");
        return it;
    };
    const care_options copt;
    // Eq. (14): A'X + XA - X (B2 B2' - gamma^-2 B1 B1') X + C1'C1 = 0.
    const Eigen::MatrixXd GX = P.B2 * P.B2.transpose() - g2 * P.B1 * P.B1.transpose();
    const Eigen::MatrixXd QX = P.C1.transpose() * P.C1;
    const double dx = hamiltonian_axis_distance(hamiltonian_matrix(P.A, GX, QX));
    if (dx <= copt.imaginary_axis_tol) {
        return fail(hinf_failure::x_hamiltonian_imaginary_axis, "relative distance " + std::to_string(dx));
    }
    Eigen::MatrixXd X;
    try {
        X = solve_care(P.A, GX, QX, copt).X;
    } catch (const design_error& e) {
        return fail(hinf_failure::x_riccati_failed, e.what());
    }
    if (X_out != nullptr) {
        *X_out = X;
    }
    if (!is_positive_semidefinite(X, psd_tol)) {
        return fail(hinf_failure::x_not_psd, "min eigenvalue " + std::to_string(min_symmetric_eigenvalue(X)));
    }
    // Eq. (15), the dual: A Y + Y A' - Y (C2'C2 - gamma^-2 C1'C1) Y + B1 B1' = 0.
    const Eigen::MatrixXd At = P.A.transpose();
    const Eigen::MatrixXd GY = P.C2.transpose() * P.C2 - g2 * QX;
    const Eigen::MatrixXd QY = P.B1 * P.B1.transpose();
    const double dy = hamiltonian_axis_distance(hamiltonian_matrix(At, GY, QY));
    if (dy <= copt.imaginary_axis_tol) {
        return fail(hinf_failure::y_hamiltonian_imaginary_axis, "relative distance " + std::to_string(dy));
    }
    Eigen::MatrixXd Y;
    try {
        Y = solve_care(At, GY, QY, copt).X;
    } catch (const design_error& e) {
        return fail(hinf_failure::y_riccati_failed, e.what());
    }
    if (Y_out != nullptr) {
        *Y_out = Y;
    }
    if (!is_positive_semidefinite(Y, psd_tol)) {
        return fail(hinf_failure::y_not_psd, "min eigenvalue " + std::to_string(min_symmetric_eigenvalue(Y)));
    }
    const double rho = eigenvalues(X * Y, "X_inf Y_inf").cwiseAbs().maxCoeff();
    if (!(rho < gamma * gamma)) {
        return fail(hinf_failure::spectral_radius,
                    "rho = " + std::to_string(rho) + ", gamma^2 = " + std::to_string(gamma * gamma));
    }
    it.message = to_string(hinf_failure::none);
    return it;
}

} // namespace

void check_hinf_assumptions(const generalised_plant& P) {
    check_sizes(P);
    const Eigen::Index n = P.A.rows();
    if (const auto mode = find_uncontrollable_mode(P.A, P.B2, -stability_margin, inf)) {
        assumption_failed("(A, B2) stabilisable", "the mode lambda = " + format_complex(*mode) +
                                                      " is not stable and not controllable from u; check B2");
    }
    if (const auto mode = find_unobservable_mode(P.C2, P.A, -stability_margin, inf)) {
        assumption_failed("(C2, A) detectable",
                          "the mode lambda = " + format_complex(*mode) +
                              " is not stable and not seen by the measurements y; measure a state it moves "
                              "(e.g. theta for the hub integrator, lambda = 0)");
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> s12(P.D12);
    const Eigen::JacobiSVD<Eigen::MatrixXd> s21(P.D21);
    const auto rank_ok = [](const Eigen::JacobiSVD<Eigen::MatrixXd>& s, Eigen::Index needed) {
        const auto& sv = s.singularValues();
        return sv.size() >= needed && sv(needed - 1) > 1e-10 * std::max(1.0, sv(0));
    };
    if (P.D12.rows() < P.D12.cols() || !rank_ok(s12, P.D12.cols())) {
        assumption_failed("D12 full column rank", "every control input must be weighted in z (D12'D12 > 0)");
    }
    if (P.D21.cols() < P.D21.rows() || !rank_ok(s21, P.D21.rows())) {
        assumption_failed("D21 full row rank",
                          "every measurement needs its own noise input in w (D21 D21' > 0)");
    }
    const double tol = 1e-12;
    if (max_abs(P.D12.transpose() * P.C1) > tol * std::max(1.0, max_abs(P.D12) * max_abs(P.C1))) {
        assumption_failed("D12'C1 = 0",
                          "the control weight and the state weights must use separate rows of z");
    }
    if (max_abs(P.B1 * P.D21.transpose()) > tol * std::max(1.0, max_abs(P.B1) * max_abs(P.D21))) {
        assumption_failed("B1 D21' = 0",
                          "process disturbances and measurement noise must be separate inputs of w");
    }
    if (max_abs(P.D11) > 0.0) {
        assumption_failed("D11 = 0", "the central-controller formulas used here need no direct w -> z path");
    }
    if (max_abs(P.D22) > 0.0) {
        assumption_failed("D22 = 0", "the plant must be strictly proper from u to y");
    }
    // j-omega-axis rank conditions; with D12'C1 = 0 and B1 D21' = 0 they reduce to these PBH tests.
    const double axis = 1e-9 * std::max(1.0, max_abs(P.A));
    if (const auto mode = find_unobservable_mode(P.C1, P.A, -axis, axis)) {
        assumption_failed("[A - jwI, B2; C1, D12] full column rank",
                          "the imaginary-axis mode lambda = " + format_complex(*mode) +
                              " is not weighted in z (C1)");
    }
    if (const auto mode = find_uncontrollable_mode(P.A, P.B1, -axis, axis)) {
        assumption_failed("[A - jwI, B1; C2, D21] full row rank",
                          "the imaginary-axis mode lambda = " + format_complex(*mode) +
                              " is not excited by w (B1)");
    }
    (void)n;
}

gamma_iteration hinf_test_gamma(const generalised_plant& P, double gamma, Eigen::MatrixXd* X_inf,
                                Eigen::MatrixXd* Y_inf, double psd_tol) {
    check_hinf_assumptions(P);
    FLM_DESIGN_THROW_UNLESS(gamma > 0.0 && std::isfinite(gamma), "gamma must be positive and finite");
    return test_normalised(normalise(P).P, gamma, X_inf, Y_inf, psd_tol);
}

hinf_result hinf_synthesis(const generalised_plant& P, const hinf_options& options) {
    FLM_DESIGN_THROW_UNLESS(options.gamma_rel_tol > 0.0 && options.gamma_rel_tol < 1.0,
                            "gamma_rel_tol in (0, 1)");
    FLM_DESIGN_THROW_UNLESS(options.delta >= 0.0 && std::isfinite(options.delta), "delta >= 0");
    FLM_DESIGN_THROW_UNLESS(options.gamma_start > 0.0 && options.gamma_max >= options.gamma_start,
                            "0 < gamma_start <= gamma_max");
    check_hinf_assumptions(P);
    const normalised N = normalise(P);
    hinf_result result;
    auto test = [&](double gamma) {
        result.log.push_back(test_normalised(N.P, gamma, nullptr, nullptr, options.psd_tol));
        return result.log.back().feasible();
    };

    // Bracket [lo infeasible, hi feasible] by doubling / halving from gamma_start.
    double lo = 0.0;
    double hi = 0.0;
    if (test(options.gamma_start)) {
        hi = options.gamma_start;
        for (int k = 0; k < 60; ++k) {
            const double g = 0.5 * hi;
            if (!test(g)) {
                lo = g;
                break;
            }
            hi = g;
        }
    } else {
        lo = options.gamma_start;
        while (hi == 0.0) {
            const double g = 2.0 * lo;
            if (g > options.gamma_max) {
                throw design_error("flm::design::hinf_synthesis: no feasible gamma up to gamma_max = " +
                                   std::to_string(options.gamma_max) + "; last reason: " +
                                   result.log.back().message + "; check the weights' scaling");
            }
            if (test(g)) {
                hi = g;
            } else {
                lo = g;
            }
        }
    }
    // Geometric bisection to the stated relative tolerance.
    while (lo > 0.0 && hi / lo - 1.0 > options.gamma_rel_tol) {
        const double g = std::sqrt(lo * hi);
        if (test(g)) {
            hi = g;
        } else {
            lo = g;
        }
    }
    result.gamma_opt_estimate = hi;
    result.gamma = (1.0 + options.delta) * hi;

    Eigen::MatrixXd X, Y;
    result.log.push_back(test_normalised(N.P, result.gamma, &X, &Y, options.psd_tol));
    if (!result.log.back().feasible()) {
        throw design_error("flm::design::hinf_synthesis: the final gamma = " + std::to_string(result.gamma) +
                           " is infeasible (" + result.log.back().message + "); increase delta");
    }
    result.X_inf = X;
    result.Y_inf = Y;

    // Glover-Doyle central controller (normalised plant, D11 = 0, D22 = 0, D12'C1 = 0, B1 D21' = 0).
    const generalised_plant& Pn = N.P;
    const Eigen::Index n = Pn.A.rows();
    const double g2 = 1.0 / (result.gamma * result.gamma);
    const Eigen::MatrixXd F = -Pn.B2.transpose() * X;
    const Eigen::MatrixXd L = -Y * Pn.C2.transpose();
    const Eigen::MatrixXd Zinv = Eigen::MatrixXd::Identity(n, n) - g2 * Y * X;
    const Eigen::FullPivLU<Eigen::MatrixXd> Zlu(Zinv);
    if (!Zlu.isInvertible()) {
        throw design_error("flm::design::hinf_synthesis: I - gamma^-2 Y X is singular at the final gamma; "
                           "increase delta");
    }
    const Eigen::MatrixXd ZL = Zlu.solve(L);
    state_space_controller& K = result.controller;
    K.A_k = Pn.A + g2 * Pn.B1 * Pn.B1.transpose() * X + Pn.B2 * F + ZL * Pn.C2;
    K.B_k = -ZL * N.Sy; // y_normalised = Sy y
    K.C_k = N.Su * F;   // u = Su u_normalised
    K.D_k = Eigen::MatrixXd::Zero(P.B2.cols(), P.C2.rows());
    return result;
}

} // namespace flm::design
