#include "flm/plant/cvode_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <type_traits>
#include <utility>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace flm::plant {
namespace {

constexpr sunindextype n_states = 4;

// Owning handles, declared so that members destroy in the reverse order of creation
// (cvode_mem before the solver, matrix and vector, the SUNContext last).
struct context_deleter {
    void operator()(SUNContext c) const noexcept { SUNContext_Free(&c); }
};
struct vector_deleter {
    void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct matrix_deleter {
    void operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
};
struct linsol_deleter {
    void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
struct cvode_deleter {
    void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};
struct nonlinsol_deleter {
    void operator()(SUNNonlinearSolver s) const noexcept { SUNNonlinSolFree(s); }
};
using context_ptr = std::unique_ptr<std::remove_pointer_t<SUNContext>, context_deleter>;
using vector_ptr = std::unique_ptr<std::remove_pointer_t<N_Vector>, vector_deleter>;
using matrix_ptr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, matrix_deleter>;
using linsol_ptr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, linsol_deleter>;
using cvode_ptr = std::unique_ptr<void, cvode_deleter>;
using nonlinsol_ptr = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, nonlinsol_deleter>;

// CVodeGetReturnFlagName returns a malloc'ed string the caller frees (SUNDIALS 6.4 CVODE guide).
std::string name_of(char* raw, long flag) {
    if (raw == nullptr) {
        return "flag " + std::to_string(flag);
    }
    std::string name(raw);
    std::free(raw);
    return name;
}
std::string flag_name(long flag) {
    return name_of(CVodeGetReturnFlagName(flag), flag);
}
std::string ls_flag_name(long flag) {
    return name_of(CVodeGetLinReturnFlagName(flag), flag);
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

void require_finite(double v, const char* what) {
    if (!std::isfinite(v)) {
        throw std::invalid_argument(std::string("cvode_integrator: ") + what + " must be finite, got " +
                                    number(v));
    }
}

} // namespace

integrator_error::integrator_error(int flag, std::string flag_name, const std::string& message)
    : std::runtime_error(message), flag_(flag), flag_name_(std::move(flag_name)) {}

struct cvode_integrator::impl {
    // Read by the callbacks: the held-input ODE of Eq. (1).
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    Eigen::Vector4d B = Eigen::Vector4d::Zero();
    Eigen::Vector4d E = Eigen::Vector4d::Zero();
    double V_m = 0.0;
    double tau_d = 0.0;
    std::string callback_error; ///< set by a failing RHS/Jacobian (which returns -1)
    std::string cvode_message;  ///< last error text CVODE passed to the handler
    std::function<void(const std::string&)> sink;

    double rtol;
    double atol;
    reinit_policy policy;
    cvode_method method;
    long max_steps = default_max_steps;

    double t = std::numeric_limits<double>::quiet_NaN();
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    bool has_model = false;
    bool cvode_initialised = false; ///< CVodeInit done; later (re)starts use CVodeReInit
    bool fresh = false;             ///< CVODE was (re)initialised at (t, x) and has not stepped since
    bool needs_reinit = false;
    bool collect = false;  ///< fold CVODE's counters into base at each re-initialisation
    integrator_stats base; ///< CVODE's counters of the runs before the last CVodeReInit (when collecting)
    long rhs_evals = 0;    ///< counted by the callbacks and the wrapper themselves, always
    long jac_evals = 0;
    long reinits = 0;

    context_ptr ctx;
    vector_ptr y;
    matrix_ptr J;
    linsol_ptr LS;     ///< bdf only
    nonlinsol_ptr NLS; ///< adams only (fixed point); bdf uses CVODE's default Newton solver
    cvode_ptr mem;

    impl(double rt, double at, reinit_policy p, cvode_method me)
        : rtol(rt), atol(at), policy(p), method(me) {}

