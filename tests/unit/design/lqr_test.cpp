// lqr(): paper Eq. (4)-(7).
#include <cmath>

#include <gtest/gtest.h>

#include "flm/design/checks.hpp"
#include "flm/design/lqr.hpp"
#include "flm/plant/state_space.hpp"
#include "test_support.hpp"

namespace flm::design {
namespace {

using Eigen::MatrixXd;

// Eq. (3) as printed (L = 0.5 m).
MatrixXd eq3_A() {
    MatrixXd A(4, 4);
    A << 0, 0, 1, 0, 0, 0, 0, 1, 0, 673.07, -35.1667, 0, 0, -1281.77, 35.1667, 0;
    return A;
}
MatrixXd eq3_B() {
    MatrixXd B(4, 1);
    B << 0, 0, 61.7325, -61.7325;
    return B;
}
MatrixXd eq6_Q() {
    return Eigen::Vector4d(300.0, 300.0, 0.0, 0.0).asDiagonal();
}

TEST(Lqr, ReproducesEq7FromEq3Matrices) {
    const lqr_result r = lqr(eq3_A(), eq3_B(), eq6_Q(), MatrixXd::Identity(1, 1));
    const Eigen::RowVector4d eq7(17.3205, -7.8755, 0.8283, 0.3299);
    ASSERT_EQ(r.K.rows(), 1);
    ASSERT_EQ(r.K.cols(), 4);
    for (int i = 0; i < 4; ++i) {
        // Half a unit of Eq. (7)'s last printed digit.
        EXPECT_LT(std::abs(r.K(0, i) - eq7(i)), 5e-5) << "K(" << i << ") = " << r.K(0, i);
    }
    // Riccati checks (Drake's SolveCAREandVerify pattern); 1e-10 is the brief's residual bound.
    const MatrixXd G = eq3_B() * eq3_B().transpose();
    EXPECT_LT(relative_care_residual(eq3_A(), G, eq6_Q(), r.P), 1e-10);
    EXPECT_EQ(symmetry_error(r.P), 0.0);
    EXPECT_TRUE(is_positive_semidefinite(r.P));
    EXPECT_LT(spectral_abscissa(eq3_A() - eq3_B() * r.K), 0.0);
}

TEST(Lqr, PhysicalPlantAtHalfMetre) {
    const plant::state_space_model m = plant::state_space(plant::plant_parameters{});
    const lqr_result r = lqr(m.A, m.B, eq6_Q(), MatrixXd::Identity(1, 1));
    // K(1) = sqrt(q1 / R) exactly for this plant (hub integrator): 17.3205 to the printed digits.
    EXPECT_NEAR(r.K(0, 0), std::sqrt(300.0), 1e-9);
    // docs/paper-notes.md quotes [17.3205 -7.886 0.827 0.328] to 3 decimals: 1e-3 covers its rounding (5e-4)
    // twice.
    EXPECT_NEAR(r.K(0, 1), -7.886, 1e-3);
    EXPECT_NEAR(r.K(0, 2), 0.827, 1e-3);
    EXPECT_NEAR(r.K(0, 3), 0.328, 1e-3);
    EXPECT_LT(r.care.residual, 1e-10);
}

TEST(Lqr, UnstabilisableThrows) {
    MatrixXd A(2, 2), B(2, 1);
    A << 1.0, 0.0, 0.0, -1.0;
    B << 0.0, 1.0; // the unstable mode at +1 is not actuated
    test::expect_throw_with<design_error>(
        [&] { (void)lqr(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1)); }, "not stabilisable");
}

TEST(Lqr, UndetectableThrows) {
    MatrixXd A(2, 2), B(2, 1);
    A << 1.0, 0.0, 0.0, -1.0;
    B << 1.0, 1.0;
    const MatrixXd Q = Eigen::Vector2d(0.0, 1.0).asDiagonal(); // the unstable mode is not penalised
    test::expect_throw_with<design_error>([&] { (void)lqr(A, B, Q, MatrixXd::Identity(1, 1)); },
                                          "not detectable");
}

TEST(Lqr, RNotPositiveDefiniteThrows) {
    test::expect_throw_with<std::invalid_argument>(
        [] { (void)lqr(eq3_A(), eq3_B(), eq6_Q(), MatrixXd::Zero(1, 1)); }, "R must be positive definite");
    test::expect_throw_with<std::invalid_argument>(
        [] { (void)lqr(eq3_A(), eq3_B(), eq6_Q(), -MatrixXd::Identity(1, 1)); },
        "R must be positive definite");
}

TEST(Lqr, WrongSizesThrow) {
    test::expect_throw_with<std::invalid_argument>(
        [] { (void)lqr(eq3_A(), eq3_B(), MatrixXd::Identity(3, 3), MatrixXd::Identity(1, 1)); }, "Q in lqr");
    test::expect_throw_with<std::invalid_argument>(
        [] { (void)lqr(eq3_A(), MatrixXd::Zero(3, 1), eq6_Q(), MatrixXd::Identity(1, 1)); }, "B.rows() == n");
}

} // namespace
} // namespace flm::design
