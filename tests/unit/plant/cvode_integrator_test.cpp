// cvode_integrator against the exact held-input (zero-order-hold) solution of Eq. (1):
// x_{k+1} = Phi x_k + Gamma [V_m; tau_d]_k, with Phi, Gamma from zoh_discretise.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "flm/design/zoh.hpp"
#include "flm/plant/cvode_integrator.hpp"
#include "flm/plant/state_space.hpp"

namespace {

using flm::plant::cvode_integrator;
using flm::plant::cvode_method;
using flm::plant::integrator_error;
using flm::plant::reinit_policy;
using flm::plant::state_space_model;

state_space_model plant_at(double L) {
    flm::plant::plant_parameters p;
    p.L = L;
    return flm::plant::state_space(p);
}

// The exact sampled solution with both inputs held over each step.
struct exact_plant {
    Eigen::Matrix4d Phi;
    Eigen::Matrix<double, 4, 2> Gamma;
    exact_plant(const state_space_model& m, double h) {
        Eigen::Matrix<double, 4, 2> BE;
        BE << m.B, m.E;
        const auto r = flm::design::zoh_discretise(m.A, BE, h);
        Phi = r.Phi;
        Gamma = r.Gamma;
    }
    [[nodiscard]] Eigen::Vector4d step(const Eigen::Vector4d& x, double V_m, double tau_d) const {
        return Phi * x + Gamma * Eigen::Vector2d(V_m, tau_d);
    }
};

double angle_error(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
    return std::max(std::abs(a(0) - b(0)), std::abs(a(1) - b(1)));
}

std::string sci(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3e", v);
    return buf;
}

// Inputs as a function of the communication point t_k (held over [t_k, t_k + h]).
using input_fn = std::function<std::pair<double, double>(double)>;

double open_loop_error(double L, const Eigen::Vector4d& x0, const input_fn& input, double h, long steps,
                       reinit_policy policy) {
    const auto m = plant_at(L);
    const exact_plant exact(m, h);
    cvode_integrator integ(cvode_integrator::default_rtol, cvode_integrator::default_atol, policy);
    integ.reset(m, 0.0, x0);
    Eigen::Vector4d x = x0;
    Eigen::Vector4d x_ref = x0;
    double worst = 0.0;
    for (long k = 0; k < steps; ++k) {
        const double t = static_cast<double>(k) * h; // integer step counter, never t += h
        const auto [V_m, tau_d] = input(t);
        integ.advance(static_cast<double>(k + 1) * h, V_m, tau_d, x);
        x_ref = exact.step(x_ref, V_m, tau_d);
        worst = std::max(worst, angle_error(x, x_ref));
    }
    return worst;
}

constexpr double open_loop_tolerance = 1e-8; // rad, over 1 s: the FMU's accuracy target

TEST(PlantCvode, OpenLoopMatchesExactHeldInputSolution) {
    const Eigen::Vector4d rest = Eigen::Vector4d::Zero();
    const Eigen::Vector4d deflected(0.1, 0.05, 0.0, 0.0);
    const input_fn zero = [](double) {
        return std::pair{0.0, 0.0};
    };
    const input_fn step = [](double) {
        return std::pair{1.0, 0.0};
    };
    // 3 Hz sine voltage sampled at the communication points, plus a small disturbance torque step.
    const input_fn sine = [](double t) {
        return std::pair{2.0 * std::sin(2.0 * std::numbers::pi * 3.0 * t), t >= 0.5 ? 0.005 : 0.0};
    };
    for (const double L : {0.5, 0.75, 1.0}) {
        SCOPED_TRACE("L = " + std::to_string(L));
        const auto policy = cvode_integrator::default_policy;
        const double e_free = open_loop_error(L, deflected, zero, 1e-3, 1000, policy);
        const double e_step = open_loop_error(L, rest, step, 1e-3, 1000, policy);
        const double e_sine = open_loop_error(L, rest, sine, 1e-3, 1000, policy);
        EXPECT_LE(e_free, open_loop_tolerance);
        EXPECT_LE(e_step, open_loop_tolerance);
        EXPECT_LE(e_sine, open_loop_tolerance);
        // With constant inputs the history stays valid, so on_demand must be exact too.
        const double e_free_od = open_loop_error(L, deflected, zero, 1e-3, 1000, reinit_policy::on_demand);
        const double e_step_od = open_loop_error(L, rest, step, 1e-3, 1000, reinit_policy::on_demand);
        EXPECT_LE(e_free_od, open_loop_tolerance);
        EXPECT_LE(e_step_od, open_loop_tolerance);
        const std::string key = "L" + std::to_string(L).substr(0, 4);
        RecordProperty(key + "_free", sci(e_free));
        RecordProperty(key + "_step", sci(e_step));
        RecordProperty(key + "_sine", sci(e_sine));
        RecordProperty(key + "_free_on_demand", sci(e_free_od));
        RecordProperty(key + "_step_on_demand", sci(e_step_od));
    }
}

TEST(PlantCvode, OpenLoopSineAtFmuStep) {
    const input_fn sine = [](double t) {
        return std::pair{2.0 * std::sin(2.0 * std::numbers::pi * 3.0 * t), 0.0};
    };
    for (const double L : {0.5, 1.0}) {
        SCOPED_TRACE("L = " + std::to_string(L));
        const double e =
            open_loop_error(L, Eigen::Vector4d::Zero(), sine, 1e-4, 10000, cvode_integrator::default_policy);
        EXPECT_LE(e, open_loop_tolerance);
        RecordProperty("L" + std::to_string(L).substr(0, 4) + "_sine_h1e-4", sci(e));
    }
}

// Eq. (7)'s LQR gain, u = N r - K x with N = K(1), full state measured at each communication point.
const Eigen::RowVector4d K_lqr(17.3205, -7.8755, 0.8283, 0.3299);

struct closed_loop_result {
    double worst = 0.0;
    Eigen::Vector4d final_state;
    flm::plant::integrator_stats stats;
};

// Sampled-data closed loop over `steps` steps of h; an optional jump of theta at step `jump_at`.
closed_loop_result closed_loop(double L, reinit_policy policy, double h, long steps, long jump_at = -1,
                               double jump = 0.0, cvode_method method = cvode_integrator::default_method) {
    const auto m = plant_at(L);
    const exact_plant exact(m, h);
    const double r = 1.0;
    const double N = K_lqr(0);
    cvode_integrator integ(cvode_integrator::default_rtol, cvode_integrator::default_atol, policy, method);
    integ.collect_statistics(true);
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    Eigen::Vector4d x_ref = x;
    integ.reset(m, 0.0, x);
    closed_loop_result res;
    for (long k = 0; k < steps; ++k) {
        if (k == jump_at) {
            x(0) += jump;
            x_ref(0) += jump;
            integ.set_state(static_cast<double>(k) * h, x);
        }
        const double u = N * r - K_lqr.dot(x);
        const double u_ref = N * r - K_lqr.dot(x_ref);
        integ.advance(static_cast<double>(k + 1) * h, u, 0.0, x);
        x_ref = exact.step(x_ref, u_ref, 0.0);
        res.worst = std::max(res.worst, angle_error(x, x_ref));
    }
    res.final_state = x;
    res.stats = integ.stats();
    return res;
}

constexpr double closed_loop_tolerance = 1e-6; // rad on theta and alpha over 5 s at h = 0.1 ms

TEST(PlantCvode, ClosedLoopLqrMatchesSampledDataLoopEveryStep) {
    for (const double L : {0.5, 1.0}) {
        SCOPED_TRACE("L = " + std::to_string(L));
        const auto res = closed_loop(L, reinit_policy::every_step, 1e-4, 50000);
        EXPECT_LE(res.worst, closed_loop_tolerance);
        if (L == 0.5) {
            // The loop settles at theta = r (docs/paper-notes.md: the equilibrium x = [r 0 0 0] needs u = 0).
            EXPECT_NEAR(res.final_state(0), 1.0, 1e-3);
        }
        const std::string key = "every_step_L" + std::to_string(L).substr(0, 4);
        RecordProperty(key + "_max_error", sci(res.worst));
        RecordProperty(key + "_cvode_steps", std::to_string(res.stats.num_steps));
        RecordProperty(key + "_rhs_evals", std::to_string(res.stats.num_rhs_evals));
    }
}

// Both of CVODE's methods meet the tolerance; Adams (the default) with fewer steps on this non-stiff plant,
// also on a 30 cm link, whose link mode is the fastest in the sweeps' range (0.3-1.2 m).
TEST(PlantCvode, AdamsAndBdfBothMeetTheClosedLoopTolerance) {
    for (const double L : {0.3, 0.5}) {
        const auto adams =
            closed_loop(L, reinit_policy::every_step, 1e-4, 20000, -1, 0.0, cvode_method::adams);
        const auto bdf = closed_loop(L, reinit_policy::every_step, 1e-4, 20000, -1, 0.0, cvode_method::bdf);
        EXPECT_LE(adams.worst, closed_loop_tolerance) << "L = " << L;
        EXPECT_LE(bdf.worst, closed_loop_tolerance) << "L = " << L;
        EXPECT_LT(adams.stats.num_steps, bdf.stats.num_steps) << "L = " << L;
        EXPECT_EQ(adams.stats.num_jac_evals, 0) << "fixed-point iteration needs no Jacobian";
        const std::string key = "L" + std::to_string(L).substr(0, 4);
        RecordProperty(key + "_adams_max_error", sci(adams.worst));
        RecordProperty(key + "_bdf_max_error", sci(bdf.worst));
        RecordProperty(key + "_adams_steps", std::to_string(adams.stats.num_steps));
        RecordProperty(key + "_bdf_steps", std::to_string(bdf.stats.num_steps));
    }
    EXPECT_EQ(cvode_integrator().method(), cvode_method::adams);
}

TEST(PlantCvode, ClosedLoopOnDemandDecidesTheDefaultPolicy) {
    // Continuing CVODE's history while u changes at every 0.1 ms point. If that does not meet the
    // closed-loop tolerance (or CVODE gives up), every_step must be the default.
    bool on_demand_ok = false;
    std::string outcome;
    try {
        const auto res = closed_loop(0.5, reinit_policy::on_demand, 1e-4, 50000);
        on_demand_ok = res.worst <= closed_loop_tolerance;
        outcome = "max error " + sci(res.worst) + " rad";
    } catch (const integrator_error& e) {
        outcome = std::string("integrator_error: ") + e.what();
    }
    RecordProperty("on_demand_L0.50", outcome);
    if (!on_demand_ok) {
        EXPECT_EQ(cvode_integrator::default_policy, reinit_policy::every_step) << outcome;
    }
}

TEST(PlantCvode, StateJumpContinuesExactly) {
    // The paper's disturbance reading (docs/paper-notes.md): theta jumps by +0.5 rad at t = 2 s.
    const auto res = closed_loop(0.5, reinit_policy::every_step, 1e-4, 30000, 20000, 0.5);
    EXPECT_LE(res.worst, closed_loop_tolerance);
    RecordProperty("every_step_jump_max_error", sci(res.worst));

    // on_demand with a constant input: set_state() must re-initialise, or the history would be wrong.
    const auto m = plant_at(0.75);
    const double h = 1e-3;
    const exact_plant exact(m, h);
    cvode_integrator integ(cvode_integrator::default_rtol, cvode_integrator::default_atol,
                           reinit_policy::on_demand);
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    Eigen::Vector4d x_ref = x;
    integ.reset(m, 0.0, x);
    double worst = 0.0;
    for (long k = 0; k < 1000; ++k) {
        if (k == 500) {
            x(0) += 0.5;
            x_ref(0) += 0.5;
            integ.set_state(0.5, x);
        }
        integ.advance(static_cast<double>(k + 1) * h, 1.0, 0.0, x);
        x_ref = exact.step(x_ref, 1.0, 0.0);
        worst = std::max(worst, angle_error(x, x_ref));
    }
    EXPECT_LE(worst, open_loop_tolerance);
    EXPECT_EQ(integ.stats().num_reinits, 1);
    RecordProperty("on_demand_jump_max_error", sci(worst));
}

TEST(PlantCvode, RequestReinitKeepsAccuracyAndIsCounted) {
    const auto m = plant_at(0.75);
    const double h = 1e-3;
    const exact_plant exact(m, h);
    cvode_integrator integ(cvode_integrator::default_rtol, cvode_integrator::default_atol,
                           reinit_policy::on_demand);
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    Eigen::Vector4d x_ref = x;
    integ.reset(m, 0.0, x);
    for (long k = 0; k < 200; ++k) {
        if (k % 50 == 25) {
            integ.request_reinit();
        }
        integ.advance(static_cast<double>(k + 1) * h, 1.0, 0.0, x);
        x_ref = exact.step(x_ref, 1.0, 0.0);
    }
    EXPECT_LE(angle_error(x, x_ref), open_loop_tolerance);
    EXPECT_EQ(integ.stats().num_reinits, 4);
    EXPECT_DOUBLE_EQ(integ.time(), 0.2);
    EXPECT_EQ(integ.state(), x);
}

TEST(PlantCvode, StatsCountStepsAndReinits) {
    cvode_integrator integ(cvode_integrator::default_rtol, cvode_integrator::default_atol,
                           cvode_integrator::default_policy, cvode_method::bdf);
    EXPECT_EQ(integ.policy(), cvode_integrator::default_policy);
    integ.set_policy(reinit_policy::every_step);
    integ.collect_statistics(true);
    integ.reset(plant_at(0.5), 0.0, Eigen::Vector4d::Zero());
    Eigen::Vector4d x;
    for (long k = 0; k < 10; ++k) {
        integ.advance(static_cast<double>(k + 1) * 1e-3, 1.0, 0.0, x);
    }
    const auto s = integ.stats();
    EXPECT_EQ(s.num_reinits, 9); // the first step starts from reset()'s initialisation
    EXPECT_GE(s.num_steps, 10);
    EXPECT_GT(s.num_rhs_evals, s.num_steps);
    EXPECT_GE(s.num_jac_evals, 10); // the analytic Jacobian is used after every re-initialisation
    EXPECT_GE(s.num_lin_setups, 10);
    EXPECT_EQ(integ.rtol(), cvode_integrator::default_rtol);
    EXPECT_EQ(integ.atol(), cvode_integrator::default_atol);
}

// Without collection no CVODE counter is read (an FMU step queries nothing); the wrapper's own counts
// (right-hand sides, re-initialisations) are kept either way, and collection can start late.
TEST(PlantCvode, StatisticsAreCollectedOnlyWhenAsked) {
    cvode_integrator integ;
    integ.reset(plant_at(0.5), 0.0, Eigen::Vector4d::Zero());
    Eigen::Vector4d x;
    long k = 0;
    for (; k < 10; ++k)
        integ.advance(static_cast<double>(k + 1) * 1e-4, 1.0, 0.0, x);
    auto s = integ.stats();
    EXPECT_EQ(s.num_steps, 0);
    EXPECT_EQ(s.num_reinits, 9);
    EXPECT_GT(s.num_rhs_evals, 10);
    EXPECT_EQ(s.num_jac_evals, 0); // Adams: no Jacobian
    integ.collect_statistics(true);
    for (; k < 20; ++k)
        integ.advance(static_cast<double>(k + 1) * 1e-4, 1.0, 0.0, x);
    s = integ.stats();
    EXPECT_GE(s.num_steps, 10);
    EXPECT_LT(s.num_steps, s.num_rhs_evals);
    integ.collect_statistics(false);
    EXPECT_EQ(integ.stats().num_steps, s.num_steps); // kept after collection stops
    EXPECT_EQ(integ.stats().num_lin_setups, 0);
}

// The defect: the statistics query asked the Adams set-up for linear-solver counters and CVODE
// reported "Linear solver memory is NULL" through the error sink at every step. A successful run
// says nothing now, with collection on or off, with either method, and late in a long run (where a
// too small first step would make CVODE warn that t + h = t).
TEST(PlantCvode, ASuccessfulRunSendsNoSolverMessage) {
    for (const cvode_method method : {cvode_method::adams, cvode_method::bdf}) {
        for (const bool collect : {false, true}) {
            const double t0 = collect ? 1e6 : 0.0;
            std::vector<std::string> messages;
            cvode_integrator integ(cvode_integrator::default_rtol, cvode_integrator::default_atol,
                                   reinit_policy::every_step, method);
            integ.set_error_sink([&](const std::string& m) { messages.push_back(m); });
            integ.collect_statistics(collect);
            integ.reset(plant_at(0.75), t0, Eigen::Vector4d::Zero());
            Eigen::Vector4d x;
            for (long k = 0; k < 100; ++k)
                integ.advance(t0 + static_cast<double>(k + 1) * 1e-4, k % 2 == 0 ? 1.0 : -1.0, 0.0, x);
            (void)integ.stats();
            EXPECT_TRUE(messages.empty()) << (method == cvode_method::adams ? "adams" : "bdf")
                                          << (collect ? " collecting: " : ": ") << messages.front();
        }
    }
}

TEST(PlantCvode, InstancesAreIndependentAndMovable) {
    const double h = 1e-3;
    const auto m_short = plant_at(0.5);
    const auto m_long = plant_at(1.0);
    const exact_plant e_short(m_short, h), e_long(m_long, h);
    cvode_integrator a;
    cvode_integrator b;
    a.reset(m_short, 0.0, Eigen::Vector4d::Zero());
    b.reset(m_long, 0.0, Eigen::Vector4d::Zero());
    Eigen::Vector4d xa, xb, ra = Eigen::Vector4d::Zero(), rb = Eigen::Vector4d::Zero();
    for (long k = 0; k < 100; ++k) { // interleaved, as two FMU instances in one process
        a.advance(static_cast<double>(k + 1) * h, 1.0, 0.0, xa);
        b.advance(static_cast<double>(k + 1) * h, -1.0, 0.0, xb);
        ra = e_short.step(ra, 1.0, 0.0);
        rb = e_long.step(rb, -1.0, 0.0);
    }
    EXPECT_LE(angle_error(xa, ra), open_loop_tolerance);
    EXPECT_LE(angle_error(xb, rb), open_loop_tolerance);

    // Moving keeps CVODE's user data valid (it points at the heap-held state, not the wrapper).
    cvode_integrator moved(std::move(a));
    moved.advance(0.101, 1.0, 0.0, xa);
    ra = exact_plant(m_short, 0.001).step(ra, 1.0, 0.0);
    EXPECT_LE(angle_error(xa, ra), open_loop_tolerance);
    EXPECT_THROW(a.advance(0.2, 0.0, 0.0, xa), std::logic_error); // NOLINT(bugprone-use-after-move)
    EXPECT_TRUE(std::isnan(a.time()));                            // NOLINT(bugprone-use-after-move)
    b = std::move(moved);
    b.advance(0.102, 1.0, 0.0, xa);
    EXPECT_DOUBLE_EQ(b.time(), 0.102);
}

TEST(PlantCvode, InvalidArgumentsThrow) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_THROW(cvode_integrator(0.0, 1e-12), std::invalid_argument);
    EXPECT_THROW(cvode_integrator(1e-10, -1.0), std::invalid_argument);
    EXPECT_THROW(cvode_integrator(nan, 1e-12), std::invalid_argument);
    EXPECT_THROW(cvode_integrator(1e-10, inf), std::invalid_argument);