    void check(int flag, const char* fn) const {
        if (flag < 0) {
            throw integrator_error(flag, flag_name(flag),
                                   std::string("cvode_integrator: ") + fn + " failed (" + flag_name(flag) +
                                       ")" + detail());
        }
    }
    void check_ls(int flag, const char* fn) const {
        if (flag < 0) {
            throw integrator_error(flag, ls_flag_name(flag),
                                   std::string("cvode_integrator: ") + fn + " failed (" + ls_flag_name(flag) +
                                       ")" + detail());
        }
    }
    [[nodiscard]] std::string detail() const {
        std::string s;
        if (!cvode_message.empty()) {
            s += ": " + cvode_message;
        }
        if (!callback_error.empty()) {
            s += "; right-hand side: " + callback_error;
        }
        return s;
    }

    // CVODE's own counters of the current run (CVodeReInit resets them), only those of the method in
    // use: CVodeGetNumJacEvals belongs to the linear solver, which the Adams set-up does not have.
    [[nodiscard]] integrator_stats current() const {
        integrator_stats s;
        if (!cvode_initialised) {
            return s;
        }
        void* m = mem.get();
        CVodeGetNumSteps(m, &s.num_steps);
        CVodeGetNumErrTestFails(m, &s.num_err_test_fails);
        CVodeGetNumNonlinSolvConvFails(m, &s.num_nonlin_conv_fails);
        if (method == cvode_method::bdf) {
            CVodeGetNumLinSolvSetups(m, &s.num_lin_setups);
        }
        return s;
    }

    // Folds the current run into base before CVodeReInit resets it; nothing unless collecting.
    void fold_current() {
        if (!collect) {
            return;
        }
        const integrator_stats c = current();
        base.num_steps += c.num_steps;
        base.num_lin_setups += c.num_lin_setups;
        base.num_err_test_fails += c.num_err_test_fails;
        base.num_nonlin_conv_fails += c.num_nonlin_conv_fails;
    }

    [[nodiscard]] integrator_stats total() const {
        integrator_stats c = collect ? current() : integrator_stats{};
        c.num_steps += base.num_steps;
        c.num_lin_setups += base.num_lin_setups;
        c.num_err_test_fails += base.num_err_test_fails;
        c.num_nonlin_conv_fails += base.num_nonlin_conv_fails;
        c.num_rhs_evals = rhs_evals;
        c.num_jac_evals = jac_evals;
        c.num_reinits = reinits;
        return c;
    }

    // CVODE's initial-step rule (a first-order step whose local error h^2/2 |x''| is half the
    // tolerance: h0 = 0.5 sqrt(2 / |x''|_wrms), Hindmarsh et al., CVODE's cvHin) with the exact second
    // derivative of the linear ODE, x'' = A (A x + B V_m + E tau_d), instead of cvHin's finite-difference
    // estimate: saves its right-hand-side evaluations at every restart. At most the whole step, at
    // least cvHin's lower bound, 100 unit round-offs of the time (so that t + h0 > t).
    [[nodiscard]] double first_step(double t_end) const {
        const Eigen::Vector4d xdd = A * (A * x + B * V_m + E * tau_d);
        const Eigen::Vector4d w = (rtol * x.cwiseAbs().array() + atol).inverse().matrix();
        const double norm = std::sqrt(xdd.cwiseProduct(w).squaredNorm() / 4.0);
        const double span = t_end - t;
        if (!(norm * span * span > 2.0))
            return span;
        const double lowest =
            100.0 * std::numeric_limits<double>::epsilon() * std::max(std::fabs(t), std::fabs(t_end));
        return std::min(span, std::max(0.5 * std::sqrt(2.0 / norm), lowest));
    }

    void load_state() noexcept { Eigen::Map<Eigen::Vector4d>(N_VGetArrayPointer(y.get())) = x; }

    // (Re)starts CVODE at (t, x): CVodeInit the first time, CVodeReInit after (which keeps the
    // tolerances, linear solver and Jacobian, SUNDIALS 6.4 CVODE guide Sec. 4.5.11).
    void restart();

