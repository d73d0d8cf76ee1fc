// One run's metrics (docs/paper-notes.md "What the tables measure", "Disturbance") and RI across runs (Eq.
// 19).
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

#include "flm/paper/metrics.hpp"
#include "metrics_detail.hpp"

namespace flm::paper {
namespace {

std::span<const double> tail(std::span<const double> s, std::size_t k) {
    return s.subspan(k);
}

// Exact duration from t_d: 0 when the signal never leaves the band after t_d.
std::optional<double> duration_after(const detail::band_exit& e, double t_d) {
    switch (e.kind) {
    case detail::exit_kind::never_left:
        return 0.0;
    case detail::exit_kind::not_settled:
        return std::nullopt;
    case detail::exit_kind::exited:
        break;
    }
    return std::max(0.0, e.time - t_d);
}

using run_key = std::tuple<std::string, long, bool>;

run_key key_of(const std::string& controller, double L_m, bool disturbance) {
    return {controller, std::lround(L_m * 100.0), disturbance};
}

} // namespace

disturbance_metrics disturbance_window_metrics(std::span<const double> t, std::span<const double> r,
                                               std::span<const double> theta, std::span<const double> alpha,
                                               double t_d, double threshold) {
    constexpr std::string_view what = "disturbance_window_metrics";
    validate_signal(t, r, "disturbance_window_metrics (r)");
    validate_signal(t, theta, "disturbance_window_metrics (theta)");
    validate_signal(t, alpha, "disturbance_window_metrics (alpha)");
    detail::require_threshold(threshold, what);
    const std::size_t k = detail::disturbance_split(t, t_d, what);
    const double r_final = r.back();
    detail::require_step_level(r_final, what);

    disturbance_metrics d;
    for (std::size_t i = k; i < t.size(); ++i) {
        d.max_deflection_rad = std::max(d.max_deflection_rad, std::abs(theta[i] - r[i]));
        d.max_alpha_rad = std::max(d.max_alpha_rad, std::abs(alpha[i]));
    }
    const auto tt = tail(t, k);
    d.resettle_s = duration_after(
        detail::last_exit(tt, tail(theta, k), r_final, settling_band_fraction * std::abs(r_final)), t_d);
    d.alpha_stable_s = duration_after(detail::last_exit(tt, tail(alpha, k), 0.0, threshold), t_d);
    return d;
}

namespace {

// The columns form as a sample_source (for the one implementation below).
class columns_source final : public sample_source {
public:
    explicit columns_source(const run_columns& c) : c_(c) {}
    std::size_t size() const override { return c_.time.size(); }
    run_sample at(std::size_t i) const override {
        return {c_.time[i], c_.r[i], c_.theta[i], c_.alpha[i], c_.V_m[i]};
    }
    void scan(const std::function<void(const run_sample&)>& f) const override {
        for (std::size_t i = 0; i < size(); ++i)
            f(at(i));
    }

private:
    const run_columns& c_;
};

// First index with t >= t_d - tol (std::lower_bound on the strictly increasing time), by random access.
std::size_t split_index(const sample_source& s, double t_d) {
    if (!std::isfinite(t_d))
        return 0; // require_split names it
    const double bound = t_d - detail::disturbance_tolerance(t_d);
    std::size_t lo = 0;
    std::size_t hi = s.size();
    while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (s.at(mid).t < bound)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

} // namespace

run_metrics compute_run_metrics(const run_identity& id, const run_columns& c,
                                std::optional<double> disturbance_time, double alpha_threshold) {
    validate_signal(c.time, c.r, "compute_run_metrics (r)");
    validate_signal(c.time, c.theta, "compute_run_metrics (theta)");
    validate_signal(c.time, c.alpha, "compute_run_metrics (alpha)");
    validate_signal(c.time, c.V_m, "compute_run_metrics (V_m)");
    return compute_run_metrics(id, columns_source(c), disturbance_time, alpha_threshold);
}

run_metrics compute_run_metrics(const run_identity& id, const sample_source& samples,
                                std::optional<double> disturbance_time, double alpha_threshold) {
    constexpr std::string_view what = "compute_run_metrics";
    const std::size_t size = samples.size();
    if (size == 0) {
        throw std::invalid_argument("compute_run_metrics: no samples");
    }
    if (id.controller.empty()) {
        throw std::invalid_argument("compute_run_metrics: controller is empty");
    }
    if (!std::isfinite(id.L_m) || id.L_m <= 0.0) {
        throw std::invalid_argument("compute_run_metrics: L_m must be finite and > 0");
    }
    detail::require_threshold(alpha_threshold, what);

    run_metrics m;
    m.run_id = id.run_id;
    m.controller = id.controller;
    m.L_m = id.L_m;
    m.disturbance = disturbance_time.has_value();

    // Step metrics on [0, t_d) for disturbance runs, on the whole run otherwise; the dist_* window is
    // [t_d, T] with its band around r(T).
    const double t_d = disturbance_time.value_or(0.0);
    const std::size_t n = m.disturbance ? split_index(samples, t_d) : size;
    if (m.disturbance) {
        detail::require_split(t_d, n, size, samples.at(0).t, samples.at(size - 1).t, what);
    }
    const double r_step = samples.at(n - 1).r;
    detail::require_step_level(r_step, what);
    const double r_final = samples.at(size - 1).r;
    if (m.disturbance) {
        detail::require_step_level(r_final, "disturbance_window_metrics");
    }

    const double s = r_step > 0.0 ? 1.0 : -1.0;
    detail::first_crossing_tracker t10(0.1 * r_step, s);
    detail::first_crossing_tracker t90(0.9 * r_step, s);
    detail::last_exit_tracker settle(r_step, settling_band_fraction * std::abs(r_step));
    detail::last_exit_tracker vibration(0.0, alpha_threshold);
    detail::last_exit_tracker resettle(r_final, settling_band_fraction * std::abs(r_final));
    detail::last_exit_tracker alpha_settle(0.0, alpha_threshold);
    double theta_max = 0.0;
    double theta_min = 0.0;
    double theta_last = 0.0;
    double alpha_max = 0.0;
    double alpha_min = 0.0;
    double square_sum = 0.0;
    double v_peak = 0.0;
    disturbance_metrics d;
    std::size_t i = 0;
    samples.scan([&](const run_sample& x) {
        if (i < n) { // the step window: Tr, Ts, OS, ess
            t10.add(x.t, x.theta);
            t90.add(x.t, x.theta);
            settle.add(x.t, x.theta);
            theta_max = i == 0 ? x.theta : std::max(theta_max, x.theta);
            theta_min = i == 0 ? x.theta : std::min(theta_min, x.theta);
            theta_last = x.theta;
        } else { // after the disturbance
            d.max_deflection_rad = std::max(d.max_deflection_rad, std::abs(x.theta - x.r));
            d.max_alpha_rad = std::max(d.max_alpha_rad, std::abs(x.alpha));
            resettle.add(x.t, x.theta);
            alpha_settle.add(x.t, x.alpha);
        }
        // The whole run: vibration pair, Eq. 18 and the actuator peak.
        alpha_max = i == 0 ? x.alpha : std::max(alpha_max, x.alpha);
        alpha_min = i == 0 ? x.alpha : std::min(alpha_min, x.alpha);
        vibration.add(x.t, x.alpha);
        square_sum += (x.r - x.theta) * (x.r - x.theta);
        v_peak = std::max(v_peak, std::abs(x.V_m));
        ++i;
    });

    const auto t10_time = t10.time();
    const auto t90_time = t90.time();
    if (t10_time && t90_time) {
        m.Tr_s = *t90_time - *t10_time;
    }
    const auto settled = settle.result();
    if (settled.kind != detail::exit_kind::not_settled) {
        m.Ts_s = settled.time;
        m.ess_rad = r_step - theta_last;
    }
    const double peak = r_step > 0.0 ? theta_max : -theta_min; // Eq. 17, mirrored for r < 0
    m.OS_pct = std::max(0.0, (peak - std::abs(r_step)) / std::abs(r_step) * 100.0);
    m.vib_p2p_rad = alpha_max - alpha_min;
    const auto vib = vibration.result();
    if (vib.kind != detail::exit_kind::not_settled) {
        m.vib_stable_s = vib.time;
    }
    m.RMSE_rad = std::sqrt(square_sum / static_cast<double>(size)); // Eq. 18
    m.V_peak_V = v_peak;
    if (m.disturbance) {
        d.resettle_s = duration_after(resettle.result(), t_d);
        d.alpha_stable_s = duration_after(alpha_settle.result(), t_d);
        m.dist = d;
    }
    return m;
}

void fill_robustness_indices(std::span<run_metrics> runs) {
    std::map<run_key, const run_metrics*> by_key;
    for (const auto& run : runs) {
        const auto [it, inserted] = by_key.emplace(key_of(run.controller, run.L_m, run.disturbance), &run);
        if (!inserted) {
            throw std::invalid_argument("fill_robustness_indices: runs '" + it->second->run_id + "' and '" +
                                        run.run_id + "' share controller " + run.controller +
                                        ", L and disturbance");
        }
    }
    for (auto& run : runs) {
        const bool nominal = !run.disturbance && std::lround(run.L_m * 100.0) == 50;
        run.RI.reset();
        if (nominal) {
            continue;
        }
        // Length runs against 50 cm without disturbance; disturbance runs against the same L without.
        const double ref_L = run.disturbance ? run.L_m : 0.5;
        const auto it = by_key.find(key_of(run.controller, ref_L, false));
        if (it != by_key.end()) {
            run.RI = robustness_index(it->second->RMSE_rad, run.RMSE_rad);
        }
    }
}

} // namespace flm::paper
