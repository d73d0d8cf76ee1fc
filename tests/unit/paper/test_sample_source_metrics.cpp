// compute_run_metrics over a sample_source (one scan, constant memory, as the study engine uses it) against
// the definition composed of the span functions (rise_time, settling_time, ..., disturbance_window_metrics),
// exactly as compute_run_metrics was written before the sample_source form: the same doubles on every
// signal, including the edge cases of each band and level search.
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flm/paper/metrics.hpp"
#include "test_columns.hpp"

namespace flm::paper {
namespace {

using test::columns;

// The definition: each metric by its span function, on the windows of docs/paper-notes.md.
run_metrics by_definition(const run_identity& id, const columns& c, std::optional<double> t_d,
                          double threshold) {
    run_metrics m;
    m.run_id = id.run_id;
    m.controller = id.controller;
    m.L_m = id.L_m;
    m.disturbance = t_d.has_value();
    std::size_t n = c.t.size();
    if (t_d) {
        const double tol = 1e-9 * std::max(1.0, std::abs(*t_d));
        n = static_cast<std::size_t>(std::lower_bound(c.t.begin(), c.t.end(), *t_d - tol) - c.t.begin());
    }
    const std::span<const double> t(c.t.data(), n);
    const std::span<const double> theta(c.theta.data(), n);
    const double r_step = c.r[n - 1];
    m.Tr_s = rise_time(t, theta, r_step);
    m.Ts_s = settling_time(t, theta, r_step);
    m.OS_pct = overshoot_pct(theta, r_step);
    m.ess_rad = steady_state_error(t, theta, r_step);
    m.vib_p2p_rad = peak_to_peak(c.alpha);
    m.vib_stable_s = stable_time(c.t, c.alpha, threshold);
    m.RMSE_rad = rmse(c.r, c.theta);
    m.V_peak_V = peak_abs(c.V);
    if (t_d) {
        m.dist = disturbance_window_metrics(c.t, c.r, c.theta, c.alpha, *t_d, threshold);
    }
    return m;
}

// Equal as doubles (a zero's sign is not written: metrics.csv and sweep.csv print -0 as 0).
void expect_same(const std::optional<double>& a, const std::optional<double>& b, const char* what,
                 const std::string& where) {
    ASSERT_EQ(a.has_value(), b.has_value()) << what << " " << where;
    if (a) {
        EXPECT_EQ(*a, *b) << what << " " << where;
    }
}

void expect_same(const run_metrics& a, const run_metrics& b, const std::string& where) {
    expect_same(a.Tr_s, b.Tr_s, "Tr", where);
    expect_same(a.Ts_s, b.Ts_s, "Ts", where);
    EXPECT_EQ(a.OS_pct, b.OS_pct) << where;
    expect_same(a.ess_rad, b.ess_rad, "ess", where);
    EXPECT_EQ(a.RMSE_rad, b.RMSE_rad) << where;
    EXPECT_EQ(a.vib_p2p_rad, b.vib_p2p_rad) << where;
    expect_same(a.vib_stable_s, b.vib_stable_s, "vib_stable", where);
    EXPECT_EQ(a.V_peak_V, b.V_peak_V) << where;
    ASSERT_EQ(a.dist.has_value(), b.dist.has_value()) << where;
    if (a.dist) {
        EXPECT_EQ(a.dist->max_deflection_rad, b.dist->max_deflection_rad) << where;
        expect_same(a.dist->resettle_s, b.dist->resettle_s, "resettle", where);
        EXPECT_EQ(a.dist->max_alpha_rad, b.dist->max_alpha_rad) << where;
        expect_same(a.dist->alpha_stable_s, b.dist->alpha_stable_s, "alpha_stable", where);
    }
    EXPECT_EQ(format_metrics_row(a), format_metrics_row(b)) << where;
}

// A source that only scans: counts the random accesses, to hold the form to its promise of reading a
// few samples by index and the rest in one pass.
class counting_source final : public sample_source {
public:
    explicit counting_source(const columns& c) : c_(c) {}
    std::size_t size() const override { return c_.t.size(); }
    run_sample at(std::size_t i) const override {
        ++random_reads;
        return {c_.t.at(i), c_.r.at(i), c_.theta.at(i), c_.alpha.at(i), c_.V.at(i)};
    }
    void scan(const std::function<void(const run_sample&)>& f) const override {
        ++scans;
        for (std::size_t i = 0; i < size(); ++i)
            f({c_.t[i], c_.r[i], c_.theta[i], c_.alpha[i], c_.V[i]});
    }
    mutable std::size_t random_reads = 0;
    mutable int scans = 0;

private:
    const columns& c_;
};

// Random step responses: second-order-like theta with noise, a reference that may change (so that the
// window's last r differs from the first), sometimes negative, sometimes starting past the 10 % level.
columns random_run(std::mt19937_64& rng, std::size_t n, bool varying_r) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    columns c;
    const double r0 = (u(rng) > -0.8 ? 1.0 : -1.0) * (0.5 + std::abs(u(rng)));
    const double zeta = 0.2 + 0.7 * std::abs(u(rng));
    const double w = 5.0 + 20.0 * std::abs(u(rng));
    const double noise = std::abs(u(rng)) * 0.03;
    const double start = u(rng) > 0.7 ? 0.3 * r0 : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double t = 0.01 * static_cast<double>(i);
        const double r = varying_r && t > 2.5 ? r0 * 1.5 : r0;
        const double env = std::exp(-zeta * w * t);
        c.t.push_back(t);
        c.r.push_back(r);
        c.theta.push_back(start + (r - start) * (1.0 - env * std::cos(w * t)) + noise * u(rng));
        c.alpha.push_back(0.01 * env * std::sin(w * t) + noise * 0.1 * u(rng));
        c.V.push_back(10.0 * env * std::cos(3.0 * t) + u(rng));
    }
    return c;
}