    // C callbacks (members so that they may see this private type).
    static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept;
    static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user_data, N_Vector tmp1,
                        N_Vector tmp2, N_Vector tmp3) noexcept;
    static void error_handler(int error_code, const char* module, const char* function, char* msg,
                              void* eh_data) noexcept;
};

namespace {

// Stores a callback failure without letting bad_alloc escape a noexcept C callback.
void record(std::string& slot, const char* message) noexcept {
    try {
        slot = message;
    } catch (...) {
    }
}

// C callbacks are boundaries (STYLE 6.3): noexcept, catch everything, store the message, return -1
// (unrecoverable, so CVode returns CV_RHSFUNC_FAIL / CV_FIRST_RHSFUNC_ERR instead of retrying).
} // namespace

int cvode_integrator::impl::rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
    auto* self = static_cast<impl*>(user_data);
    ++self->rhs_evals;
    try {
        const Eigen::Map<const Eigen::Vector4d> x(N_VGetArrayPointer(y));
        Eigen::Map<Eigen::Vector4d> dx(N_VGetArrayPointer(ydot));
        dx.noalias() = self->A * x + self->B * self->V_m + self->E * self->tau_d; // Eq. (1)
        if (!dx.allFinite()) {
            throw std::domain_error("non-finite derivative at t = " + number(t) + " (state overflow?)");
        }
        return 0;
    } catch (const std::exception& e) {
        record(self->callback_error, e.what());
    } catch (...) {
        record(self->callback_error, "unknown exception");
    }
    return -1;
}

// Analytic Jacobian df/dx = A (SUNDIALS dense matrices are contiguous, column-major).
int cvode_integrator::impl::jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix J, void* user_data, N_Vector,
                                     N_Vector, N_Vector) noexcept {
    auto* self = static_cast<impl*>(user_data);
    ++self->jac_evals;
    try {
        Eigen::Map<Eigen::Matrix4d>(SUNDenseMatrix_Data(J)) = self->A;
        return 0;
    } catch (...) {
        record(self->callback_error, "Jacobian evaluation failed");
    }
    return -1;
}

// CVodeSetErrHandlerFn: CVODE's errors and warnings go to the owner's sink, never to stderr.
void cvode_integrator::impl::error_handler(int error_code, const char* module, const char* function,
                                           char* msg, void* eh_data) noexcept {
    auto* self = static_cast<impl*>(eh_data);
    try {
        std::string text = std::string(error_code == CV_WARNING ? "CVODE warning" : "CVODE error") + " in " +
                           (module != nullptr ? module : "?") + "/" + (function != nullptr ? function : "?");
        if (error_code != CV_WARNING) {
            text += " (" + flag_name(error_code) + ")";
        }
        text += ": ";
        text += msg != nullptr ? msg : "";
        if (error_code < 0) {
            self->cvode_message = text;
        }
        if (self->sink) {
            self->sink(text);
        }
    } catch (...) {
        // A failing sink or allocation must not unwind through CVODE.
    }
}

void cvode_integrator::impl::restart() {
    load_state();
    if (!cvode_initialised) {
        void* m = mem.get();
        check(CVodeInit(m, rhs, t, y.get()), "CVodeInit");
        check(CVodeSetUserData(m, this), "CVodeSetUserData");
        check(CVodeSStolerances(m, rtol, atol), "CVodeSStolerances");
        if (method == cvode_method::bdf) {
            check_ls(CVodeSetLinearSolver(m, LS.get(), J.get()), "CVodeSetLinearSolver");
            check_ls(CVodeSetJacFn(m, jacobian), "CVodeSetJacFn");
        } else {
            check(CVodeSetNonlinearSolver(m, NLS.get()), "CVodeSetNonlinearSolver");
        }
        check(CVodeSetMaxNumSteps(m, max_steps), "CVodeSetMaxNumSteps");
        cvode_initialised = true;
    } else {
        fold_current();
        check(CVodeReInit(mem.get(), t, y.get()), "CVodeReInit");
        ++reinits;
    }
    fresh = true;
    needs_reinit = false;
}

