#pragma once
// Test helpers: the 2 ms grid of docs/paper-notes.md, sampling of closed forms, exact crossings by bisection,
// and the linear-interpolation error bound used for the tolerances.

#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

namespace flm::paper::test {

/// Sampling step and window of the study (docs/paper-notes.md: 2 ms over 0..5 s, 2501 samples).
inline constexpr double h = 0.002;
inline constexpr std::size_t n_samples = 2501;

using fn = std::function<double(double)>;

inline std::vector<double> grid(std::size_t n = n_samples) {
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) {
        t[i] = static_cast<double>(i) * h;
    }
    return t;
}

inline std::vector<double> sample(const fn& f, const std::vector<double>& t) {
    std::vector<double> y(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
        y[i] = f(t[i]);
    }
    return y;
}

/// Root of g on [a, b] where g(a) and g(b) differ in sign, to ~1e-15 s.
inline double bisect(const fn& g, double a, double b) {
    double ga = g(a);
    for (int i = 0; i < 200 && b - a > 1e-15; ++i) {
        const double m = 0.5 * (a + b);
        const double gm = g(m);
        if ((gm > 0.0) == (ga > 0.0)) {
            a = m;
            ga = gm;
        } else {
            b = m;
        }
    }
    return 0.5 * (a + b);
}

/// First t in [a, b] with g(t) >= 0 (scanning with step 1e-5, then bisection).
inline double first_root(const fn& g, double a, double b) {
    constexpr double step = 1e-5;
    for (double t = a; t < b; t += step) {
        if (g(t + step) >= 0.0) {
            return g(t) >= 0.0 ? t : bisect(g, t, t + step);
        }
    }
    return std::numeric_limits<double>::quiet_NaN();
}

/// Last t in [a, b] with g(t) > 0, g(b) <= 0 (scanning back with step 1e-5, then bisection).
inline double last_root(const fn& g, double a, double b) {
    constexpr double step = 1e-5;
    for (double t = b; t > a; t -= step) {
        if (g(t - step) > 0.0) {
            return bisect(g, t - step, t);
        }
    }
    return std::numeric_limits<double>::quiet_NaN();
}

/// Max of |f| on [a, b] on a 1e-6 grid (closed-form reference values).
inline double max_abs(const fn& f, double a, double b) {
    double m = 0.0;
    for (double t = a; t <= b; t += 1e-6) {
        m = std::max(m, std::abs(f(t)));
    }
    return m;
}

/// Error bound of a linearly interpolated crossing at t_star: the chord deviates from the curve by at
/// most h^2/8 max|y''|, which moves the crossing by that over |y'(t_star)|; x2 for the first-order
/// approximation and the variation of y' over the step.
inline double crossing_tol(const fn& ydd, const fn& yd, double t_star) {
    const double ydd_max = max_abs(ydd, t_star - h, t_star + h);
    return 2.0 * h * h * ydd_max / (8.0 * std::abs(yd(t_star))) + 1e-12;
}

/// Error bound of a sampled extremum: the nearest sample is within h/2, so it misses the peak by at most
/// max|y''| (h/2)^2 / 2 = max|y''| h^2 / 8.
inline double extremum_tol(double ydd_max) {
    return ydd_max * h * h / 8.0 + 1e-12;
}

} // namespace flm::paper::test
