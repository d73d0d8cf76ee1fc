#pragma once
// Algorithm layer: a fixed communication step on an integer step counter.
//
// Order within one communication point t_k (Gauss-Seidel, the default):
//   1. external inputs (simulate --input-file) are set;
//   2. the transfer sweep runs in system_structure::gauss_seidel_order(): every connected output is read only
//      after all inputs it depends on directly (ModelStructure <Outputs dependencies>) were set at
//      t_k, and every input is set right after its source was read. So an input at t_k sees its
//      source's value at t_k: no delay along direct feedthrough (plant x(t_k) -> controller
//      u_k = -K x(t_k) -> plant, within the same point), and algebraic loops are refused;
//   3. the sample at t_k is recorded (every output_every steps, and at the stop time);
//   4. every instance steps over [t_k, t_k + h] with its inputs held (zero-order hold).
// Under Jacobi (--jacobi), step 2 reads every connected output first and then sets every input,
// so an output that depends directly on an input reflects the input set at t_{k-1}: a one-step
// delay on every direct-feedthrough path, which is what breaks algebraic loops.
//
// Initialisation, in Initialization Mode: parameters/start values are set before
// fmi2EnterInitializationMode; then the sweep of step 2 is repeated until a sweep changes no input
// (at most 10 sweeps), else error(model_error) naming the input that still changes.
//
// Ending early (run() returns or throws between two communication points, never inside a call):
//  * an FMU asks to stop (fmi2DoStep returns fmi2Discard with fmi2Terminated = true, step_result::
//    terminated): the run ends at the start t_k of that step; the samples up to t_k are complete, the
//    observers get finished(), ended_early() names the instance and t_k, and the notice sink is told;
//  * a Real output read for a transfer or for a sample is NaN or +-Inf: nonfinite_error naming
//    `instance.variable` and the time, unless allow_nonfinite (then the notice sink is told once);
//  * a signal asked to stop (interruption::requested()): interrupted_error at the last point reached;
//  * the wall-clock timeout: fmu_error(timeout).
//
// Time: t_k = t0 + k/N when 1/h is (to 1e-9) an integer N, else t0 + k*h; never accumulated.
// A stop time that is not a whole number of steps is reached with one shorter last step when every
// FMU has canHandleVariableCommunicationStepSize, and is refused otherwise (error(bad_scenario)).

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "flm/master/observers.hpp"
#include "flm/master/slave.hpp"
#include "flm/master/system.hpp"

namespace flm::master {

struct experiment {
    double start_time = 0.0;
    double stop_time = 1.0;
    double step_size = 1e-3;
    std::optional<double> tolerance;
    /// Record every `output_interval` (a whole multiple of step_size); nullopt: every step.
    std::optional<double> output_interval;
    bool jacobi = false;
    /// Wall-clock limit; error(timeout) when exceeded.
    std::optional<std::chrono::duration<double>> timeout;
    /// Record and transfer NaN and +-Inf instead of stopping with nonfinite_error.
    bool allow_nonfinite = false;
};

/// An FMU that asked to end the simulation (step_result::terminated), and when.
struct early_end {
    std::string instance;
    double time = 0.0; ///< the communication point the run ended at
};

/// A variable to record and its column header.
struct recorded_variable {
    variable_ref var;
    std::string header;
};

/// The step plan derived from an experiment.
struct step_plan {
    long long full_steps = 0;   ///< steps of size h
    double last_step = 0.0;     ///< a final shorter step, or 0
    long long output_every = 1; ///< record every n steps
    double time_at(long long k) const;
    double start = 0.0;
    double h = 0.0;
    long long rate = 0; ///< N when h == 1/N
};

/// Checks times and steps. Throws error(bad_scenario).
step_plan plan_steps(const experiment& ex, bool all_variable_step, const std::string& fixed_step_fmu);

class fixed_step_algorithm {
public:
    /// `slaves[i]` is the instance sys.instances()[i]. Throws error(algebraic_loop) under
    /// Gauss-Seidel for a direct-feedthrough cycle, error(bad_scenario) for inconsistent times.
    fixed_step_algorithm(const system_structure& sys, std::vector<slave*> slaves, experiment ex);

    void add_observer(observer* o) { observers_.push_back(o); }
    void set_recorded(std::vector<recorded_variable> vars);
    /// Called at every communication point before the transfer sweep (and once before the
    /// initialisation sweeps, with initializing = true).
    void set_external_inputs(std::function<void(double t, bool initializing)> f) { external_ = std::move(f); }
    /// Receives the notices of a run (an FMU asking to stop, the first non-finite value allowed);
    /// default: none.
    void set_notice_sink(std::function<void(const std::string&)> f) { notice_ = std::move(f); }

    /// The transfer operations used at each point (for tests and --trace).
    const std::vector<transfer_op>& order() const noexcept { return order_; }
    const step_plan& plan() const noexcept { return plan_; }
    /// Set when an FMU asked to end the simulation before the stop time.
    const std::optional<early_end>& ended_early() const noexcept { return ended_; }

    /// Runs the experiment. On an error after started() the observers get failed() and the
    /// exception propagates.
    void run();

private:
    /// One transfer sweep at time t; `track_inputs` keeps last_read_ (for the initialisation's
    /// convergence test).
    void transfer(double t, bool track_inputs);
    void record(double t);
    /// Between two communication points: the timeout and a stop request.
    void check_deadline(double t);
    /// How a non-finite value met the master: read from its FMU, or made by a transformation on
    /// its way to be set.
    enum class access : std::uint8_t { get, set };
    /// A non-finite Real `v` of `source` at `t`: throws nonfinite_error, or tells the notice sink once.
    void nonfinite(const variable_ref& source, double v, double t, access how = access::get);

    const system_structure& sys_;
    std::vector<slave*> slaves_;
    experiment ex_;
    step_plan plan_;
    std::vector<transfer_op> order_;
    std::vector<value> last_read_; // per connection: value read from the source
    /// Consecutive transfer ops of one kind on one instance, resolved (see the constructor).
    struct transfer_batch {
        slave* target = nullptr;
        bool is_get = true;
        std::vector<std::size_t> variables;   ///< indices into target's variables
        std::size_t first_slot = 0;           ///< get: reads into read_[first_slot, + variables.size())
        std::vector<std::size_t> slots;       ///< set: the read_ slot of each value
        std::vector<std::size_t> connections; ///< set: the connection of each value
        std::vector<value> values;            ///< set: the gathered values, reused
        /// set: (position in values, transform) of the connections that transform their value
        std::vector<std::pair<std::size_t, const value_transform*>> transforms;
    };
    std::vector<transfer_batch> batches_;     // order_, batched and resolved
    std::vector<value> read_;                 // per connected output: the value read in this sweep
    std::vector<std::size_t> record_indices_; // recorded_'s variable indices, for batched reads
    std::vector<value> sample_;               // the recorded values of one sample, reused
    std::vector<observer*> observers_;
    std::vector<recorded_variable> recorded_;
    std::function<void(double, bool)> external_;
    std::function<void(const std::string&)> notice_;
    std::optional<early_end> ended_;
    bool told_nonfinite_ = false;
    std::chrono::steady_clock::time_point began_;
};

} // namespace flm::master
