// zoh_discretise against closed-form zero-order-hold solutions.

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "flm/design/zoh.hpp"

namespace {

using flm::design::zoh_discretise;

TEST(Zoh, ScalarFirstOrder) {
    // x' = a x + b u: Phi = e^{ah}, Gamma = (e^{ah} - 1) b / a.
    const double a = -2.0, b = 3.0, h = 0.1;
    const auto r = zoh_discretise(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b), h);
    ASSERT_EQ(r.Phi.rows(), 1);
    ASSERT_EQ(r.Gamma.cols(), 1);
    EXPECT_NEAR(r.Phi(0, 0), std::exp(a * h), 1e-15);
    EXPECT_NEAR(r.Gamma(0, 0), (std::exp(a * h) - 1.0) * b / a, 1e-15);
}

TEST(Zoh, PureIntegrators) {
    const double h = 0.25;
    // Scalar integrator: Phi = 1, Gamma = h b (A singular, which the augmented form handles).
    const auto s = zoh_discretise(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Constant(1, 1, 2.0), h);
    EXPECT_NEAR(s.Phi(0, 0), 1.0, 1e-15);
    EXPECT_NEAR(s.Gamma(0, 0), 2.0 * h, 1e-15);
    // Double integrator: Phi = [1 h; 0 1], Gamma = [h^2/2; h].
    Eigen::Matrix2d A;
    A << 0.0, 1.0, 0.0, 0.0;
    const auto d = zoh_discretise(A, Eigen::Vector2d(0.0, 1.0), h);
    Eigen::Matrix2d Phi;
    Phi << 1.0, h, 0.0, 1.0;
    EXPECT_LT((d.Phi - Phi).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_NEAR(d.Gamma(0, 0), h * h / 2.0, 1e-15);
    EXPECT_NEAR(d.Gamma(1, 0), h, 1e-15);
}

TEST(Zoh, HarmonicOscillator) {
    // x'' = -w^2 x + u: Phi = [c s/w; -w s c], Gamma = [(1 - c)/w^2; s/w].
    const double w = 7.0, h = 0.3;
    Eigen::Matrix2d A;
    A << 0.0, 1.0, -w * w, 0.0;
    const auto r = zoh_discretise(A, Eigen::Vector2d(0.0, 1.0), h);
    const double c = std::cos(w * h), s = std::sin(w * h);
    Eigen::Matrix2d Phi;
    Phi << c, s / w, -w * s, c;
    EXPECT_LT((r.Phi - Phi).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_NEAR(r.Gamma(0, 0), (1.0 - c) / (w * w), 1e-15);
    EXPECT_NEAR(r.Gamma(1, 0), s / w, 1e-14);
}

TEST(Zoh, SemigroupAndInputColumns) {
    // Two masses on a spring with damping and a free rigid mode (the shape of the plant's Eq. 1).
    Eigen::Matrix4d A;
    A << 0, 0, 1, 0,    //
        0, 0, 0, 1,     //
        0, 673, -35, 0, //
        0, -1285, 35, 0;
    Eigen::Matrix<double, 4, 2> BE;
    BE << 0, 0, 0, 0, 61.7, 0, -61.7, 874;
    const Eigen::Vector4d B = BE.col(0);
    const double h = 1e-3;
    const auto one = zoh_discretise(A, BE, h);
    const auto two = zoh_discretise(A, BE, 2.0 * h);
    ASSERT_EQ(one.Gamma.cols(), 2);
    // Phi(2h) = Phi(h)^2 and Gamma(2h) = Phi(h) Gamma(h) + Gamma(h).
    EXPECT_LT((two.Phi - one.Phi * one.Phi).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((two.Gamma - (one.Phi * one.Gamma + one.Gamma)).cwiseAbs().maxCoeff(), 1e-12);
    // A multi-column B gives the single-column results column by column.
    const auto b_only = zoh_discretise(A, B, h);
    EXPECT_LT((b_only.Gamma.col(0) - one.Gamma.col(0)).cwiseAbs().maxCoeff(), 1e-15);
    // No input: Gamma is n x 0.
    EXPECT_EQ(zoh_discretise(A, Eigen::MatrixXd(4, 0), h).Gamma.cols(), 0);
}

TEST(Zoh, BadArgumentsThrow) {
    const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
    const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(2, 1);
    EXPECT_THROW((void)zoh_discretise(Eigen::MatrixXd::Ones(2, 3), Eigen::MatrixXd::Ones(2, 1), 0.1),
                 std::invalid_argument);
    EXPECT_THROW((void)zoh_discretise(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 1), 0.1),
                 std::invalid_argument);
    EXPECT_THROW((void)zoh_discretise(A, Eigen::MatrixXd::Ones(3, 1), 0.1), std::invalid_argument);
    EXPECT_THROW((void)zoh_discretise(A, B, 0.0), std::invalid_argument);
    EXPECT_THROW((void)zoh_discretise(A, B, -0.1), std::invalid_argument);
    EXPECT_THROW((void)zoh_discretise(A, B, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
    Eigen::MatrixXd bad = A;
    bad(0, 1) = std::numeric_limits<double>::infinity();
    EXPECT_THROW((void)zoh_discretise(bad, B, 0.1), std::invalid_argument);
    try {
        (void)zoh_discretise(A, Eigen::MatrixXd::Ones(3, 1), 0.1);
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("B must have as many rows as A"), std::string::npos) << e.what();
    }
}

} // namespace
