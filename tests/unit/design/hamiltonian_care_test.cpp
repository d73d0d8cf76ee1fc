// solve_care (Hamiltonian sign function + Newton refinement) and solve_lyapunov, with Drake's
// SolveCAREandVerify pattern: residual, symmetry, closed-loop stability.
#include <cmath>

#include <gtest/gtest.h>

#include "flm/design/checks.hpp"
#include "flm/design/hamiltonian_care.hpp"
#include "test_support.hpp"

namespace flm::design {
namespace {

using Eigen::MatrixXd;

MatrixXd scalar(double v) {
    return MatrixXd::Constant(1, 1, v);
}

// Verify in the Drake manner; tolerances: 1e-10 relative residual is solve_care's own acceptance bound,
// symmetry is enforced exactly by the solver.
void verify(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q, const care_result& r) {
    EXPECT_LT(relative_care_residual(A, G, Q, r.X), 1e-10);
    EXPECT_LE(r.residual, 1e-10);
    EXPECT_EQ(symmetry_error(r.X), 0.0);
    EXPECT_LT(spectral_abscissa(A - G * r.X), 0.0);
    EXPECT_TRUE(std::isfinite(r.condition_estimate));
    EXPECT_GT(r.condition_estimate, 0.0);
    EXPECT_GT(r.sign_iterations, 0);
}

TEST(SolveCare, ScalarPositiveG) {
    // 2X - X^2 + 1 = 0, stabilising root 1 + sqrt(2) (closed loop 1 - X < 0).
    const care_result r = solve_care(scalar(1.0), scalar(1.0), scalar(1.0));
    EXPECT_NEAR(r.X(0, 0), 1.0 + std::sqrt(2.0), 1e-13); // ~ a few ulps of the closed form
    verify(scalar(1.0), scalar(1.0), scalar(1.0), r);
}

TEST(SolveCare, ScalarNegativeG) {
    // H-infinity-type sign: -2X + 0.5 X^2 + 1 = 0 (a = -1, G = -0.5, Q = 1): roots 2 +- sqrt(2); the
    // stabilising one makes -1 + 0.5 X < 0, i.e. X = 2 - sqrt(2).
    const care_result r = solve_care(scalar(-1.0), scalar(-0.5), scalar(1.0));
    EXPECT_NEAR(r.X(0, 0), 2.0 - std::sqrt(2.0), 1e-13);
    verify(scalar(-1.0), scalar(-0.5), scalar(1.0), r);
}

TEST(SolveCare, IndefiniteGMatrix) {
    MatrixXd A(3, 3), B1(3, 1), B2(3, 1);
    A << -1.0, 2.0, 0.0, 0.0, -0.5, 1.0, 0.3, 0.0, -2.0;
    B1 << 1.0, 0.5, -0.2;
    B2 << 0.0, 1.0, 1.0;
    const MatrixXd G = B2 * B2.transpose() - 0.25 * B1 * B1.transpose(); // gamma = 2
    const MatrixXd Q = MatrixXd::Identity(3, 3);
    verify(A, G, Q, solve_care(A, G, Q));
}

TEST(SolveCare, LargerRandomLqrProblem) {
    // Deterministic dense matrices from a small LCG (values in [-2, 2)); A is unstable in general.
    unsigned state = 12345U;
    auto next = [&state] {
        state = state * 1103515245U + 12345U;
        return 4.0 * static_cast<double>((state >> 8) & 0xFFFFU) / 65536.0 - 2.0;
    };
    MatrixXd A(6, 6), B(6, 2);
    for (Eigen::Index k = 0; k < A.size(); ++k) {
        A(k) = next();
    }
    for (Eigen::Index k = 0; k < B.size(); ++k) {
        B(k) = next();
    }
    ASSERT_GT(spectral_abscissa(A), 0.0); // the Riccati solve has to stabilise it
    const MatrixXd G = B * B.transpose();
    const MatrixXd Q = MatrixXd::Identity(6, 6);
    const care_result r = solve_care(A, G, Q);
    verify(A, G, Q, r);
    EXPECT_TRUE(is_positive_semidefinite(r.X));
}

TEST(SolveCare, ImaginaryAxisHamiltonianThrows) {
    // a = 0, G = 1, Q = 0: H = [0 -1; 0 0] has the double eigenvalue 0 (undetectable integrator).
    test::expect_throw_with<design_error>([] { (void)solve_care(scalar(0.0), scalar(1.0), scalar(0.0)); },
                                          "Hamiltonian has eigenvalues on the imaginary axis");
    // Undamped oscillator neither penalised nor controlled: eigenvalues +-j of A stay in H.
    MatrixXd A(2, 2);
    A << 0.0, 1.0, -1.0, 0.0;
    test::expect_throw_with<design_error>(
        [&] { (void)solve_care(A, MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 2)); }, "imaginary axis");
}

TEST(SolveCare, PreconditionsThrowInvalidArgument) {
    const MatrixXd A = MatrixXd::Identity(2, 2);
    test::expect_throw_with<std::invalid_argument>(
        [&] { (void)solve_care(A, MatrixXd::Identity(3, 3), MatrixXd::Identity(2, 2)); }, "G in solve_care");
    MatrixXd Q(2, 2);
    Q << 1.0, 0.5, 0.0, 1.0;
    test::expect_throw_with<std::invalid_argument>([&] { (void)solve_care(A, A, Q); }, "symmetric");
    test::expect_throw_with<std::invalid_argument>([&] { (void)solve_care(MatrixXd(2, 3), A, A); }, "square");
    MatrixXd An = A;
    An(0, 0) = std::nan("");
    test::expect_throw_with<std::invalid_argument>([&] { (void)solve_care(An, A, A); }, "NaN");
}

TEST(SolveLyapunov, ResidualOfStableSystem) {
    MatrixXd A(3, 3), C(3, 3);
    A << -1.0, 5.0, 0.0, 0.0, -2.0, 1.0, 0.0, -3.0, -0.5;
    C << 2.0, 0.1, 0.0, 0.1, 1.0, 0.3, 0.0, 0.3, 1.5;
    const MatrixXd X = solve_lyapunov(A, C);
    // Backward-stable solve: residual ~ eps * |A| |X|.
    EXPECT_LT((A.transpose() * X + X * A + C).norm(), 1e-12 * (1.0 + A.norm() * X.norm()));
    test::expect_throw_with<design_error>(
        [] { (void)solve_lyapunov(MatrixXd::Zero(2, 2), MatrixXd::Identity(2, 2)); }, "singular");
}

} // namespace
} // namespace flm::design
