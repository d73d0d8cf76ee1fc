// hinf_synthesis(): gamma iteration, Riccati checks, central controller, assumption checks (Eq. 9-15).
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "flm/design/checks.hpp"
#include "flm/design/flm_designs.hpp"
#include "flm/design/hinf_norm.hpp"
#include "flm/design/hinf_synthesis.hpp"
#include "flm/plant/state_space.hpp"
#include "test_support.hpp"

namespace flm::design {
namespace {

using Eigen::MatrixXd;

// Scalar plant: x' = a x + b1 w1 + b2 u, z = [c1 x; u], y = c2 x + w2 (normalised, orthogonal).
struct scalar_plant {
    double a = 1.0, b1 = 1.0, b2 = 2.0, c1 = 1.0, c2 = 1.5;
    [[nodiscard]] generalised_plant P() const {
        generalised_plant P;
        P.A = MatrixXd::Constant(1, 1, a);
        P.B1.resize(1, 2);
        P.B1 << b1, 0.0;
        P.B2 = MatrixXd::Constant(1, 1, b2);
        P.C1.resize(2, 1);
        P.C1 << c1, 0.0;
        P.C2 = MatrixXd::Constant(1, 1, c2);
        P.D11 = MatrixXd::Zero(2, 2);
        P.D12.resize(2, 1);
        P.D12 << 0.0, 1.0;
        P.D21.resize(1, 2);
        P.D21 << 0.0, 1.0;
        P.D22 = MatrixXd::Zero(1, 1);
        return P;
    }
};

// Stabilising, PSD root of 2 a X - g X^2 + q = 0 (a - g X < 0), or nullopt if there is none, with the
// failure kind the library should report. Computed here from the quadratic formula, independently.
struct scalar_root {
    std::optional<double> X;
    bool imaginary = false; // Hamiltonian eigenvalues +-sqrt(a^2 + g q) on the imaginary axis
};
scalar_root stabilising_root(double a, double g, double q) {
    const double disc = a * a + g * q;
    if (disc <= 0.0) {
        return {std::nullopt, true};
    }
    const double s = std::sqrt(disc);
    // g X = a + s; g = 0 gives the linear equation 2 a X + q = 0 (a < 0 needed, then X = -q / (2a)).
    if (g == 0.0) {
        return {a < 0.0 ? std::optional<double>(-q / (2.0 * a)) : std::nullopt, false};
    }
    return {(a + s) / g, false};
}

hinf_failure scalar_reason(const scalar_plant& s, double gamma) {
    const double g2 = 1.0 / (gamma * gamma);
    const scalar_root x = stabilising_root(s.a, s.b2 * s.b2 - g2 * s.b1 * s.b1, s.c1 * s.c1);
    if (x.imaginary) {
        return hinf_failure::x_hamiltonian_imaginary_axis;
    }
    if (!x.X) {
        return hinf_failure::x_riccati_failed;
    }
    if (*x.X < 0.0) {
        return hinf_failure::x_not_psd;
    }
    const scalar_root y = stabilising_root(s.a, s.c2 * s.c2 - g2 * s.c1 * s.c1, s.b1 * s.b1);
    if (y.imaginary) {
        return hinf_failure::y_hamiltonian_imaginary_axis;
    }
    if (!y.X) {
        return hinf_failure::y_riccati_failed;
    }
    if (*y.X < 0.0) {
        return hinf_failure::y_not_psd;
    }
    return *x.X * *y.X < gamma * gamma ? hinf_failure::none : hinf_failure::spectral_radius;
}

// The test's own bisection on the scalar conditions, to 1e-12 relative.
double scalar_gamma_opt(const scalar_plant& s) {
    double lo = 1e-6, hi = 1e6;
    while (hi / lo - 1.0 > 1e-12) {
        const double g = std::sqrt(lo * hi);
        (scalar_reason(s, g) == hinf_failure::none ? hi : lo) = g;
    }
    return hi;
}

struct loop {
    MatrixXd A, B, C, D;
};
// Closed loop of P with K (u = C_k x_k + D_k y, x_k' = A_k x_k + B_k y), from w to z, built here.
loop close(const generalised_plant& P, const state_space_controller& K) {
    const Eigen::Index n = P.A.rows(), nk = K.A_k.rows();
    EXPECT_EQ(K.D_k.norm(), 0.0); // the central controller is strictly proper; the formula below uses it
    loop l;
    l.A.resize(n + nk, n + nk);
    l.A << P.A, P.B2 * K.C_k, K.B_k * P.C2, K.A_k;
    l.B.resize(n + nk, P.B1.cols());
    l.B << P.B1, K.B_k * P.D21;
    l.C.resize(P.C1.rows(), n + nk);
    l.C << P.C1, P.D12 * K.C_k;
    l.D = P.D11;
    return l;
}

TEST(HinfSynthesis, ScalarPlantMatchesIndependentSolution) {
    const scalar_plant s;
    hinf_options opt;
    const hinf_result r = hinf_synthesis(s.P(), opt);
    const double gopt = scalar_gamma_opt(s);
    // The library bisects to gamma_rel_tol = 1e-6 and reports the feasible end.
    EXPECT_GE(r.gamma_opt_estimate, gopt * (1.0 - 1e-12));
    EXPECT_LE(r.gamma_opt_estimate, gopt * (1.0 + 2.0 * opt.gamma_rel_tol));
    EXPECT_DOUBLE_EQ(r.gamma, (1.0 + opt.delta) * r.gamma_opt_estimate);

    const double g2 = 1.0 / (r.gamma * r.gamma);
    const auto X = stabilising_root(s.a, s.b2 * s.b2 - g2 * s.b1 * s.b1, s.c1 * s.c1).X;
    const auto Y = stabilising_root(s.a, s.c2 * s.c2 - g2 * s.c1 * s.c1, s.b1 * s.b1).X;
    ASSERT_TRUE(X && Y);
    EXPECT_NEAR(r.X_inf(0, 0), *X, 1e-10 * *X); // scalar Riccati: residual-level agreement
    EXPECT_NEAR(r.Y_inf(0, 0), *Y, 1e-10 * *Y);

    const loop l = close(s.P(), r.controller);
    EXPECT_LT(spectral_abscissa(l.A), 0.0);
    const double sweep = test::sweep_sigma_max(l.A, l.B, l.C, l.D);
    EXPECT_LT(sweep, r.gamma);
    EXPECT_LT(hinf_norm(l.A, l.B, l.C, l.D), r.gamma);
    // Near the optimum the achieved norm approaches gamma_opt from above (it cannot be below it).
    EXPECT_GT(sweep, gopt * (1.0 - 1e-3));

    // Every failure in the log carries a reason, and the log contains both outcomes.
    bool saw_feasible = false, saw_infeasible = false;
    for (const gamma_iteration& it : r.log) {
        (it.feasible() ? saw_feasible : saw_infeasible) = true;
        EXPECT_FALSE(it.message.empty());
        EXPECT_EQ(it.failure, scalar_reason(s, it.gamma)) << "gamma = " << it.gamma << ": " << it.message;
    }
    EXPECT_TRUE(saw_feasible);
    EXPECT_TRUE(saw_infeasible);
}

TEST(HinfSynthesis, GammaBelowOptimumIsInfeasibleWithReason) {
    for (const scalar_plant& s : {scalar_plant{}, scalar_plant{-1.0, 2.0, 1.0, 3.0, 0.5}}) {
        const double gopt = scalar_gamma_opt(s);
        const gamma_iteration below = hinf_test_gamma(s.P(), gopt * (1.0 - 1e-4));
        EXPECT_FALSE(below.feasible());
        EXPECT_EQ(below.failure, scalar_reason(s, gopt * (1.0 - 1e-4))) << below.message;
        EXPECT_NE(below.message.find(to_string(below.failure)), std::string::npos);
        EXPECT_TRUE(hinf_test_gamma(s.P(), gopt * (1.0 + 1e-4)).feasible());
    }
}

TEST(HinfSynthesis, DistinctFailureTexts) {
    const hinf_failure all[] = {hinf_failure::x_hamiltonian_imaginary_axis,
                                hinf_failure::x_riccati_failed,
                                hinf_failure::x_not_psd,
                                hinf_failure::y_hamiltonian_imaginary_axis,
                                hinf_failure::y_riccati_failed,
                                hinf_failure::y_not_psd,
                                hinf_failure::spectral_radius};
    for (const hinf_failure a : all) {
        for (const hinf_failure b : all) {
            if (a != b) {
                EXPECT_STRNE(to_string(a), to_string(b));
            }
        }
    }
}

TEST(HinfSynthesis, FlmPlantClosedLoopNormBelowGamma) {
    plant::plant_parameters p;
    p.L = flm_hinf_L_design;
    const generalised_plant P = flm_generalised_plant(hinf_design_weights{}, p);
    const hinf_result r = hinf_synthesis(P);
    const loop l = close(P, r.controller);
    EXPECT_LT(spectral_abscissa(l.A), 0.0);
    const double sweep = test::sweep_sigma_max(l.A, l.B, l.C, l.D, 1e-3, 1e5, 6000);
    EXPECT_LT(sweep, r.gamma);
    EXPECT_LT(hinf_norm(l.A, l.B, l.C, l.D), r.gamma);
    // X_inf, Y_inf >= 0, rho(X Y) < gamma^2 (Eq. 14-15 conditions) at the returned gamma.
    EXPECT_TRUE(is_positive_semidefinite(r.X_inf));
    EXPECT_TRUE(is_positive_semidefinite(r.Y_inf));
    EXPECT_LT((r.X_inf * r.Y_inf).eigenvalues().cwiseAbs().maxCoeff(), r.gamma * r.gamma);
}

TEST(HinfSynthesis, NonNormalisedWeightsAreScaled) {
    // Same scalar problem with u and y in other units: D12 = [0; 3], D21 = [0, 0.5]. gamma_opt is unchanged
    // when B2 and C2 are scaled to compensate (u' = 3u, y' = 0.5 y).
    const scalar_plant s;
    generalised_plant P = s.P();
    P.D12(1, 0) = 3.0;
    P.B2 *= 3.0;
    P.D21(0, 1) = 0.5;
    P.C2 *= 0.5;
    const hinf_result r = hinf_synthesis(P);
    const double gopt = scalar_gamma_opt(s);
    EXPECT_NEAR(r.gamma_opt_estimate, gopt, 2e-6 * gopt); // bisection tolerance 1e-6, twice
    const loop l = close(P, r.controller);
    EXPECT_LT(spectral_abscissa(l.A), 0.0);
    EXPECT_LT(test::sweep_sigma_max(l.A, l.B, l.C, l.D), r.gamma);
}

// Two-state plant that satisfies every assumption; each test breaks exactly one.
generalised_plant good_plant() {
    generalised_plant P;
    P.A.resize(2, 2);
    P.A << 1.0, 0.0, 0.0, -1.0;
    P.B1.resize(2, 4);
    P.B1 << 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0;
    P.B2.resize(2, 1);
    P.B2 << 1.0, 1.0;
    P.C1.resize(3, 2);
    P.C1 << 1.0, 0.0, 0.0, 1.0, 0.0, 0.0;
    P.D12.resize(3, 1);
    P.D12 << 0.0, 0.0, 1.0;
    P.C2 = MatrixXd::Identity(2, 2);
    P.D21.resize(2, 4);
    P.D21 << 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0;
    P.D11 = MatrixXd::Zero(3, 4);
    P.D22 = MatrixXd::Zero(2, 1);
    return P;
}

void expect_assumption(const generalised_plant& P, const std::string& name) {
    test::expect_throw_with<design_error>([&] { (void)hinf_synthesis(P); }, "assumption " + name + " fails");
}

TEST(HinfAssumptions, GoodPlantPasses) {
    EXPECT_NO_THROW(check_hinf_assumptions(good_plant()));
    EXPECT_NO_THROW((void)hinf_synthesis(good_plant()));
}

TEST(HinfAssumptions, EachFailureIsNamed) {
    generalised_plant P = good_plant();
    P.B2 << 0.0, 1.0;
    expect_assumption(P, "(A, B2) stabilisable");
    P = good_plant();
    P.C2 << 0.0, 0.0, 0.0, 1.0;
    expect_assumption(P, "(C2, A) detectable");
    P = good_plant();
    P.D12.setZero();
    expect_assumption(P, "D12 full column rank");
    P = good_plant();
    P.D21(1, 3) = 0.0;
    expect_assumption(P, "D21 full row rank");
    P = good_plant();
    P.C1(2, 0) = 0.5;
    expect_assumption(P, "D12'C1 = 0");
    P = good_plant();
    P.B1(0, 2) = 0.5;
    expect_assumption(P, "B1 D21' = 0");
    P = good_plant();
    P.D11(0, 0) = 0.1;
    expect_assumption(P, "D11 = 0");
    P = good_plant();
    P.D22(0, 0) = 0.1;
    expect_assumption(P, "D22 = 0");
}

TEST(HinfAssumptions, ImaginaryAxisRankConditions) {
    // Integrator mode (lambda = 0) not weighted in z.
    generalised_plant P = good_plant();
    P.A(0, 0) = 0.0;
    P.C1(0, 0) = 0.0;
    expect_assumption(P, "[A - jwI, B2; C1, D12] full column rank");
    // Integrator mode not excited by w.
    P = good_plant();
    P.A(0, 0) = 0.0;
    P.B1(0, 0) = 0.0;
    expect_assumption(P, "[A - jwI, B1; C2, D21] full row rank");
}

TEST(HinfAssumptions, WrongSizesThrowInvalidArgument) {
    generalised_plant P = good_plant();
    P.D12 = MatrixXd::Zero(2, 1);
    EXPECT_THROW(check_hinf_assumptions(P), std::invalid_argument);
}

TEST(HinfAssumptions, PaperProblemWithOnlyAlphaMeasuredIsRejected) {
    // Sec. 5.2 as described: only the deflection alpha measured, C2 = [0 1 0 0]. The hub angle is a pure
    // integrator (lambda = 0) that alpha does not see, so (C2, A) is not detectable (docs/paper-notes.md).
    const plant::state_space_model m = plant::state_space(plant::plant_parameters{});
    generalised_plant P;
    P.A = m.A;
    P.B1 = MatrixXd::Zero(4, 2);
    P.B1.col(0) = m.B;
    P.B2 = m.B;
    P.C1 = MatrixXd::Zero(5, 4);
    P.C1.topRows(4) = MatrixXd::Identity(4, 4);
    P.D12 = MatrixXd::Zero(5, 1);
    P.D12(4, 0) = 1.0;
    P.C2 = MatrixXd::Zero(1, 4);
    P.C2(0, 1) = 1.0;
    P.D21 = MatrixXd::Zero(1, 2);
    P.D21(0, 1) = 1.0;
    P.D11 = MatrixXd::Zero(5, 2);
    P.D22 = MatrixXd::Zero(1, 1);
    test::expect_throw_with<design_error>([&] { (void)hinf_synthesis(P); }, "(C2, A) detectable");
    test::expect_throw_with<design_error>([&] { (void)hinf_synthesis(P); }, "not seen by the measurements");
}

} // namespace
} // namespace flm::design
