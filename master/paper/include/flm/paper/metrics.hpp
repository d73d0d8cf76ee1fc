#pragma once
// Performance metrics of the paper's Sec. 6 (Eq. 17-19) on sampled signals, with the definitions fixed in
// docs/paper-notes.md. Pure functions, no I/O. Signals are (time, value) columns of equal length,
// time strictly increasing, every value finite; violations throw std::invalid_argument.
//
// Time conventions: times are on the data's time axis (the master starts the 1 rad step at t = 0), so
// Ts and the alpha stable time are absolute times; the dist_* times are measured from the disturbance
// time t_d. "Not settled" is an empty std::optional (nan in metrics.csv).
//
// Disturbance runs (docs/paper-notes.md "Disturbance"): the sample at t_d is the post-jump value. A sample
// belongs to the post-disturbance window [t_d, T] when t >= t_d - 1e-9 * max(1, |t_d|) (absorbs rounding of
// t_d on the grid); Tr, Ts, OS and ess are measured on the pre-disturbance window [0, t_d); RMSE, the
// vibration pair (vib_p2p, vib_stable) and the peak |V_m| on the whole run.

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace flm::paper {

/// Half-width of the settling band as a fraction of |r| (Sec. 6 ii, +-2 %).
inline constexpr double settling_band_fraction = 0.02;
/// Default |alpha| threshold of the vibration stable time (rad); the paper reads its values off plots.
inline constexpr double default_alpha_threshold = 0.002;

/// Throws std::invalid_argument naming `what` unless t is non-empty, t.size() == y.size(), t strictly
/// increasing and every sample of t and y finite.
void validate_signal(std::span<const double> t, std::span<const double> y, std::string_view what);

/// Tr: first crossing of 0.9 r minus first crossing of 0.1 r (fractions of the reference, not of the
/// final value), each linearly interpolated between samples (a first sample already past a level counts
/// as crossing at t.front()). Empty if y never reaches 0.9 r. r must be finite and non-zero; for r < 0
/// the signal is mirrored.
[[nodiscard]] std::optional<double> rise_time(std::span<const double> t, std::span<const double> y, double r);

/// Ts: time of the last exit from the band |y - r| <= 0.02 |r|, interpolated at the crossing; t.front()
/// if y never leaves the band; empty (not settled) if the last sample is outside.
[[nodiscard]] std::optional<double> settling_time(std::span<const double> t, std::span<const double> y,
                                                  double r);

/// OS, Eq. 17 with final value r: (max(y) - r) / r * 100, floored at 0 (mirrored for r < 0).
[[nodiscard]] double overshoot_pct(std::span<const double> y, double r);

/// ess = r - y(T) at the last sample when settling_time() is a number, else empty (not settled).
[[nodiscard]] std::optional<double> steady_state_error(std::span<const double> t, std::span<const double> y,
                                                       double r);

/// RMSE, Eq. 18: sqrt(sum_i (r_i - y_i)^2 / n) over all samples.
[[nodiscard]] double rmse(std::span<const double> r, std::span<const double> y);

/// RI, Eq. 19: |RMSE_nom - RMSE_var| / RMSE_nom. Throws unless rmse_nom > 0 and both are finite, >= 0.
[[nodiscard]] double robustness_index(double rmse_nom, double rmse_var);

/// max(y) - min(y) (the "maximum vibration peak to peak" of Tables 4, 7, 10).
[[nodiscard]] double peak_to_peak(std::span<const double> y);

/// max |y|.
[[nodiscard]] double peak_abs(std::span<const double> y);

/// Time of the first sample where y is largest.
[[nodiscard]] double peak_time(std::span<const double> t, std::span<const double> y);

/// Vibration stable time: last time |alpha| > threshold, interpolated at the crossing of |alpha| =
/// threshold; t.front() (0 for the master's runs) if |alpha| never exceeds it; empty (not settled) if the
/// last sample exceeds it. threshold must be finite and > 0.
[[nodiscard]] std::optional<double> stable_time(std::span<const double> t, std::span<const double> alpha,
                                                double threshold = default_alpha_threshold);

/// Metrics after the disturbance, all measured on [t_d, T] (Tables 11, 13, 14, 16, 17, 19).
struct disturbance_metrics {
    double max_deflection_rad = 0.0; ///< max |theta - r| over [t_d, T]
    /// Last exit from the +-2 % band around r(T) minus t_d; 0 if theta never leaves it after t_d; empty
    /// (not settled) if the last sample is outside.
    std::optional<double> resettle_s;
    double max_alpha_rad = 0.0; ///< max |alpha| over [t_d, T]
    /// Last time |alpha| > threshold minus t_d (a duration from the disturbance, like Tables 13/16/19's
    /// "Stable time" and like dist_resettle_s); 0 if |alpha| never exceeds it after t_d; empty (not
    /// settled) if the last sample exceeds it.
    std::optional<double> alpha_stable_s;
};

/// Computes disturbance_metrics from whole-run columns. Throws std::invalid_argument unless t_d is finite,
/// at least one sample precedes it and at least one sample is at or after it.
[[nodiscard]] disturbance_metrics disturbance_window_metrics(std::span<const double> t,
                                                             std::span<const double> r,
                                                             std::span<const double> theta,
                                                             std::span<const double> alpha, double t_d,
                                                             double threshold = default_alpha_threshold);

/// The columns of one run, all of equal length (the master's results CSV).
struct run_columns {
    std::span<const double> time;  ///< s
    std::span<const double> r;     ///< reference (rad)
    std::span<const double> theta; ///< hub angle (rad), the "position" of Tables 3-19
    std::span<const double> alpha; ///< link deflection (rad), the "vibration"
    std::span<const double> V_m;   ///< motor voltage (V)
};

/// Identity of one run: controller ("LQR", "PD-Hinf", ...) and link length.
struct run_identity {
    std::string run_id;
    std::string controller;
    double L_m = 0.5;
};

/// Everything metrics.csv reports for one run. Empty optionals are "not settled" except RI and dist,
/// whose absence means "not applicable" (empty field).
struct run_metrics {
    std::string run_id;
    std::string controller;
    double L_m = 0.0;
    bool disturbance = false;
    std::optional<double> Tr_s;
    std::optional<double> Ts_s;
    double OS_pct = 0.0;
    std::optional<double> ess_rad;
    double RMSE_rad = 0.0;
    std::optional<double> RI; ///< filled by fill_robustness_indices(); empty: no reference run
    double vib_p2p_rad = 0.0;
    std::optional<double> vib_stable_s;
    std::optional<disturbance_metrics> dist; ///< present exactly for disturbance runs
    double V_peak_V = 0.0;
};

/// Computes every metric of one run. The step level for Tr/Ts/OS/ess is r at the last sample of the
/// (pre-disturbance) window; RMSE uses r sample by sample. RI is left empty. Throws
/// std::invalid_argument on invalid columns, an empty controller, L_m not finite and > 0, r == 0, or a
/// bad disturbance time / threshold.
[[nodiscard]] run_metrics compute_run_metrics(const run_identity& id, const run_columns& columns,
                                              std::optional<double> disturbance_time = std::nullopt,
                                              double alpha_threshold = default_alpha_threshold);

/// One sample of a run's five signals.
struct run_sample {
    double t = 0.0;
    double r = 0.0;
    double theta = 0.0;
    double alpha = 0.0;
    double V_m = 0.0;
};

/// A run's samples in time order, wherever they are kept (memory, a spill file): random access for the
/// window's last samples, and a sequential scan. The metrics read them twice at most (two samples by
/// index, then one scan), so a source need not hold them in memory.
class sample_source {
public:
    virtual ~sample_source() = default;
    [[nodiscard]] virtual std::size_t size() const = 0;
    /// Sample i < size().
    [[nodiscard]] virtual run_sample at(std::size_t i) const = 0;
    /// Calls `f` on every sample, in order.
    virtual void scan(const std::function<void(const run_sample&)>& f) const = 0;
};

/// compute_run_metrics over a sample_source, in one scan with constant memory; the same doubles as the
/// columns form on the same samples. The samples must already satisfy validate_signal (non-empty, time
/// finite and strictly increasing, every value finite): the columns form checks that first. Throws
/// std::invalid_argument for the other problems the columns form names.
[[nodiscard]] run_metrics compute_run_metrics(const run_identity& id, const sample_source& samples,
                                              std::optional<double> disturbance_time = std::nullopt,
                                              double alpha_threshold = default_alpha_threshold);

/// Fills RI (Eq. 19) of every run against its reference, keyed by (controller, L rounded to cm,
/// disturbance): a no-disturbance run at L != 0.50 m against the same controller at 0.50 m without
/// disturbance; a disturbance run against the same controller and L without disturbance. RI is empty
/// for the 0.50 m no-disturbance runs and when the reference run is absent. Throws
/// std::invalid_argument if two runs share a key.
void fill_robustness_indices(std::span<run_metrics> runs);

/// The exact metrics.csv header (one line, no newline).
inline constexpr std::string_view metrics_csv_header =
    "run_id,controller,L_m,disturbance,Tr_s,Ts_s,OS_pct,ess_rad,RMSE_rad,RI,vib_p2p_rad,vib_stable_s,"
    "dist_max_deflection_rad,dist_resettle_s,dist_max_alpha_rad,dist_alpha_stable_s,V_peak_V";

/// The metric columns of one run, from Tr_s to V_peak_V, in metrics_csv_header's order.
inline constexpr std::string_view metric_columns =
    "Tr_s,Ts_s,OS_pct,ess_rad,RMSE_rad,RI,vib_p2p_rad,vib_stable_s,dist_max_deflection_rad,dist_resettle_s,"
    "dist_max_alpha_rad,dist_alpha_stable_s,V_peak_V";
/// Number of metric_columns.
inline constexpr std::size_t metric_column_count = 13;

/// The metric fields of one run in metric_columns' order, joined by commas (no leading comma): each number
/// written by `number` ("-0" is written as 0), "nan" for not settled, empty where not applicable (RI
/// without a reference run, dist_* without a disturbance). metrics.csv and sweep.csv differ only in
/// `number`.
[[nodiscard]] std::string format_metric_fields(const run_metrics& m, std::string (*number)(double));

/// %.6g, the numbers of metrics.csv.
[[nodiscard]] std::string six_digits(double x);

/// One metrics.csv row (no newline): numbers %.6g, "nan" for not settled, empty where not applicable,
/// disturbance 0/1, L_m %.2f; run_id/controller quoted (RFC 4180) only if they need it.
[[nodiscard]] std::string format_metrics_row(const run_metrics& m);

} // namespace flm::paper
