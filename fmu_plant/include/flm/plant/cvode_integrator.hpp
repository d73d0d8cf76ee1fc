#pragma once
// CVODE (SUNDIALS 6.4) integration of the plant's linear ODE, paper Eq. (1):
// x' = A x + B V_m + E tau_d, x = [theta, alpha, theta_dot, alpha_dot], with the inputs held
// constant over each communication step (the FMU's zero-order hold). Adams-Moulton with fixed-point
// iteration by default (the plant is not stiff); BDF with Newton iteration, a dense linear solver and the
// analytic Jacobian (= A) on request. Every SUNDIALS object is owned by the instance: no globals.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "flm/plant/state_space.hpp"

namespace flm::plant {

/// A CVODE call failed (including a failing right-hand side). what() names CVODE's flag and message.
class integrator_error : public std::runtime_error {
public:
    integrator_error(int flag, std::string flag_name, const std::string& message);
    /// CVODE's return flag (negative), e.g. CV_TOO_MUCH_WORK.
    [[nodiscard]] int flag() const noexcept { return flag_; }
    /// CVodeGetReturnFlagName(flag), e.g. "CV_TOO_MUCH_WORK".
    [[nodiscard]] const std::string& flag_name() const noexcept { return flag_name_; }

private:
    int flag_;
    std::string flag_name_;
};

/// When CVODE's multistep history is discarded.
enum class reinit_policy {
    every_step, ///< CVodeReInit at every advance(): each step starts from the held-input ODE afresh
    on_demand,  ///< continue the history across input changes; re-initialise only when asked. Sound only
                ///< while the inputs stay constant (or change negligibly) between re-initialisations
};

/// CVODE's linear multistep method and its nonlinear solver.
enum class cvode_method {
    adams, ///< Adams-Moulton, fixed-point iteration: for non-stiff problems (CVODE guide), like this plant
    bdf,   ///< BDF, Newton iteration with the dense linear solver and the analytic Jacobian: for stiff ones
};

/// Work counters, cumulative since construction. The wrapper counts the right-hand-side and Jacobian
/// evaluations (in its callbacks) and the re-initialisations itself, always. The other four are CVODE's
/// and are gathered only while collect_statistics(true) is on (from then on): CVodeReInit resets them,
/// so collecting means querying them at each re-initialisation, which an FMU step should not pay for.
struct integrator_stats {
    long num_steps = 0;             ///< CVodeGetNumSteps (collected)
    long num_rhs_evals = 0;         ///< right-hand-side evaluations (counted by the wrapper)
    long num_jac_evals = 0;         ///< analytic Jacobian evaluations, BDF only (counted by the wrapper)
    long num_lin_setups = 0;        ///< CVodeGetNumLinSolvSetups, BDF only (collected)
    long num_err_test_fails = 0;    ///< CVodeGetNumErrTestFails (collected)
    long num_nonlin_conv_fails = 0; ///< CVodeGetNumNonlinSolvConvFails (collected)
    long num_reinits = 0;           ///< CVodeReInit calls made by this wrapper
};

/// RAII wrapper over SUNContext, N_Vector, SUNMatrix, SUNLinearSolver and cvode_mem. Movable, not copyable;
/// a moved-from integrator throws std::logic_error from every member except time() and the destructor.
class cvode_integrator {
public:
    /// Defaults chosen for the plant's accuracy bound, 1e-9 relative to the state's scale at the ends of
    /// every admitted range (tests/unit/plant/plant_accuracy_test.cpp; the error grows in proportion to
    /// rtol: worst 1.8e-10 at 1e-12, 1.8e-9 at 1e-11, which misses the bound). atol keeps rtol's accuracy
    /// down to a state of 0.01 (rad, rad/s) and is 1e-14 absolute below.
    static constexpr double default_rtol = 1e-12;
    static constexpr double default_atol = 1e-14;
    /// every_step: continuing the BDF history across a jump in the held input (on_demand) makes CVODE's
    /// error test fail repeatedly at these tolerances (CV_ERR_FAILURE, h -> 1e-11); CVODE's guide advises
    /// re-initialising at discontinuities of the right-hand side.
    static constexpr reinit_policy default_policy = reinit_policy::every_step;
    /// adams: the plant's eigenvalues are at most a few hundred 1/s in magnitude, so fixed-point iteration
    /// converges at the step sizes the tolerances impose. Measured on the LQR loop at h = 0.1 ms: 3.6 CVODE
    /// steps per communication step instead of BDF's 5.6, no linear algebra, about 0.6x BDF's time, and
    /// 3x smaller error (1.3e-9 vs 4.2e-9 rad over 5 s). tests/unit/plant/bench_cvode.cpp compares them.
    static constexpr cvode_method default_method = cvode_method::adams;
    /// Internal steps allowed per advance(): CVODE's own default, 500, is too few for a 10 ms step at the
    /// stiffest corner of the plant's admitted ranges (about 1000 there); beyond this CV_TOO_MUCH_WORK.
    static constexpr long default_max_steps = 5000;