    cvode_integrator integ;
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    EXPECT_THROW(integ.advance(0.1, 0.0, 0.0, x), std::logic_error); // before reset()
    EXPECT_THROW(integ.set_state(0.0, x), std::logic_error);
    EXPECT_THROW(integ.set_max_steps(0), std::invalid_argument);

    auto m = plant_at(0.5);
    EXPECT_THROW(integ.reset(m, nan, x), std::invalid_argument);
    EXPECT_THROW(integ.reset(m, 0.0, Eigen::Vector4d(0.0, nan, 0.0, 0.0)), std::invalid_argument);
    auto bad = m;
    bad.A(2, 1) = inf;
    EXPECT_THROW(integ.reset(bad, 0.0, x), std::invalid_argument);

    integ.reset(m, 0.0, x);
    EXPECT_THROW(integ.advance(0.1, nan, 0.0, x), std::invalid_argument);
    EXPECT_THROW(integ.advance(0.1, 0.0, inf, x), std::invalid_argument);
    EXPECT_THROW(integ.advance(nan, 0.0, 0.0, x), std::invalid_argument);
    EXPECT_THROW(integ.advance(0.0, 0.0, 0.0, x), std::invalid_argument);  // t_end == t
    EXPECT_THROW(integ.advance(-0.1, 0.0, 0.0, x), std::invalid_argument); // backwards
    EXPECT_THROW(integ.set_state(0.0, Eigen::Vector4d::Constant(inf)), std::invalid_argument);
    try {
        integ.advance(0.1, nan, 0.0, x);
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("V_m"), std::string::npos) << e.what();
    }
    // Nothing changed: the integrator still works from t = 0.
    EXPECT_EQ(integ.time(), 0.0);
    EXPECT_NO_THROW(integ.advance(0.1, 1.0, 0.0, x));
}

