// compute_run_metrics and the disturbance window (docs/paper-notes.md "Disturbance"), fill_robustness_indices
// (Eq. 19).
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "analytic.hpp"
#include "flm/paper/metrics.hpp"
#include "test_columns.hpp"

namespace flm::paper {
namespace {

using namespace flm::paper::test;

// theta: first order (tau = 0.1) until t_d = 2 s, then +0.5 rad above r decaying with tau2 = 0.2.
// alpha: a decaying sinusoid from t = 0 plus a second one started at t_d.
struct disturbed_run {
    double t_d = 2.0;
    double tau = 0.1;
    double tau2 = 0.2;
    double w = 2.0 * std::numbers::pi * 4.0;
    double theta(double t) const {
        return t < t_d ? 1.0 - std::exp(-t / tau) : 1.0 + 0.5 * std::exp(-(t - t_d) / tau2);
    }
    double alpha_pre(double t) const { return 0.2 * std::exp(-4.0 * t) * std::sin(w * t); }
    double alpha_post(double t) const {
        return t < t_d ? 0.0 : 0.1 * std::exp(-3.0 * (t - t_d)) * std::sin(w * (t - t_d));
    }
    double alpha(double t) const { return alpha_pre(t) + alpha_post(t); }
};

columns make_columns(const disturbed_run& d) {
    columns c;
    c.t = grid();
    c.r.assign(c.t.size(), 1.0);
    c.theta = sample([&](double x) { return d.theta(x); }, c.t);
    c.alpha = sample([&](double x) { return d.alpha(x); }, c.t);
    c.V = sample([](double x) { return 10.0 * std::exp(-x) * std::cos(3.0 * x); }, c.t);
    c.V[1234] = -12.5;
    return c;
}

TEST(RunMetrics, DisturbanceWindows) {
    const disturbed_run d;
    const auto c = make_columns(d);
    const auto m = compute_run_metrics({"lqr_L050_dist", "LQR", 0.5}, c.view(), d.t_d);
    EXPECT_TRUE(m.disturbance);

    // Pre-disturbance window [0, t_d): the first-order closed forms (tolerances as in StepMetrics).
    const double tol = 2.0 * h * h / (8.0 * d.tau);
    EXPECT_NEAR(*m.Tr_s, d.tau * std::log(9.0), 2.0 * tol);
    EXPECT_NEAR(*m.Ts_s, d.tau * std::log(50.0), tol);
    EXPECT_EQ(m.OS_pct, 0.0); // the post-jump sample at t_d (1.5 rad) is not in the window: else 50 %
    EXPECT_NEAR(*m.ess_rad, std::exp(-(d.t_d - h) / d.tau), 1e-15);
    EXPECT_TRUE(m.vib_stable_s.has_value());
    // vib_* over the whole window, also in a disturbance run: the post-t_d ringing counts.
    EXPECT_EQ(m.vib_p2p_rad, peak_to_peak(c.alpha));
    EXPECT_EQ(m.vib_stable_s, stable_time(c.t, c.alpha));
    EXPECT_GT(*m.vib_stable_s, d.t_d);

    // Whole run: Eq. 18 over all 2501 samples and the peak |V_m|.
    double sum = 0.0;
    for (std::size_t i = 0; i < c.t.size(); ++i) {
        sum += (1.0 - c.theta[i]) * (1.0 - c.theta[i]);
    }
    EXPECT_NEAR(m.RMSE_rad, std::sqrt(sum / 2501.0), 1e-15);
    EXPECT_EQ(m.V_peak_V, 12.5);

    // Post-disturbance window [t_d, T]: the sample at t_d is the post-jump value 1.5.
    ASSERT_TRUE(m.dist.has_value());
    EXPECT_NEAR(m.dist->max_deflection_rad, 0.5, 1e-15);
    // Resettle: 0.5 e^{-s/tau2} = 0.02 at s = tau2 ln 25; interpolation error h^2 / (8 tau2), doubled.
    EXPECT_NEAR(*m.dist->resettle_s, d.tau2 * std::log(25.0), 2.0 * h * h / (8.0 * d.tau2));

    // Largest |alpha| after t_d and its stable time, from the closed form (both terms).
    const fn a = [&](double x) {
        return d.alpha(x);
    };
    const double w_max = d.w + 4.0;
    const double add_max = 0.3 * w_max * w_max; // |alpha''| <= sum of A (w + sigma)^2 of both terms
    EXPECT_NEAR(m.dist->max_alpha_rad, max_abs(a, d.t_d, d.t_d + 1.0), extremum_tol(add_max));
    const double t_star = last_root([&](double x) { return std::abs(d.alpha(x)) - 0.002; }, d.t_d, 5.0);
    const fn ad = [&](double x) {
        return (d.alpha(x + 1e-7) - d.alpha(x - 1e-7)) / 2e-7;
    };
    const fn add = [&](double x) {
        return (d.alpha(x + 1e-4) - 2.0 * d.alpha(x) + d.alpha(x - 1e-4)) / 1e-8;
    };
    const double crossing = crossing_tol(add, ad, t_star);
    ASSERT_LT(crossing, 1e-3);
    ASSERT_TRUE(m.dist->alpha_stable_s.has_value());
    EXPECT_NEAR(*m.dist->alpha_stable_s, t_star - d.t_d, crossing); // measured from t_d
}

TEST(RunMetrics, DisturbanceNeverLeavingTheBandAndNotSettling) {
    const auto t = grid();
    const std::vector<double> r(t.size(), 1.0);
    const std::vector<double> theta(t.size(), 1.005);
    const auto alpha = sample([](double x) { return 0.01 * std::cos(2.0 * std::numbers::pi * x); }, t);
    const auto d = disturbance_window_metrics(t, r, theta, alpha, 2.0);
    EXPECT_EQ(d.resettle_s, 0.0); // never leaves the band after t_d
    EXPECT_NEAR(d.max_deflection_rad, 0.005, 1e-15);
    EXPECT_FALSE(d.alpha_stable_s.has_value()); // still ringing at 5 s
    std::vector<double> drift = theta;
    drift.back() = 1.1;
    EXPECT_FALSE(disturbance_window_metrics(t, r, drift, alpha, 2.0).resettle_s.has_value());
}

TEST(RunMetrics, DisturbanceBetweenSamples) {
    const auto t = grid();
    const std::vector<double> r(t.size(), 1.0);
    std::vector<double> theta(t.size(), 1.0);
    theta[1000] = 1.3; // t = 2.000 s: before t_d = 2.001, so in [0, t_d)
    theta[1001] = 1.2; // t = 2.002 s: the first post-disturbance sample
    const std::vector<double> zero(t.size(), 0.0);
    const auto m = compute_run_metrics({"x", "PD-Hinf", 1.0}, {t, r, theta, zero, zero}, 2.001);
    EXPECT_NEAR(m.OS_pct, 30.0, 1e-9);
    EXPECT_NEAR(m.dist->max_deflection_rad, 0.2, 1e-12);
    EXPECT_NEAR(*m.dist->resettle_s, 2.002 + h * (0.2 - 0.02) / 0.2 - 2.001, 1e-12);
    EXPECT_EQ(m.dist->alpha_stable_s, 0.0);
}

TEST(RunMetrics, NoDisturbanceRunHasNoDistFields) {
    const disturbed_run d;
    auto c = make_columns(d);
    c.theta = sample([](double x) { return 1.0 - std::exp(-x / 0.1); }, c.t);
    const auto m = compute_run_metrics({"pd_L075", "PD-Hinf", 0.75}, c.view());
    EXPECT_FALSE(m.disturbance);
    EXPECT_FALSE(m.dist.has_value());
    EXPECT_FALSE(m.RI.has_value());
    EXPECT_NEAR(m.vib_p2p_rad, peak_to_peak(c.alpha), 0.0); // the whole run
}

TEST(RunMetrics, InvalidInputs) {
    const disturbed_run d;
    auto c = make_columns(d);
    EXPECT_THROW((void)compute_run_metrics({"x", "LQR", 0.5}, c.view(), 0.0), std::invalid_argument);
    EXPECT_THROW((void)compute_run_metrics({"x", "LQR", 0.5}, c.view(), 5.01), std::invalid_argument);
    EXPECT_THROW((void)compute_run_metrics({"x", "LQR", 0.5}, c.view(), NAN), std::invalid_argument);
    EXPECT_THROW((void)compute_run_metrics({"x", "", 0.5}, c.view()), std::invalid_argument);
    EXPECT_THROW((void)compute_run_metrics({"x", "LQR", 0.0}, c.view()), std::invalid_argument);
    EXPECT_THROW((void)compute_run_metrics({"x", "LQR", 0.5}, c.view(), std::nullopt, -1.0),
                 std::invalid_argument);
    c.V.pop_back();
    try {
        (void)compute_run_metrics({"x", "LQR", 0.5}, c.view());
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("V_m"), std::string::npos) << e.what();
    }
}

run_metrics run(const char* id, const char* controller, double L, bool dist, double rmse_value) {
    run_metrics m;
    m.run_id = id;
    m.controller = controller;
    m.L_m = L;
    m.disturbance = dist;
    m.RMSE_rad = rmse_value;
    m.RI = 99.0; // overwritten
    return m;
}

TEST(RunMetrics, FillRobustnessIndices) {
    std::vector<run_metrics> runs{
        run("lqr50", "LQR", 0.50, false, 0.1061),     run("lqr75", "LQR", 0.75, false, 0.1246),
        run("lqr75d", "LQR", 0.75, true, 0.1390),     run("lqr100d", "LQR", 1.00, true, 0.1648),
        run("pd100", "PD-Hinf", 1.00, false, 0.0452), run("lqr50d", "LQR", 0.5, true, 0.1229)};
    fill_robustness_indices(runs);
    EXPECT_FALSE(runs[0].RI.has_value()); // the nominal run
    EXPECT_NEAR(*runs[1].RI, (0.1246 - 0.1061) / 0.1061, 1e-15);
    EXPECT_NEAR(*runs[2].RI, (0.1390 - 0.1246) / 0.1246, 1e-15); // same L, without disturbance
    EXPECT_FALSE(runs[3].RI.has_value());                        // no LQR 100 cm run without disturbance
    EXPECT_FALSE(runs[4].RI.has_value());                        // no PD-Hinf 50 cm run
    EXPECT_NEAR(*runs[5].RI, (0.1229 - 0.1061) / 0.1061, 1e-15);

    runs.push_back(run("dup", "LQR", 0.7500001, false, 0.2));
    EXPECT_THROW(fill_robustness_indices(runs), std::invalid_argument);
}

} // namespace
} // namespace flm::paper
