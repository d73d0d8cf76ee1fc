// Vibration metrics on alpha (docs/paper-notes.md): peak-to-peak and the stable time of a decaying sinusoid.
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

struct decaying_sine {
    double A = 0.3;
    double sigma = 2.0;
    double w = 2.0 * std::numbers::pi * 5.0;
    double a(double t) const { return A * std::exp(-sigma * t) * std::sin(w * t); }
    double ad(double t) const {
        return A * std::exp(-sigma * t) * (w * std::cos(w * t) - sigma * std::sin(w * t));
    }
    double add(double t) const {
        return A * std::exp(-sigma * t) *
               ((sigma * sigma - w * w) * std::sin(w * t) - 2.0 * sigma * w * std::cos(w * t));
    }
};

TEST(VibrationMetrics, DecayingSinusoidPeakToPeak) {
    const decaying_sine s;
    const auto t = grid();
    const auto a = sample([&](double x) { return s.a(x); }, t);
    // First maximum where tan(w t) = w / sigma, first minimum half a period later.
    const double t1 = std::atan(s.w / s.sigma) / s.w;
    const double p2p = s.A * std::sin(s.w * t1) * std::exp(-s.sigma * t1) *
                       (1.0 + std::exp(-s.sigma * std::numbers::pi / s.w));
    // Each sampled extremum falls short by at most max|alpha''| h^2 / 8, max|alpha''| <= A (w + sigma)^2.
    const double tol = 2.0 * extremum_tol(s.A * (s.w + s.sigma) * (s.w + s.sigma));
    EXPECT_LE(peak_to_peak(a), p2p + 1e-12);
    EXPECT_NEAR(peak_to_peak(a), p2p, tol);
    EXPECT_NEAR(peak_abs(a), s.A * std::sin(s.w * t1) * std::exp(-s.sigma * t1), tol / 2.0);
}

TEST(VibrationMetrics, DecayingSinusoidStableTime) {
    const decaying_sine s;
    const double thr = default_alpha_threshold;
    const auto t = grid();
    const auto a = sample([&](double x) { return s.a(x); }, t);
    // |alpha| <= A e^{-sigma t} < thr after T_env = ln(A / thr) / sigma; the last crossing is before it.
    const double t_env = std::log(s.A / thr) / s.sigma;
    const fn g = [&](double x) {
        return std::abs(s.a(x)) - thr;
    };
    const double t_star = last_root(g, 0.0, t_env);
    // The last lobe above the threshold must rise above it by more than the sampling error, otherwise the
    // grid could miss it: check that the chosen parameters are well-posed.
    const double lobe_peak =
        max_abs([&](double x) { return s.a(x); }, t_star - std::numbers::pi / s.w, t_star);
    ASSERT_GT(lobe_peak - thr,
              10.0 * extremum_tol(s.A * (s.w + s.sigma) * (s.w + s.sigma) * std::exp(-s.sigma * 2.0)));
    const double tol =
        crossing_tol([&](double x) { return s.add(x); }, [&](double x) { return s.ad(x); }, t_star);
    ASSERT_LT(tol, 1e-3); // a meaningful check: the crossing is not at a tangency
    const auto st = stable_time(t, a, thr);
    ASSERT_TRUE(st.has_value());
    EXPECT_NEAR(*st, t_star, tol);
    EXPECT_LT(*st, t_env);
}

TEST(VibrationMetrics, NeverExceedsAndNeverSettles) {
    const auto t = grid();
    const auto small = sample([](double x) { return 0.001 * std::sin(10.0 * x); }, t);
    EXPECT_EQ(stable_time(t, small), 0.0);
    // 0.01 cos(2 pi t) is at +0.01 at t = 5 s: the last sample exceeds the threshold.
    const auto ringing = sample([](double x) { return 0.01 * std::cos(2.0 * std::numbers::pi * x); }, t);
    EXPECT_FALSE(stable_time(t, ringing).has_value());
    EXPECT_TRUE(stable_time(t, ringing, 0.02) == 0.0); // the threshold is a parameter
    EXPECT_THROW((void)stable_time(t, ringing, 0.0), std::invalid_argument);
    EXPECT_THROW((void)stable_time(t, ringing, NAN), std::invalid_argument);
}

// Crossing interpolation on a hand-made signal: |alpha| falls from 0.004 to 0.001 between 0.2 and 0.3 s.
TEST(VibrationMetrics, InterpolatedCrossing) {
    const std::vector<double> t{0.0, 0.1, 0.2, 0.3, 0.4};
    const std::vector<double> a{0.0, 0.01, -0.004, -0.001, 0.0};
    EXPECT_NEAR(*stable_time(t, a, 0.002), 0.2 + 0.1 * 2.0 / 3.0, 1e-15);
    EXPECT_DOUBLE_EQ(peak_to_peak(a), 0.014);
}

} // namespace
} // namespace flm::paper
