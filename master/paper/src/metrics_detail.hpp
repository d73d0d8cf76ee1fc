#pragma once
// Internal helpers shared by the metric sources (not installed).

#include <cstddef>
#include <span>
#include <string_view>

namespace flm::paper::detail {

enum class exit_kind { never_left, exited, not_settled };

struct band_exit {
    exit_kind kind = exit_kind::never_left;
    double time = 0.0; ///< interpolated last exit time when kind == exited
};

/// Last exit of y from |y - center| <= half_width (docs/paper-notes.md: "last exit from the band"). The
/// crossing between the last outside sample k and sample k + 1 is interpolated linearly on the boundary that
/// y_k lies beyond. Expects validated input.
[[nodiscard]] band_exit last_exit(std::span<const double> t, std::span<const double> y, double center,
                                  double half_width);

/// Index of the first sample of the post-disturbance window (t >= t_d - 1e-9 max(1, |t_d|)); throws
/// std::invalid_argument unless 0 < index < t.size().
[[nodiscard]] std::size_t disturbance_split(std::span<const double> t, double t_d, std::string_view what);

/// Throws std::invalid_argument unless r is finite and non-zero.
void require_step_level(double r, std::string_view what);

/// Throws std::invalid_argument unless threshold is finite and > 0.
void require_threshold(double threshold, std::string_view what);

} // namespace flm::paper::detail
