// exact_hold_stepper: the held-input solution of Eq. (1) by the matrix exponential, its cache of
// discretisations, and its argument checks.

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "flm/design/zoh.hpp"
#include "flm/plant/exact_hold.hpp"
#include "flm/plant/state_space.hpp"

namespace {

using flm::plant::exact_hold_stepper;

flm::plant::state_space_model model(double L) {
    flm::plant::plant_parameters p;
    p.L = L;
    return flm::plant::state_space(p);
}

TEST(ExactHold, OneStepIsPhiXPlusGammaU) {
    const auto m = model(0.75);
    Eigen::Matrix<double, 4, 2> BE;
    BE << m.B, m.E;
    const auto z = flm::design::zoh_discretise(m.A, BE, 2e-3);
    const Eigen::Vector4d x0(0.1, -0.02, 0.3, 0.05);
    Eigen::Vector4d x = x0;
    exact_hold_stepper s(m);
    const Eigen::Vector4d expected = z.Phi * x0 + z.Gamma * Eigen::Vector2d(1.5, 0.01);
    s.advance(2e-3, 1.5, 0.01, x);
    EXPECT_LE((x - expected).cwiseAbs().maxCoeff(), 1e-15);
}

// Two half steps with the input held equal one full step (semigroup property of the exact solution).
TEST(ExactHold, TwoHalfStepsEqualOneStep) {
    exact_hold_stepper s(model(1.0));
    Eigen::Vector4d a(0.2, 0.0, 0.0, 0.0), b = a;
    s.advance(1e-3, 0.7, 0.0, a);
    s.advance(5e-4, 0.7, 0.0, b);
    s.advance(5e-4, 0.7, 0.0, b);
    EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(ExactHold, DiscretisesOncePerDistinctStepInItsCache) {
    exact_hold_stepper s(model(0.5));
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    for (int k = 0; k < 1000; ++k)
        s.advance(1e-4, 1.0, 0.0, x);
    EXPECT_EQ(s.discretisations(), 1U);
    // A step split in two (a disturbance) adds two, and the fixed step stays cached.
    s.advance(3e-5, 1.0, 0.0, x);
    s.advance(7e-5, 1.0, 0.0, x);
    s.advance(1e-4, 1.0, 0.0, x);
    EXPECT_EQ(s.discretisations(), 3U);
    // More distinct steps than slots evict the oldest; results stay exact either way.
    for (const double h : {1e-5, 2e-5, 4e-5, 5e-5, 1e-4})
        s.advance(h, 1.0, 0.0, x);
    EXPECT_EQ(s.discretisations(), 8U);
    EXPECT_TRUE(x.allFinite());
}

TEST(ExactHold, RejectsBadStepsAndInputs) {
    exact_hold_stepper s(model(0.5));
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_THROW(s.advance(0.0, 1.0, 0.0, x), std::invalid_argument);
    EXPECT_THROW(s.advance(-1e-3, 1.0, 0.0, x), std::invalid_argument);
    EXPECT_THROW(s.advance(nan, 1.0, 0.0, x), std::invalid_argument);
    EXPECT_THROW(s.advance(inf, 1.0, 0.0, x), std::invalid_argument);
    EXPECT_THROW(s.advance(1e-3, nan, 0.0, x), std::invalid_argument);
    EXPECT_THROW(s.advance(1e-3, 1.0, inf, x), std::invalid_argument);
    EXPECT_EQ(x, Eigen::Vector4d::Zero()); // untouched by a refused step
    auto bad = model(0.5);
    bad.A(0, 0) = nan;
    EXPECT_THROW(exact_hold_stepper{bad}, std::invalid_argument);
}

} // namespace