TEST(SampleSourceMetrics, EqualTheDefinitionOnRandomRuns) {
    std::mt19937_64 rng(20240917);
    for (int k = 0; k < 400; ++k) {
        const bool varying_r = k % 3 == 0;
        const auto c = random_run(rng, 100 + static_cast<std::size_t>(k) * 7, varying_r);
        const std::optional<double> t_d =
            k % 2 == 0 ? std::optional<double>(c.t[c.t.size() / 2] + (k % 4 == 0 ? 0.0 : 0.004))
                       : std::nullopt;
        const double threshold = k % 5 == 0 ? 1e-6 : 0.002;
        const run_identity id{"run", "LQR", 0.5};
        const std::string where = "run " + std::to_string(k);
        const auto expected = by_definition(id, c, t_d, threshold);
        expect_same(compute_run_metrics(id, c.view(), t_d, threshold), expected, where + " (columns)");
        const counting_source source(c);
        expect_same(compute_run_metrics(id, source, t_d, threshold), expected, where + " (source)");
        EXPECT_EQ(source.scans, 1) << where;
        EXPECT_LE(source.random_reads, 2 * 64u + 4u) << where; // a binary search and the window's ends
    }
}

TEST(SampleSourceMetrics, EqualTheDefinitionAtTheEdges) {
    const run_identity id{"run", "LQR", 0.5};
    const auto check = [&](const columns& c, std::optional<double> t_d, const std::string& where) {
        expect_same(compute_run_metrics(id, c.view(), t_d),
                    by_definition(id, c, t_d, default_alpha_threshold), where);
    };
    columns c;
    for (int i = 0; i < 6; ++i) {
        c.t.push_back(i);
        c.r.push_back(1.0);
        c.V.push_back(-static_cast<double>(i));
    }
    c.theta = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0}; // never leaves the band, first sample past both levels
    c.alpha = {0.0, -0.0, 0.0, -0.0, 0.0, 0.0};
    check(c, std::nullopt, "constant");
    check(c, 2.0, "constant, disturbance on a sample");
    check(c, 2.5, "constant, disturbance between samples");
    c.theta = {0.0, 0.5, 1.5, 0.9, 1.01, 1.03}; // last sample outside: not settled
    c.alpha = {0.0, 0.01, -0.01, 0.0, 0.0, 0.003};
    check(c, std::nullopt, "not settled");
    check(c, 3.0, "not settled after the disturbance");
    c.theta = {0.0, 0.1, 0.9, 1.02, 0.98, 1.0}; // exactly on the levels and the band's edges
    check(c, std::nullopt, "on the edges");
    c.r = {-1.0, -1.0, -1.0, -1.0, -2.0, -2.0}; // negative, changing: window's last r differs
    c.theta = {0.0, -0.5, -1.2, -1.0, -1.9, -2.01};
    check(c, std::nullopt, "negative");
    check(c, 4.0, "negative, disturbance");
    c.t = {0.0};
    c.r = {1.0};
    c.theta = {0.2};
    c.alpha = {0.5};
    c.V = {3.0};
    check(c, std::nullopt, "one sample");
}

TEST(SampleSourceMetrics, TheSameErrorsAsTheColumnsForm) {
    columns c;
    for (int i = 0; i < 5; ++i) {
        c.t.push_back(i);
        c.r.push_back(i < 4 ? 1.0 : 0.0);
        c.theta.push_back(0.5);
        c.alpha.push_back(0.0);
        c.V.push_back(1.0);
    }
    const run_identity id{"run", "LQR", 0.5};
    const auto message = [&](auto&& f) {
        try {
            f();
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const counting_source source(c);
    for (const std::optional<double> t_d :
         {std::optional<double>(), std::optional<double>(0.0), std::optional<double>(9.0),
          std::optional<double>(NAN), std::optional<double>(2.0)}) {
        const auto columns_error = message([&] { (void)compute_run_metrics(id, c.view(), t_d); });
        EXPECT_NE(columns_error, "no error");
        EXPECT_EQ(message([&] { (void)compute_run_metrics(id, source, t_d); }), columns_error);
    }
    EXPECT_NE(message([&] { (void)compute_run_metrics({"x", "", 0.5}, source); }), "no error");
    EXPECT_NE(message([&] {
                  (void)compute_run_metrics({"x", "LQR", 0.5}, source, std::nullopt, 0.0);
              }),
              "no error");
}

} // namespace
} // namespace flm::paper
