#pragma once
// results/report.md of `flm-cosim paper`: Tables 3-19 rebuilt (paper's printed value, ours,
// difference), notes on the differences, closed-loop eigenvalues, coupling errors, the designed controller.
// Pure text generation: no I/O.

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "flm/paper/metrics.hpp"
#include "flm/paper/paper_values.hpp"
#include "flm/paper/scenarios.hpp"

namespace flm::paper {

/// One finished run with what the report needs beyond metrics.csv.
struct run_result {
    paper_run run;
    run_metrics metrics;
    std::optional<double> coupling_continuous_rad;   ///< max |state - continuous loop| (theta, alpha)
    std::optional<double> coupling_sampled_data_rad; ///< max |state - exact sampled-data loop|
    /// Bound of coupling_continuous_rad: h max(|theta_dot|, |alpha_dot|). Holding V_m over a step acts, to
    /// first order, like a delay of h/2, so the state lags the continuous loop by about (h/2) |x'|; the
    /// bound allows twice that.
    std::optional<double> coupling_continuous_bound_rad;
};

/// Closed-loop eigenvalues of one design on the plant of one length (from read-back values).
struct design_eigenvalues {
    std::string controller;
    double L_m = 0.5;
    std::vector<std::complex<double>> eigenvalues;
};

/// A metric of one run by metrics.csv column id. `applicable` false: the field is empty for this run;
/// applicable with an empty value: not settled.
struct metric_value {
    bool applicable = false;
    std::optional<double> value;
};
/// @throws std::invalid_argument for an unknown column id
[[nodiscard]] metric_value metric_of(const run_metrics& m, const std::string& quantity);

/// One line of a rebuilt table.
struct comparison_row {
    int table = 0;
    std::string controller;
    std::string condition;
    std::string quantity;
    std::string paper_text;           ///< as printed ("0.156", "No Stable")
    std::optional<double> paper;      ///< the printed number, if numeric
    std::string run_id;               ///< our run, empty if not part of this invocation
    metric_value ours;                ///< ours (applicable false when the run is missing)
    std::optional<double> difference; ///< ours - paper, when both are numbers
};

/// Our run for a paper_values condition ("L075", "L050_dist", "L100_nodist") of a controller.
/// @throws std::invalid_argument for a malformed condition
[[nodiscard]] std::string run_id_for_condition(const std::string& controller, const std::string& condition);

/// Every paper_values entry (paper's controllers) paired with our value, in table order; then, for each
/// table, the same quantities for our other controllers (PD, Hinf-designed) with an empty paper value.
[[nodiscard]] std::vector<comparison_row> comparison_rows(const std::vector<run_result>& runs,
                                                          const paper_values& values);

struct report_inputs {
    std::vector<run_result> runs;
    std::vector<design_eigenvalues> eigenvalues;
    std::vector<std::string> designed_controller_lines; ///< read-back facts about flm_hinf_designed
    std::string lqr_gain_text; ///< "[K_1 K_2 K_3 K_4]" read back from flm_lqr, empty if LQR did not run
    double step_size = 1e-4;
    double stop_time = 5.0;
    double output_interval = 2e-3;
    double alpha_threshold = default_alpha_threshold;
    double sampled_data_bound_rad = 1e-6;
    /// The plant solver that produced the numbers, read back from the plant FMUs (parameter `solver`).
    std::string plant_solver;
    std::vector<std::string> failed_runs; ///< never non-empty when a report is written; kept for tests
};

/// The whole report.md.
[[nodiscard]] std::string make_report(const report_inputs& in, const paper_values& values);

/// The one-screen summary printed at the end of `flm-cosim paper`.
[[nodiscard]] std::string summary_table(const std::vector<run_result>& runs);

/// "%.6g"-style text of an optional metric: the number, "not settled", or "" (not applicable).
[[nodiscard]] std::string metric_text(const metric_value& v, const char* format = "%.4g");

} // namespace flm::paper
