#pragma once
// What one sweep runs, resolved and checked against its system before any run (every problem of the
// command line is error(usage), exit 2): the varied variables exist, are settable and take every value
// of the grid (Integers only whole values; samples only Reals); the signals r, theta, alpha, V_m name
// Real variables, each role once; the disturbance variables are numbers; the nominal run exists.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flm/master/fixed_step_algorithm.hpp"
#include "flm/master/slave.hpp"
#include "flm/master/system.hpp"
#include "flm/study/scenario.hpp"
#include "flm/sweep/manifest.hpp"
#include "flm/sweep/sweep_definition.hpp"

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
/// error(usage) for an unknown role, a role given twice, a missing '=', or a name without an instance.
[[nodiscard]] signal_names parse_signals(std::string_view text);

/// The default |signal| beyond which a run has diverged (--divergence-bound), in the signal's unit.
inline constexpr double default_divergence_bound = 1e6;

/// A sweep ready to run.
struct sweep_plan {
    study::prepared_system system; ///< the file's parameters and --set values
    sweep_definition definition;
    shard holder{};
    std::size_t runs = 0;
    std::vector<master::variable_id> targets;                       ///< one per value column
    std::array<master::variable_ref, 4> signals{};                  ///< r, theta, alpha, V_m
    std::optional<std::array<master::variable_ref, 2>> disturbance; ///< angle and time, read back
    master::experiment experiment;
    master::slave_options slave;
    std::optional<std::size_t> nominal;
    double divergence_bound = default_divergence_bound;
    bool save_series = false;
    manifest definition_manifest; ///< written to DIR/sweep.manifest
};

/// The typed value of `x` for variable `id` (Real, or Integer when x is whole). Throws error(usage) for
/// other types or a fractional Integer.
[[nodiscard]] master::value typed_value(const master::system_structure& sys, const master::variable_id& id,
                                        double x);

/// Resolves `name` in `sys`; an unknown name is error(usage) "option: ...".
[[nodiscard]] master::variable_ref resolve_option(const master::system_structure& sys,
                                                  const std::string& name, const std::string& option);

/// Every target of the definition resolved, settable, of a type that takes numbers (samples: Real only),
/// and for an Integer every grid value whole. Throws error(usage) naming the --vary.
[[nodiscard]] std::vector<master::variable_id> check_varied(const master::system_structure& sys,
                                                            const sweep_definition& def);

/// The four signals resolved, each a Real variable. Throws error(usage) naming the role.
[[nodiscard]] std::array<master::variable_ref, 4> resolve_signals(const master::system_structure& sys,
                                                                  const signal_names& names);

/// --disturbance: "none", "ANGLE,TIME", or absent (the paper's plant.disturbance_angle and
/// plant.disturbance_time when the system has both). Both must be Real or Integer variables. Throws
/// error(usage).
[[nodiscard]] std::optional<std::array<master::variable_ref, 2>>
resolve_disturbance(const master::system_structure& sys, const std::optional<std::string>& text);

/// --nominal INDEX, or inst.var=value[,inst.var=value]: the one run whose columns have these values (to 1e-9
/// relative). Grids are solved axis by axis; samples are searched. Throws error(usage).
[[nodiscard]] std::size_t resolve_nominal(const std::string& text, const sweep_definition& def,
                                          std::size_t runs);

} // namespace flm::sweep
