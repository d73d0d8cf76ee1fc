// Signal metrics of Sec. 6: Tr, Ts, OS (Eq. 17), ess, RMSE (Eq. 18), RI (Eq. 19), vibration.
#include "flm/paper/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "metrics_detail.hpp"

namespace flm::paper {
namespace {

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

[[noreturn]] void fail(std::string_view what, const std::string& message) {
    throw std::invalid_argument(std::string(what) + ": " + message);
}

void validate_values(std::span<const double> y, std::string_view what) {
    if (y.empty()) {
        fail(what, "signal is empty");
    }
    for (std::size_t i = 0; i < y.size(); ++i) {
        if (!std::isfinite(y[i])) {
            fail(what, "sample " + std::to_string(i) + " is not finite (" + num(y[i]) + ")");
        }
    }
}

// Time where y first reaches `level` moving towards r (sign s of r).
std::optional<double> first_crossing(std::span<const double> t, std::span<const double> y, double level,
                                     double s) {
    detail::first_crossing_tracker crossing(level, s);
    for (std::size_t i = 0; i < y.size() && !crossing.time(); ++i) {
        crossing.add(t[i], y[i]);
    }
    return crossing.time();
}

} // namespace

namespace detail {

band_exit last_exit(std::span<const double> t, std::span<const double> y, double center, double half_width) {
    last_exit_tracker tracker(center, half_width);
    for (std::size_t i = 0; i < y.size(); ++i) {
        tracker.add(t[i], y[i]);
    }
    return tracker.result();
}

std::size_t disturbance_split(std::span<const double> t, double t_d, std::string_view what) {
    const auto it = std::isfinite(t_d)
                        ? std::lower_bound(t.begin(), t.end(), t_d - disturbance_tolerance(t_d))
                        : t.begin();
    const auto k = static_cast<std::size_t>(it - t.begin());
    require_split(t_d, k, t.size(), t.front(), t.back(), what);
    return k;
}

void require_split(double t_d, std::size_t k, std::size_t n, double t_front, double t_back,
                   std::string_view what) {
    if (!std::isfinite(t_d)) {
        fail(what, "disturbance time is not finite");
    }
    if (k == 0) {
        fail(what,
             "disturbance time " + num(t_d) + " is not after the first sample (t = " + num(t_front) + ")");
    }
    if (k == n) {
        fail(what,
             "no sample at or after the disturbance time " + num(t_d) + " (last t = " + num(t_back) + ")");
    }
}

void require_step_level(double r, std::string_view what) {
    if (!std::isfinite(r) || r == 0.0) {
        fail(what, "the step reference r must be finite and non-zero, got " + num(r));
    }
}

void require_threshold(double threshold, std::string_view what) {
    if (!std::isfinite(threshold) || threshold <= 0.0) {
        fail(what, "threshold must be finite and > 0, got " + num(threshold));
    }
}

} // namespace detail

void validate_signal(std::span<const double> t, std::span<const double> y, std::string_view what) {
    if (t.empty()) {
        fail(what, "signal is empty");
    }
    if (t.size() != y.size()) {
        fail(what, "time has " + std::to_string(t.size()) + " samples but the signal has " +
                       std::to_string(y.size()));
    }
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (!std::isfinite(t[i])) {
            fail(what, "time sample " + std::to_string(i) + " is not finite (" + num(t[i]) + ")");
        }
        if (i > 0 && !(t[i] > t[i - 1])) {
            fail(what, "time is not strictly increasing at sample " + std::to_string(i) + " (" +
                           num(t[i - 1]) + " then " + num(t[i]) + ")");
        }
    }
    validate_values(y, what);
}

std::optional<double> rise_time(std::span<const double> t, std::span<const double> y, double r) {
    validate_signal(t, y, "rise_time");
    detail::require_step_level(r, "rise_time");
    const double s = r > 0.0 ? 1.0 : -1.0;
    const auto t10 = first_crossing(t, y, 0.1 * r, s);
    const auto t90 = first_crossing(t, y, 0.9 * r, s);
    if (!t10 || !t90) {
        return std::nullopt;
    }
    return *t90 - *t10;
}

std::optional<double> settling_time(std::span<const double> t, std::span<const double> y, double r) {
    validate_signal(t, y, "settling_time");
    detail::require_step_level(r, "settling_time");
    const auto e = detail::last_exit(t, y, r, settling_band_fraction * std::abs(r));
    if (e.kind == detail::exit_kind::not_settled) {
        return std::nullopt;
    }
    return e.time;
}

double overshoot_pct(std::span<const double> y, double r) {
    validate_values(y, "overshoot_pct");
    detail::require_step_level(r, "overshoot_pct");
    // Eq. 17 with final value r; for r < 0 the mirrored signal -y against -r.
    const double peak =
        r > 0.0 ? *std::max_element(y.begin(), y.end()) : -*std::min_element(y.begin(), y.end());
    return std::max(0.0, (peak - std::abs(r)) / std::abs(r) * 100.0);
}

std::optional<double> steady_state_error(std::span<const double> t, std::span<const double> y, double r) {
    if (!settling_time(t, y, r)) {
        return std::nullopt;
    }
    return r - y.back();
}

double rmse(std::span<const double> r, std::span<const double> y) {
    validate_values(r, "rmse (reference)");
    validate_values(y, "rmse (output)");
    if (r.size() != y.size()) {
        fail("rmse", "reference has " + std::to_string(r.size()) + " samples but the output has " +
                         std::to_string(y.size()));
    }
    double sum = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        sum += (r[i] - y[i]) * (r[i] - y[i]);
    }
    return std::sqrt(sum / static_cast<double>(r.size())); // Eq. 18
}

double robustness_index(double rmse_nom, double rmse_var) {
    if (!std::isfinite(rmse_nom) || rmse_nom <= 0.0) {
        fail("robustness_index", "RMSE_nom must be finite and > 0, got " + num(rmse_nom));
    }
    if (!std::isfinite(rmse_var) || rmse_var < 0.0) {
        fail("robustness_index", "RMSE_var must be finite and >= 0, got " + num(rmse_var));
    }
    return std::abs(rmse_nom - rmse_var) / rmse_nom; // Eq. 19
}

double peak_to_peak(std::span<const double> y) {
    validate_values(y, "peak_to_peak");
    const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
    return *hi - *lo;
}

double peak_abs(std::span<const double> y) {
    validate_values(y, "peak_abs");
    double peak = 0.0;
    for (const double v : y) {
        peak = std::max(peak, std::abs(v));
    }
    return peak;
}

double peak_time(std::span<const double> t, std::span<const double> y) {
    validate_signal(t, y, "peak_time");
    const auto it = std::max_element(y.begin(), y.end());
    return t[static_cast<std::size_t>(it - y.begin())];
}

std::optional<double> stable_time(std::span<const double> t, std::span<const double> alpha,
                                  double threshold) {
    validate_signal(t, alpha, "stable_time");
    detail::require_threshold(threshold, "stable_time");
    const auto e = detail::last_exit(t, alpha, 0.0, threshold);
    if (e.kind == detail::exit_kind::not_settled) {
        return std::nullopt;
    }
    return e.time;
}

} // namespace flm::paper
