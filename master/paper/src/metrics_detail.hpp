#pragma once
// Internal helpers shared by the metric sources (not installed). The band and level searches are written
// once, as trackers that see the samples in time order: the span functions (rise_time, settling_time, ...)
// feed them a whole signal, compute_run_metrics over a sample_source feeds them one sample at a time, so
// both give the same doubles.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

namespace flm::paper::detail {

enum class exit_kind { never_left, exited, not_settled };

struct band_exit {
    exit_kind kind = exit_kind::never_left;
    double time = 0.0; ///< interpolated last exit time when kind == exited; the first time when never_left
};

/// Last exit of y from |y - center| <= half_width (docs/paper-notes.md: "last exit from the band"): the
/// crossing between the last outside sample k and sample k + 1, interpolated linearly on the boundary that
/// y_k lies beyond. Needs only the last outside sample and the one after it.
class last_exit_tracker {
public:
    last_exit_tracker(double center, double half_width) : center_(center), half_width_(half_width) {}

    void add(double t, double y) {
        if (!started_) {
            started_ = true;
            t_first_ = t;
        }
        if (std::abs(y - center_) > half_width_) {
            outside_ = true;
            after_ = false;
            t_out_ = t;
            y_out_ = y;
        } else if (outside_ && !after_) {
            after_ = true;
            t_after_ = t;
            y_after_ = y;
        }
    }

    [[nodiscard]] band_exit result() const {
        if (!outside_)
            return {exit_kind::never_left, t_first_};
        if (!after_)
            return {exit_kind::not_settled, 0.0};
        const double e0 = y_out_ - center_;
        const double e1 = y_after_ - center_;
        const double boundary = e0 > 0.0 ? half_width_ : -half_width_;
        const double frac = (boundary - e0) / (e1 - e0);
        return {exit_kind::exited, t_out_ + frac * (t_after_ - t_out_)};
    }

private:
    double center_;
    double half_width_;
    bool started_ = false;
    bool outside_ = false; ///< some sample so far was outside the band
    bool after_ = false;   ///< the sample after the last outside one was seen
    double t_first_ = 0.0;
    double t_out_ = 0.0;
    double y_out_ = 0.0;
    double t_after_ = 0.0;
    double y_after_ = 0.0;
};

/// First time y reaches `level` moving towards r (sign s of r), interpolated linearly with the sample
/// before; a first sample already past the level counts as crossing at its own time.
class first_crossing_tracker {
public:
    first_crossing_tracker(double level, double s) : level_(level), s_(s) {}

    void add(double t, double y) {
        if (found_)
            return;
        if (s_ * y >= s_ * level_) {
            found_ = true;
            if (!started_) {
                time_ = t;
            } else {
                const double frac = (level_ - y_prev_) / (y - y_prev_);
                time_ = t_prev_ + frac * (t - t_prev_);
            }
        }
        started_ = true;
        t_prev_ = t;
        y_prev_ = y;
    }

    [[nodiscard]] std::optional<double> time() const {
        return found_ ? std::optional<double>(time_) : std::nullopt;
    }

private:
    double level_;
    double s_;
    bool started_ = false;
    bool found_ = false;
    double time_ = 0.0;
    double t_prev_ = 0.0;
    double y_prev_ = 0.0;
};

/// Span form of last_exit_tracker. Expects validated input.
[[nodiscard]] band_exit last_exit(std::span<const double> t, std::span<const double> y, double center,
                                  double half_width);

/// The tolerance that absorbs the rounding of t_d on the grid: a sample belongs to the post-disturbance
/// window when t >= t_d - disturbance_tolerance(t_d).
[[nodiscard]] inline double disturbance_tolerance(double t_d) {
    return 1e-9 * std::max(1.0, std::abs(t_d));
}

/// Index of the first sample of the post-disturbance window (t >= t_d - disturbance_tolerance(t_d)); throws
/// std::invalid_argument unless 0 < index < t.size().
[[nodiscard]] std::size_t disturbance_split(std::span<const double> t, double t_d, std::string_view what);

/// The messages of disturbance_split for a split index k of n samples (first and last times given):
/// throws std::invalid_argument unless t_d is finite and 0 < k < n.
void require_split(double t_d, std::size_t k, std::size_t n, double t_front, double t_back,
                   std::string_view what);

/// Throws std::invalid_argument unless r is finite and non-zero.
void require_step_level(double r, std::string_view what);

/// Throws std::invalid_argument unless threshold is finite and > 0.
void require_threshold(double threshold, std::string_view what);

} // namespace flm::paper::detail
