#pragma once
// `flm-cosim paper`'s work on the study engine (master/study): the selected runs of the paper's study,
// each one generated SSP system run by study::run_scenario, `jobs` in parallel, with the paper's
// read-back and coupling errors (flm_paper_reference) after each run, and then the files:
//   DIR/<run_id>.csv      time, r, theta, alpha, theta_dot, alpha_dot, tip, V_m at every recorded sample
//   DIR/metrics.csv       one row per run (metrics.hpp), RI across runs (fill_robustness_indices)
//   DIR/coupling.csv      the coupling errors and their bounds
//   DIR/eigenvalues.csv   closed-loop eigenvalues of each design at each length
//   DIR/report.md         Tables 3-19 rebuilt (report.hpp), with the plant solver read back from the FMUs
//   DIR/figures/          Figs. 7-18 (figures.hpp; drawn by the caller)
// A run that fails or diverges (a recorded signal non-finite or beyond 1e6 in its unit) is named, with
// why, in DIR/metrics.partial.csv (the ok runs' rows, a `# FAILED: <run_id>: <why>` line each, a last
// `# INCOMPLETE:` line), and metrics.csv and report.md are not written. A signal (SIGINT, SIGTERM,
// SIGHUP) stops the study the same way: the finished runs in metrics.partial.csv, the rest named missing.

#include <complex>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "flm/master/slave.hpp"
#include "flm/master/system.hpp"
#include "flm/paper/paper_values.hpp"
#include "flm/paper/report.hpp"
#include "flm/paper/scenarios.hpp"
#include "flm/study/scenario.hpp"

namespace flm::paper {

/// Bound of the coupling error against the exact sampled-data loop: CVODE's error alone (measured
/// <= 4.2e-9 rad for the LQR loop). The continuous-loop bound is per run (h max |x'|).
inline constexpr double sampled_data_bound_rad = 1e-6;
/// |signal| beyond this in its unit: the run diverged (a failed run of the study).
inline constexpr double study_divergence_bound = 1e6;

struct study_settings {
    std::filesystem::path out;
    std::filesystem::path ssp_dir; ///< the generated <run_id>.ssp
    std::vector<paper_run> runs;
    double output_interval = 2e-3;
    std::optional<double> step_size; ///< default: the systems'
    std::optional<double> stop_time; ///< default: the systems'
    master::slave_options slave;
    std::size_t jobs = 1;
    /// Applied to every system before its runs (the command line's --set).
    std::function<void(master::system_structure&)> configure;
};

/// Checks the times before anything runs (a bad --step-size is a usage problem, not a failed run).
/// Throws master::error(usage).
void check_study_times(const study_settings& s);

/// One run of the study and what the report needs of it.
struct study_run {
    paper_run run;
    study::run_status status = study::run_status::failed;
    std::string message; ///< why it is not ok
    double seconds = 0.0;
    run_result result; ///< metrics and coupling errors, when ok
    std::vector<std::complex<double>> eigenvalues;
    std::vector<std::string> designed_lines; ///< read back from flm_hinf_designed
    std::string lqr_gain_text;               ///< read back from flm_lqr
    std::string plant_solver;                ///< the plant's parameter `solver`, read back
    double step_size = 1e-4;                 ///< of the run
    double stop_time = 5.0;                  ///< of the run
};

struct study_outcome {
    std::vector<study_run> runs; ///< in settings.runs' order; runs a signal kept from starting are absent
    double seconds = 0.0;        ///< wall time of the runs
    int signal = 0;              ///< the signal that stopped the study, or 0
};

/// Loads every system (each distinct FMU extracted and loaded once) and runs them, writing each
/// DIR/<run_id>.csv. One line per run on `progress`. Throws master::error for a problem found before the
/// first run (a missing .ssp, a bad --set, an output folder that cannot be written).
[[nodiscard]] study_outcome run_study(const study_settings& s, std::ostream& progress);

/// What write_study wrote.
struct study_files {
    bool complete = false;           ///< every run ok: metrics.csv and report.md written
    std::vector<run_result> results; ///< the ok runs, RI filled
    std::size_t failed = 0;          ///< runs not ok
    std::size_t missing = 0;         ///< runs a signal kept from running
};

/// Writes the files after the runs (see the top of this file). Throws master::error(io_error).
study_files write_study(const study_settings& s, const study_outcome& o, const paper_values& values);

/// Figs. 7-18 of the runs there are (a figure whose runs are missing is skipped), drawn into DIR/figures
/// by `processes` gnuplot processes. Returns how many. Throws what draw_figures throws.
int draw_study_figures(const std::filesystem::path& out, const std::vector<run_result>& runs,
                       std::size_t processes);

} // namespace flm::paper