cvode_integrator::cvode_integrator(double rtol, double atol, reinit_policy policy, cvode_method method) {
    if (!std::isfinite(rtol) || rtol <= 0.0) {
        throw std::invalid_argument("cvode_integrator: rtol must be finite and positive, got " +
                                    number(rtol));
    }
    if (!std::isfinite(atol) || atol <= 0.0) {
        throw std::invalid_argument("cvode_integrator: atol must be finite and positive, got " +
                                    number(atol));
    }
    auto p = std::make_unique<impl>(rtol, atol, policy, method);
    SUNContext c = nullptr;
    if (SUNContext_Create(nullptr, &c) != 0 || c == nullptr) {
        throw integrator_error(-1, "SUNContext_Create", "cvode_integrator: SUNContext_Create failed");
    }
    p->ctx.reset(c);
    p->y.reset(N_VNew_Serial(n_states, c));
    bool solver_ok = false;
    if (p->y && method == cvode_method::bdf) {
        p->J.reset(SUNDenseMatrix(n_states, n_states, c));
        if (p->J)
            p->LS.reset(SUNLinSol_Dense(p->y.get(), p->J.get(), c));
        solver_ok = p->LS != nullptr;
    } else if (p->y) {
        p->NLS.reset(SUNNonlinSol_FixedPoint(p->y.get(), 0, c));
        solver_ok = p->NLS != nullptr;
    }
    if (solver_ok) {
        p->mem.reset(CVodeCreate(method == cvode_method::bdf ? CV_BDF : CV_ADAMS, c));
    }
    if (!p->mem) {
        throw integrator_error(CV_MEM_FAIL, flag_name(CV_MEM_FAIL),
                               "cvode_integrator: could not allocate the SUNDIALS objects");
    }
    // Installed before CVodeInit so that even its messages reach the sink.
    p->check(CVodeSetErrHandlerFn(p->mem.get(), impl::error_handler, p.get()), "CVodeSetErrHandlerFn");
    impl_ = std::move(p);
}

cvode_integrator::~cvode_integrator() = default;
cvode_integrator::cvode_integrator(cvode_integrator&&) noexcept = default;
cvode_integrator& cvode_integrator::operator=(cvode_integrator&&) noexcept = default;

namespace {
template <class P> P& live(const std::unique_ptr<P>& p) {
    if (!p) {
        throw std::logic_error("cvode_integrator: used after being moved from");
    }
    return *p;
}
} // namespace

void cvode_integrator::set_error_sink(std::function<void(const std::string&)> sink) {
    live(impl_).sink = std::move(sink);
}

void cvode_integrator::set_policy(reinit_policy policy) {
    live(impl_).policy = policy;
}
reinit_policy cvode_integrator::policy() const {
    return live(impl_).policy;
}

void cvode_integrator::set_max_steps(long mxstep) {
    impl& s = live(impl_);
    if (mxstep <= 0) {
        throw std::invalid_argument("cvode_integrator: max steps must be positive, got " +
                                    std::to_string(mxstep));
    }
    s.max_steps = mxstep;
    if (s.cvode_initialised) {
        s.check(CVodeSetMaxNumSteps(s.mem.get(), mxstep), "CVodeSetMaxNumSteps");
    }
}

void cvode_integrator::reset(const state_space_model& m, double t0, const Eigen::Vector4d& x0) {
    impl& s = live(impl_);
    if (!m.A.allFinite() || !m.B.allFinite() || !m.E.allFinite()) {
        throw std::invalid_argument("cvode_integrator: reset: model matrices A, B, E must be finite");
    }
    require_finite(t0, "reset: t0");
    if (!x0.allFinite()) {
        throw std::invalid_argument("cvode_integrator: reset: x0 must be finite");
    }
    s.A = m.A;
    s.B = m.B;
    s.E = m.E;
    s.V_m = 0.0;
    s.tau_d = 0.0;
    s.t = t0;
    s.x = x0;
    s.has_model = false; // until CVODE accepts it
    s.cvode_message.clear();
    s.callback_error.clear();
    s.restart();
    s.has_model = true;
}

