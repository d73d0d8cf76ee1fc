// Tr, Ts, OS (Eq. 17), ess, RMSE (Eq. 18), RI (Eq. 19) on closed-form step responses sampled every 2 ms.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "analytic.hpp"
#include "flm/paper/metrics.hpp"

namespace flm::paper {
namespace {

using namespace flm::paper::test;

// First order 1 - exp(-t/tau): Tr = tau ln 9, Ts = tau ln 50, OS = 0.
TEST(StepMetrics, FirstOrderClosedForms) {
    const double tau = 0.1;
    const auto t = grid();
    const auto y = sample([&](double s) { return 1.0 - std::exp(-s / tau); }, t);
    // Interpolation tolerance: h^2 / (8 tau) per crossing (|y''/y'| = 1/tau), doubled: 1e-5 s.
    const double tol = 2.0 * h * h / (8.0 * tau);
    ASSERT_TRUE(rise_time(t, y, 1.0).has_value());
    EXPECT_NEAR(*rise_time(t, y, 1.0), tau * std::log(9.0), 2.0 * tol);
    ASSERT_TRUE(settling_time(t, y, 1.0).has_value());
    EXPECT_NEAR(*settling_time(t, y, 1.0), tau * std::log(50.0), tol);
    EXPECT_EQ(overshoot_pct(y, 1.0), 0.0);
    ASSERT_TRUE(steady_state_error(t, y, 1.0).has_value());
    EXPECT_NEAR(*steady_state_error(t, y, 1.0), std::exp(-5.0 / tau), 1e-15);
}

// The reference, not the final value: the same response against r = 2 reaches only 50 %.
TEST(StepMetrics, LevelsAreFractionsOfTheReference) {
    const double tau = 0.1;
    const auto t = grid();
    const auto y = sample([&](double s) { return 1.0 - std::exp(-s / tau); }, t);
    EXPECT_FALSE(rise_time(t, y, 2.0).has_value()); // never reaches 1.8
    EXPECT_FALSE(settling_time(t, y, 2.0).has_value());
    // Mirrored step: -y against r = -1 gives the same times.
    std::vector<double> neg(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) {
        neg[i] = -y[i];
    }
    EXPECT_NEAR(*rise_time(t, neg, -1.0), *rise_time(t, y, 1.0), 1e-12);
    EXPECT_NEAR(*settling_time(t, neg, -1.0), *settling_time(t, y, 1.0), 1e-12);
    EXPECT_EQ(overshoot_pct(neg, -1.0), 0.0);
}

struct second_order {
    double zeta = 0.5;
    double wn = 10.0;
    double wd() const { return wn * std::sqrt(1.0 - zeta * zeta); }
    double y(double t) const {
        const double c = zeta / std::sqrt(1.0 - zeta * zeta);
        return 1.0 - std::exp(-zeta * wn * t) * (std::cos(wd() * t) + c * std::sin(wd() * t));
    }
    double yd(double t) const {
        return wn / std::sqrt(1.0 - zeta * zeta) * std::exp(-zeta * wn * t) * std::sin(wd() * t);
    }
    double ydd(double t) const { return -2.0 * zeta * wn * yd(t) - wn * wn * (y(t) - 1.0); }
};

TEST(StepMetrics, UnderdampedSecondOrder) {
    const second_order s;
    const auto t = grid();
    const auto y = sample([&](double x) { return s.y(x); }, t);
    const fn f = [&](double x) {
        return s.y(x);
    };
    const fn fd = [&](double x) {
        return s.yd(x);
    };
    const fn fdd = [&](double x) {
        return s.ydd(x);
    };

    // OS = exp(-zeta pi / sqrt(1 - zeta^2)) * 100 at the peak time pi / wd.
    const double tp = std::numbers::pi / s.wd();
    const double os = std::exp(-s.zeta * std::numbers::pi / std::sqrt(1.0 - s.zeta * s.zeta)) * 100.0;
    // The sampled maximum can only fall short, by at most |y''(tp)| h^2 / 8 (in %: x100).
    const double os_tol = 100.0 * extremum_tol(std::abs(s.ydd(tp)));
    EXPECT_LE(overshoot_pct(y, 1.0), os + 1e-9);
    EXPECT_NEAR(overshoot_pct(y, 1.0), os, os_tol);
    EXPECT_NEAR(peak_time(t, y), tp, h); // the grid's argmax is within one step of the peak

    // Tr from the exact first crossings of 0.1 and 0.9 (monotone before the peak).
    const double t10 = first_root([&](double x) { return f(x) - 0.1; }, 0.0, tp);
    const double t90 = first_root([&](double x) { return f(x) - 0.9; }, 0.0, tp);
    EXPECT_NEAR(*rise_time(t, y, 1.0), t90 - t10, crossing_tol(fdd, fd, t10) + crossing_tol(fdd, fd, t90));

    // Ts: |y - 1| <= e^{-zeta wn t} / sqrt(1 - zeta^2), so the response is inside the band after T_env,
    // and the envelope is touched every half period, so the last exit is within pi / wd before it.
    const double t_env = std::log(1.0 / (0.02 * std::sqrt(1.0 - s.zeta * s.zeta))) / (s.zeta * s.wn);
    const double ts_exact = last_root([&](double x) { return std::abs(f(x) - 1.0) - 0.02; }, 0.0, t_env);
    const auto ts = settling_time(t, y, 1.0);
    ASSERT_TRUE(ts.has_value());
    EXPECT_LE(*ts, t_env);
    EXPECT_GE(*ts, t_env - std::numbers::pi / s.wd());
    EXPECT_NEAR(*ts, ts_exact, crossing_tol(fdd, fd, ts_exact));
}

TEST(StepMetrics, NeverSettles) {
    const auto t = grid();
    // A sustained 0.05 rad oscillation: outside the 2 % band at t = 5 s (cos(10 pi) = 1).
    const auto y = sample(
        [](double s) { return 1.0 - std::exp(-s / 0.1) + 0.05 * std::cos(2.0 * std::numbers::pi * s); }, t);
    EXPECT_FALSE(settling_time(t, y, 1.0).has_value());
    EXPECT_FALSE(steady_state_error(t, y, 1.0).has_value());
    EXPECT_TRUE(rise_time(t, y, 1.0).has_value());
}

TEST(StepMetrics, NeverLeavesTheBandSettlesAtTheStart) {
    const auto t = grid(11);
    const std::vector<double> y(t.size(), 1.01);
    EXPECT_EQ(settling_time(t, y, 1.0), 0.0);
    EXPECT_EQ(rise_time(t, y, 1.0), 0.0); // both levels crossed at the first sample
    EXPECT_NEAR(*steady_state_error(t, y, 1.0), -0.01, 1e-15);
    EXPECT_NEAR(overshoot_pct(y, 1.0), 1.0, 1e-12);
}

// Eq. 18 on r - A sin(2 pi t) over 5 whole periods (500 samples each): sum sin^2 = n/2, RMSE = A/sqrt 2.
TEST(StepMetrics, RmseOfKnownSignals) {
    const auto t = grid(2500);
    const double A = 0.3;
    const std::vector<double> r(t.size(), 1.0);
    const auto y = sample([&](double s) { return 1.0 - A * std::sin(2.0 * std::numbers::pi * s); }, t);
    EXPECT_NEAR(rmse(r, y), A / std::sqrt(2.0), 1e-12);
    const std::vector<double> offset(t.size(), 0.75);
    EXPECT_NEAR(rmse(r, offset), 0.25, 1e-15);
    EXPECT_THROW((void)rmse(r, std::vector<double>(3, 1.0)), std::invalid_argument);
}

// Eq. 19 on Table 6's LQR RMSEs gives the printed 0.1744.
TEST(StepMetrics, RobustnessIndex) {
    EXPECT_NEAR(robustness_index(0.1061, 0.1246), (0.1246 - 0.1061) / 0.1061, 1e-15);
    EXPECT_NEAR(robustness_index(0.1061, 0.1246), 0.1744, 5e-5);
    EXPECT_NEAR(robustness_index(0.2, 0.1), 0.5, 1e-15); // absolute value
    EXPECT_EQ(robustness_index(0.0452, 0.0452), 0.0);
    EXPECT_THROW((void)robustness_index(0.0, 0.1), std::invalid_argument);
    EXPECT_THROW((void)robustness_index(0.1, NAN), std::invalid_argument);
}

TEST(StepMetrics, InvalidInputsThrowWithClearMessages) {
    const std::vector<double> t{0.0, 0.1, 0.1};
    const std::vector<double> y{0.0, 0.5, 1.0};
    try {
        (void)rise_time(t, y, 1.0);
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("not strictly increasing at sample 2"), std::string::npos)
            << e.what();
    }
    const std::vector<double> t2{0.0, 0.1, 0.2};
    try {
        (void)settling_time(t2, std::vector<double>{0.0, 1.0}, 1.0);
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("3 samples but the signal has 2"), std::string::npos)
            << e.what();
    }
    try {
        (void)settling_time(t2, std::vector<double>{0.0, NAN, 1.0}, 1.0);
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("sample 1 is not finite"), std::string::npos) << e.what();
    }
    EXPECT_THROW((void)rise_time(t2, y, 0.0), std::invalid_argument);
    EXPECT_THROW((void)overshoot_pct(std::vector<double>{}, 1.0), std::invalid_argument);
    EXPECT_THROW((void)rise_time(std::vector<double>{0.0, INFINITY}, std::vector<double>{0.0, 1.0}, 1.0),
                 std::invalid_argument);
}

} // namespace
} // namespace flm::paper