    /// @throws std::invalid_argument unless rtol and atol are finite and positive;
    ///         integrator_error if SUNDIALS cannot allocate its objects.
    explicit cvode_integrator(double rtol = default_rtol, double atol = default_atol,
                              reinit_policy policy = default_policy, cvode_method method = default_method);
    ~cvode_integrator();
    cvode_integrator(cvode_integrator&&) noexcept;
    cvode_integrator& operator=(cvode_integrator&&) noexcept;
    cvode_integrator(const cvode_integrator&) = delete;
    cvode_integrator& operator=(const cvode_integrator&) = delete;

    /// Receives every CVODE error and warning text (CVodeSetErrHandlerFn); CVODE itself never prints.
    /// An exception thrown by the sink is swallowed. An empty function drops the messages.
    void set_error_sink(std::function<void(const std::string&)> sink);

    void set_policy(reinit_policy policy);
    [[nodiscard]] reinit_policy policy() const;

    /// CVodeSetMaxNumSteps: internal steps allowed per advance() (default_max_steps).
    /// @throws std::invalid_argument unless mxstep > 0.
    void set_max_steps(long mxstep);

    /// Full (re)initialisation with a new model, time and state (CVodeInit, then CVodeReInit).
    /// @throws std::invalid_argument on non-finite model entries, t0 or x0; integrator_error from CVODE.
    void reset(const state_space_model& m, double t0, const Eigen::Vector4d& x0);

    /// Integrates from time() to exactly t_end with V_m and tau_d held constant (CV_NORMAL, stop time
    /// re-armed at t_end so CVODE never steps past the communication point), and writes x(t_end) to x.
    /// On failure time() and state() keep the last good values and the next call re-initialises.
    /// @throws std::logic_error before reset(); std::invalid_argument unless t_end > time() and the
    ///         inputs are finite; integrator_error if CVODE fails (its flag name and message in what()).
    void advance(double t_end, double V_m, double tau_d, Eigen::Vector4d& x);

    /// A state jump (e.g. the hub pushed, an FMU state restored): sets (t, x) and re-initialises now.
    /// @throws std::logic_error before reset(); std::invalid_argument on non-finite t or x.
    void set_state(double t, const Eigen::Vector4d& x);

    /// Discard CVODE's history at the next advance() (the caller knows it is invalid).
    void request_reinit();

    /// Current time; NaN before reset() or when moved from.
    [[nodiscard]] double time() const noexcept;
    [[nodiscard]] const Eigen::Vector4d& state() const;
    [[nodiscard]] integrator_stats stats() const;
    /// Starts (or stops) gathering CVODE's own counters (see integrator_stats); off by default.
    void collect_statistics(bool on);
    [[nodiscard]] double rtol() const;
    [[nodiscard]] double atol() const;
    [[nodiscard]] cvode_method method() const;

private:
    struct impl;
    // Behind a pointer so that CVODE's user_data stays valid when the wrapper moves.
    std::unique_ptr<impl> impl_;
};

} // namespace flm::plant