TEST(PlantCvode, TooMuchWorkBecomesIntegratorErrorAndReachesTheSink) {
    cvode_integrator integ;
    std::vector<std::string> messages;
    integ.set_error_sink([&](const std::string& s) { messages.push_back(s); });
    integ.reset(plant_at(0.5), 0.0, Eigen::Vector4d::Zero());
    integ.set_max_steps(2);
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    testing::internal::CaptureStderr();
    testing::internal::CaptureStdout();
    try {
        integ.advance(1.0, 1.0, 0.0, x);
        ADD_FAILURE() << "expected integrator_error";
    } catch (const integrator_error& e) {
        EXPECT_EQ(e.flag_name(), "CV_TOO_MUCH_WORK");
        EXPECT_LT(e.flag(), 0);
        const std::string what = e.what();
        EXPECT_NE(what.find("CV_TOO_MUCH_WORK"), std::string::npos) << what;
        EXPECT_NE(what.find("mxstep"), std::string::npos) << what; // CVODE's own message
    }
    EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
    EXPECT_EQ(testing::internal::GetCapturedStderr(), ""); // CVODE never prints (STYLE 6.3)
    ASSERT_FALSE(messages.empty());
    EXPECT_NE(messages.back().find("mxstep"), std::string::npos) << messages.back();
    // The failed step left the last good point; with a sane budget the next call recovers.
    EXPECT_EQ(integ.time(), 0.0);
    integ.set_max_steps(100000);
    EXPECT_NO_THROW(integ.advance(1e-3, 1.0, 0.0, x));
    EXPECT_DOUBLE_EQ(integ.time(), 1e-3);
}