void cvode_integrator::advance(double t_end, double V_m, double tau_d, Eigen::Vector4d& x) {
    impl& s = live(impl_);
    if (!s.has_model) {
        throw std::logic_error("cvode_integrator: advance() before reset()");
    }
    require_finite(t_end, "advance: t_end");
    require_finite(V_m, "advance: V_m");
    require_finite(tau_d, "advance: tau_d");
    if (!(t_end > s.t)) {
        throw std::invalid_argument("cvode_integrator: advance: t_end = " + number(t_end) +
                                    " must be greater than the current time " + number(s.t));
    }
    s.cvode_message.clear();
    s.callback_error.clear();
    if (!s.fresh && (s.policy == reinit_policy::every_step || s.needs_reinit)) {
        s.restart();
    }
    s.V_m = V_m;
    s.tau_d = tau_d;
    void* m = s.mem.get();
    if (s.fresh) {
        s.check(CVodeSetInitStep(m, s.first_step(t_end)), "CVodeSetInitStep");
    }
    // Re-armed every call: the inputs change at t_end, so CVODE must not step past it (CVODE guide,
    // CVodeSetStopTime; the return is then interpolated exactly at tstop).
    s.check(CVodeSetStopTime(m, t_end), "CVodeSetStopTime");
    sunrealtype t_reached = s.t;
    const int flag = CVode(m, t_end, s.y.get(), &t_reached, CV_NORMAL);
    s.fresh = false;
    if (flag < 0) {
        s.needs_reinit = true; // CVODE's history is unusable; (t, x) still hold the last good point
        throw integrator_error(flag, flag_name(flag),
                               "cvode_integrator: CVode failed integrating from t = " + number(s.t) + " to " +
                                   number(t_end) + " (" + flag_name(flag) + ")" + s.detail());
    }
    s.x = Eigen::Map<const Eigen::Vector4d>(N_VGetArrayPointer(s.y.get()));
    s.t = t_end; // the master's grid, not CVODE's t_reached (equal at a stop-time return)
    x = s.x;
}

void cvode_integrator::set_state(double t, const Eigen::Vector4d& x) {
    impl& s = live(impl_);
    if (!s.has_model) {
        throw std::logic_error("cvode_integrator: set_state() before reset()");
    }
    require_finite(t, "set_state: t");
    if (!x.allFinite()) {
        throw std::invalid_argument("cvode_integrator: set_state: x must be finite");
    }
    s.t = t;
    s.x = x;
    s.cvode_message.clear();
    s.callback_error.clear();
    s.restart();
}

void cvode_integrator::request_reinit() {
    live(impl_).needs_reinit = true;
}

double cvode_integrator::time() const noexcept {
    return impl_ ? impl_->t : std::numeric_limits<double>::quiet_NaN();
}
const Eigen::Vector4d& cvode_integrator::state() const {
    return live(impl_).x;
}
integrator_stats cvode_integrator::stats() const {
    return live(impl_).total();
}
void cvode_integrator::collect_statistics(bool on) {
    impl& s = live(impl_);
    if (on && !s.collect && s.cvode_initialised) {
        // Counting starts now: what CVODE counted earlier in the current run is left out.
        const integrator_stats c = s.current();
        s.base.num_steps -= c.num_steps;
        s.base.num_lin_setups -= c.num_lin_setups;
        s.base.num_err_test_fails -= c.num_err_test_fails;
        s.base.num_nonlin_conv_fails -= c.num_nonlin_conv_fails;
    } else if (!on && s.collect) {
        s.fold_current(); // keeps what was counted
    }
    s.collect = on;
}
double cvode_integrator::rtol() const {
    return live(impl_).rtol;
}
double cvode_integrator::atol() const {
    return live(impl_).atol;
}
cvode_method cvode_integrator::method() const {
    return live(impl_).method;
}

} // namespace flm::plant
