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

std::span<const double> head(std::span<const double> s, std::size_t n) {
    return s.first(n);
}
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

run_metrics compute_run_metrics(const run_identity& id, const run_columns& c,
                                std::optional<double> disturbance_time, double alpha_threshold) {
    validate_signal(c.time, c.r, "compute_run_metrics (r)");
    validate_signal(c.time, c.theta, "compute_run_metrics (theta)");
    validate_signal(c.time, c.alpha, "compute_run_metrics (alpha)");
    validate_signal(c.time, c.V_m, "compute_run_metrics (V_m)");
    if (id.controller.empty()) {
        throw std::invalid_argument("compute_run_metrics: controller is empty");
    }
    if (!std::isfinite(id.L_m) || id.L_m <= 0.0) {
        throw std::invalid_argument("compute_run_metrics: L_m must be finite and > 0");
    }
    detail::require_threshold(alpha_threshold, "compute_run_metrics");

    run_metrics m;
    m.run_id = id.run_id;
    m.controller = id.controller;
    m.L_m = id.L_m;
    m.disturbance = disturbance_time.has_value();

    // Step metrics on [0, t_d) for disturbance runs, on the whole run otherwise.
    const std::size_t n = m.disturbance
                              ? detail::disturbance_split(c.time, *disturbance_time, "compute_run_metrics")
                              : c.time.size();
    const auto t = head(c.time, n);
    const auto theta = head(c.theta, n);
    const double r_step = c.r[n - 1];
    detail::require_step_level(r_step, "compute_run_metrics");

    m.Tr_s = rise_time(t, theta, r_step);
    m.Ts_s = settling_time(t, theta, r_step);
    m.OS_pct = overshoot_pct(theta, r_step);
    m.ess_rad = steady_state_error(t, theta, r_step);

    // Whole run (vib_* over the whole window, also for disturbance runs): Eq. 18, the
    // vibration pair and the actuator peak.
    m.vib_p2p_rad = peak_to_peak(c.alpha);
    m.vib_stable_s = stable_time(c.time, c.alpha, alpha_threshold);
    m.RMSE_rad = rmse(c.r, c.theta);
    m.V_peak_V = peak_abs(c.V_m);
    if (m.disturbance) {
        m.dist =
            disturbance_window_metrics(c.time, c.r, c.theta, c.alpha, *disturbance_time, alpha_threshold);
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