TEST(PlantCvode, FailingRightHandSideBecomesIntegratorError) {
    // A finite state whose derivative overflows: the RHS callback throws internally, stores the
    // message and returns -1; advance() reports CVODE's flag plus that message.
    cvode_integrator integ;
    std::vector<std::string> messages;
    integ.set_error_sink([&](const std::string& s) { messages.push_back(s); });
    integ.reset(plant_at(0.5), 0.0, Eigen::Vector4d::Zero());
    integ.set_state(0.0, Eigen::Vector4d(0.0, 1e307, 0.0, 0.0));
    Eigen::Vector4d x;
    testing::internal::CaptureStderr();
    try {
        integ.advance(1e-3, 0.0, 0.0, x);
        ADD_FAILURE() << "expected integrator_error";
    } catch (const integrator_error& e) {
        EXPECT_TRUE(e.flag_name() == "CV_RHSFUNC_FAIL" || e.flag_name() == "CV_FIRST_RHSFUNC_ERR")
            << e.flag_name();
        EXPECT_NE(std::string(e.what()).find("non-finite derivative"), std::string::npos) << e.what();
    }
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    EXPECT_FALSE(messages.empty());
    // A throwing sink is contained too.
    integ.set_error_sink([](const std::string&) { throw std::runtime_error("sink failed"); });
    EXPECT_THROW(integ.advance(1e-3, 0.0, 0.0, x), integrator_error);
    // Recovery after a state reset.
    integ.set_state(0.0, Eigen::Vector4d::Zero());
    EXPECT_NO_THROW(integ.advance(1e-3, 1.0, 0.0, x));
}

} // namespace
