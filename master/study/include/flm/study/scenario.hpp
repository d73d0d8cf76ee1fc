#pragma once
// One run of a system with its metrics: the study engine's unit of work, shared by `flm-cosim paper`
// and `flm-cosim sweep`. The run gets its own FMU instances (from FMUs loaded once and shared
// read-only), the values of `overrides` set over the system's parameters before initialisation, is
// stepped on the calling thread by the master's fixed_step_algorithm, and its metrics are computed by
// flm::paper::compute_run_metrics from a sample_store (bounded memory: a run's series is kept only until
// its metrics are done, unless `series_file` writes it out).
//
// Status of a run (never an exception for the run's own problems):
//   ok          metrics computed;
//   diverged    a recorded signal became non-finite or larger in magnitude than `divergence_bound`
//               (in the signal's unit): a result, not a failure; the run stops there, no metrics;
//   failed      an FMU error, a timeout, a failed read-back or metrics on invalid signals;
//   interrupted a signal asked flm-cosim to stop (master::interruption::requested()): the run stopped
//               between two communication points.

#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flm/master/fixed_step_algorithm.hpp"
#include "flm/master/slave.hpp"
#include "flm/master/system.hpp"
#include "flm/paper/metrics.hpp"
#include "flm/study/sample_store.hpp"

namespace flm::study {

/// The system every run starts from: its structure (the file's parameter bindings and --set values) and
/// the loaded FMU of each instance.
struct prepared_system {
    master::system_structure structure;
    std::vector<std::shared_ptr<const master::fmu>> fmus; ///< per instance, shared by all runs
};

/// What the after-run hook sees: the run's instances after a complete run (fmi2Terminate done, so only
/// getters), the algorithm (its step plan) and the disturbance time read back.
struct run_context {
    const master::system_structure& system;
    const std::vector<master::slave*>& slaves;
    const master::fixed_step_algorithm& algorithm;
    std::optional<double> disturbance_time;
};

struct scenario {
    paper::run_identity id;
    /// Set like --set before initialisation, over the system's parameters.
    std::vector<std::pair<master::variable_id, master::value>> overrides;
    master::experiment experiment;
    master::slave_options slave;
    /// The recorded columns (series_file's columns after `time`).
    std::vector<master::recorded_variable> columns;
    /// Indices into `columns` of the metrics' signals r, theta, alpha, V_m (each a Real variable).
    std::array<std::size_t, 4> signals{0, 1, 2, 3};
    /// Read back after the run: a non-zero angle makes it a disturbance run at the time.
    std::optional<std::array<master::variable_ref, 2>> disturbance;
    /// The recorded columns as CSV (master::csv_writer: `<file>.partial.csv` when the run stops early).
    std::optional<std::filesystem::path> series_file;
    double alpha_threshold = paper::default_alpha_threshold;
    /// |signal| above this is divergence; empty: only non-finite values are.
    std::optional<double> divergence_bound;
    /// More observers of the run (after the engine's own).
    std::vector<master::observer*> observers;
    /// Called after a complete run, before the metrics; an exception from it makes the run failed.
    std::function<void(const run_context&)> after_run;
    /// Samples kept in memory before the spill file (sample_store's block).
    std::size_t memory_block = sample_store::default_block;
};

enum class run_status { ok, diverged, failed, interrupted };

/// "ok", "diverged", "failed", "interrupted".
[[nodiscard]] const char* to_string(run_status s) noexcept;

struct scenario_result {
    run_status status = run_status::failed;
    std::optional<paper::run_metrics> metrics; ///< present exactly when ok
    std::string message;                       ///< why it diverged, failed or stopped
    double seconds = 0.0;                      ///< wall time of the run
};

/// Runs one scenario on `system`. Never throws for the run's own problems (see the status list above);
/// throws std::invalid_argument for an inconsistent scenario (signal index out of range, instance count).
[[nodiscard]] scenario_result run_scenario(const prepared_system& system, const scenario& s);

} // namespace flm::study
