// hinf_norm(): Eq. (13) corrected, against systems with known norms and an independent frequency sweep.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "flm/design/flm_designs.hpp"
#include "flm/design/hinf_norm.hpp"
#include "test_support.hpp"

namespace flm::design {
namespace {

using Eigen::MatrixXd;

// hinf_norm's stated accuracy is rel_tol = 1e-8 (default); tests allow 2e-8 relative.
constexpr double norm_tol = 2e-8;

TEST(HinfNorm, FirstOrderLag) {
    for (const double a : {0.1, 2.0, 50.0}) {
        const double n = hinf_norm(MatrixXd::Constant(1, 1, -a), MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1),
                                   MatrixXd::Zero(1, 1));
        EXPECT_NEAR(n, 1.0 / a, norm_tol / a) << "a = " << a; // |1/(jw + a)| peaks at w = 0
    }
}

TEST(HinfNorm, LightlyDampedSecondOrder) {
    // k w_n^2 / (s^2 + 2 zeta w_n s + w_n^2) peaks at k / (2 zeta sqrt(1 - zeta^2)) for zeta < 1/sqrt(2).
    for (const double zeta : {0.01, 0.05, 0.3}) {
        const double wn = 10.0, k = 3.0;
        MatrixXd A(2, 2), B(2, 1), C(1, 2);
        A << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
        B << 0.0, 1.0;
        C << k * wn * wn, 0.0;
        const double expected = k / (2.0 * zeta * std::sqrt(1.0 - zeta * zeta));
        EXPECT_NEAR(hinf_norm(A, B, C, MatrixXd::Zero(1, 1)), expected, norm_tol * expected)
            << "zeta " << zeta;
    }
}

TEST(HinfNorm, MimoStaticD) {
    MatrixXd D(2, 2);
    D << 3.0, 1.0, 1.0, 3.0; // singular values 4 and 2
    EXPECT_NEAR(hinf_norm(MatrixXd(0, 0), MatrixXd(0, 2), MatrixXd(2, 0), D), 4.0, 1e-14);
    // Same D behind a stable state that nothing drives: still sigma_max(D).
    EXPECT_NEAR(hinf_norm(-MatrixXd::Identity(2, 2), MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 2), D), 4.0,
                norm_tol * 4.0);
}

TEST(HinfNorm, AgreesWithDenseFrequencySweep) {
    MatrixXd A(4, 4), B(4, 2), C(2, 4), D(2, 2);
    A << -0.5, 8.0, 0.0, 0.0, -8.0, -0.5, 0.0, 0.0, 0.0, 0.0, -2.0, 1.0, 1.0, 0.0, 0.0, -3.0;
    B << 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.5;
    C << 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0;
    D << 0.1, 0.0, 0.2, 0.3;
    const double n = hinf_norm(A, B, C, D);
    const double sweep = test::sweep_sigma_max(A, B, C, D, 1e-2, 1e3, 20000);
    EXPECT_GE(n, sweep * (1.0 - norm_tol)); // a sweep is a lower bound
    // Grid spacing 0.07 % in w around a peak of relative width ~ zeta = 0.06: the sweep misses < 1e-4.
    EXPECT_LE(n, sweep * (1.0 + 1e-4));
}

TEST(HinfNorm, LqrLoopAtOneMetreAgreesWithSweep) {
    plant::plant_parameters p;
    const Eigen::RowVector4d K = paper_lqr_gain(p);
    p.L = 1.0;
    const closed_loop cl = lqr_closed_loop(p, K);
    const double n = hinf_norm(cl.A, cl.B, cl.C, cl.D);
    const double sweep = test::sweep_sigma_max(cl.A, cl.B, cl.C, cl.D, 1e-2, 1e3, 20000);
    EXPECT_GE(n, sweep * (1.0 - norm_tol));
    EXPECT_LE(n, sweep * (1.0 + 1e-4));
}

TEST(HinfNorm, UnstableOrMarginalIsInfinite) {
    EXPECT_EQ(
        hinf_norm(MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1), MatrixXd::Zero(1, 1)),
        std::numeric_limits<double>::infinity());
    EXPECT_EQ(
        hinf_norm(MatrixXd::Zero(1, 1), MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1), MatrixXd::Zero(1, 1)),
        std::numeric_limits<double>::infinity()); // integrator: Re = 0 counts as unstable
}

TEST(HinfNorm, WrongSizesThrow) {
    EXPECT_THROW((void)hinf_norm(-MatrixXd::Identity(2, 2), MatrixXd::Ones(3, 1), MatrixXd::Ones(1, 2),
                                 MatrixXd::Zero(1, 1)),
                 std::invalid_argument);
    EXPECT_THROW((void)hinf_norm(-MatrixXd::Identity(2, 2), MatrixXd::Ones(2, 1), MatrixXd::Ones(1, 2),
                                 MatrixXd::Zero(2, 2)),
                 std::invalid_argument);
}

} // namespace
} // namespace flm::design
