#pragma once
// One run of a sweep: its own FMU instances (from FMUs loaded once and shared read-only), the varied
// values set before initialisation, single-threaded stepping, then the paper's metrics of the chosen
// signals. Never throws for a failed run: the row carries the failure instead.

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "flm/master/fixed_step_algorithm.hpp"
#include "flm/master/slave.hpp"
#include "flm/master/system.hpp"
#include "flm/sweep/sweep_table.hpp"

namespace flm::sweep {

/// Which variables are r, theta, alpha and V_m for the metrics (--signals). Defaults fit the paper's
/// systems (reference -> controller -> plant).
struct signal_names {
    std::array<std::string, 4> roles{"r", "theta", "alpha", "V_m"};
    std::array<std::string, 4> variables{"reference.r", "plant.theta", "plant.alpha", "controller.V_m"};
    /// "r=a.b,theta=c.d,..." as one text (for the manifest).
    [[nodiscard]] std::string str() const;
};

/// Parses --signals "role=inst.var,..." over the defaults (roles not named keep theirs). Throws
/// error(usage) for an unknown role, a missing '=', or a name without an instance.
[[nodiscard]] signal_names parse_signals(std::string_view text);

/// The system every run starts from.
struct sweep_system {
    master::system_structure structure;                             ///< parameters of the file and --set
    std::vector<std::shared_ptr<const master::fmu>> fmus;           ///< per instance, shared by all runs
    std::array<master::variable_ref, 4> signals{};                  ///< r, theta, alpha, V_m
    std::optional<std::array<master::variable_ref, 2>> disturbance; ///< angle and time, read back
};

/// The typed value of `x` for variable `id` (Real, or Integer when x is whole). Throws error(usage) for
/// other types or a fractional Integer.
[[nodiscard]] master::value typed_value(const master::system_structure& sys, const master::variable_id& id,
                                        double x);

struct run_request {
    std::size_t run_index = 0;
    std::vector<master::variable_id> targets; ///< the value columns
    std::vector<double> values;               ///< one per target
};

struct run_options {
    master::experiment ex;
    master::slave_options slave;
    std::optional<std::filesystem::path> series_file; ///< --save-series: time, r, theta, alpha, V_m
    double alpha_threshold = paper::default_alpha_threshold;
};

/// Runs one point. Any failure (FMU error, timeout, metrics on invalid signals) is reported in the row.
[[nodiscard]] sweep_row execute_run(const sweep_system& base, const run_request& request,
                                    const run_options& options);

} // namespace flm::sweep
