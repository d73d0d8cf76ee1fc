// flm_plant through its FMI interface against the exact solution of the held-input plant
// (zero-order hold via the matrix exponential), paper Eq. 1-3 and Sec. 7.2, with each of its solvers:
// "cvode" within the bounds, "exact_hold" to round-off (1e-12 rad).

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "flm/design/zoh.hpp"
#include "flm/plant/state_space.hpp"
#include "fmu_session.hpp"

namespace flm::protocol {
namespace {

using Eigen::Vector4d;

// Eq. 7's gain: the paper's printed LQR, used here only as a test input.
const Eigen::RowVector4d K_eq7(17.3205, -7.8755, 0.8283, 0.3299);

struct exact_plant {
    Eigen::Matrix4d Phi;
    Vector4d Gamma_V, Gamma_tau;
    exact_plant(double L, double h) {
        plant::plant_parameters p;
        p.L = L;
        const auto ss = plant::state_space(p);
        Eigen::Matrix<double, 4, 2> BE;
        BE << ss.B, ss.E;
        const auto z = design::zoh_discretise(ss.A, BE, h);
        Phi = z.Phi;
        Gamma_V = z.Gamma.col(0);
        Gamma_tau = z.Gamma.col(1);
    }
    [[nodiscard]] Vector4d step(const Vector4d& x, double V, double tau = 0.0) const {
        return Phi * x + Gamma_V * V + Gamma_tau * tau;
    }
};

Vector4d read_state(fmu_session& s) {
    return {s.get("theta"), s.get("alpha"), s.get("theta_dot"), s.get("alpha_dot")};
}

double angle_error(const Vector4d& a, const Vector4d& b) {
    return std::max(std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1]));
}

const std::string solvers[] = {"cvode", "exact_hold"};

// SetupExperiment, EnterInitializationMode and the solver choice.
void begin(fmu_session& s, const std::string& solver, double start = 0.0, double tolerance = 0.0) {
    s.begin(start, tolerance);
    ASSERT_EQ(s.set_string("solver", solver), fmi2OK);
}

// The bound for CVODE; round-off for the exact solution.
double bound(const std::string& solver, double cvode_bound) {
    return solver == "exact_hold" ? 1e-12 : cvode_bound;
}

class plant_open_loop : public ::testing::TestWithParam<std::tuple<double, std::string>> {};

// Accuracy, open loop: step and piecewise-constant sine inputs, held over each step, within 1e-8 rad.
TEST_P(plant_open_loop, matches_the_exact_held_input_solution) {
    const auto& [L, solver] = GetParam();
    const double h = 1e-3;
    const exact_plant ex(L, h);
    for (const bool sine : {false, true}) {
        fmu_session s("flm_plant");
        begin(s, solver);
        ASSERT_EQ(s.set("L", L), fmi2OK);
        s.end_initialization();
        Vector4d x = Vector4d::Zero();
        double worst = 0.0;
        for (long k = 0; k < 1000; ++k) {
            const double t = static_cast<double>(k) * h;
            const double V = sine ? 2.0 * std::sin(2.0 * std::numbers::pi * 3.0 * t) : 1.0;
            ASSERT_EQ(s.set("V_m", V), fmi2OK);
            ASSERT_EQ(s.step(k, h), fmi2OK);
            x = ex.step(x, V);
            worst = std::max(worst, angle_error(read_state(s), x));
        }
        EXPECT_LE(worst, bound(solver, 1e-8)) << (sine ? "sine" : "step") << " input at L = " << L;
        EXPECT_NEAR(s.get("tip"), s.get("theta") + s.get("alpha"), 1e-15);
    }
}

// The paper's lengths and the ends of the project's sweeps (0.30 and 1.20 m).
INSTANTIATE_TEST_SUITE_P(lengths, plant_open_loop,
                         ::testing::Combine(::testing::Values(0.3, 0.5, 0.75, 1.0, 1.2),
                                            ::testing::ValuesIn(solvers)));

class plant_solver : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(solvers, plant_solver, ::testing::ValuesIn(solvers));

// Runs u = N r - K x at every 0.1 ms point through the FMU and the exact sampled-data loop.
double closed_loop_error(const std::string& solver, double L, double t_d, double angle, double t_end,
                         double h) {
    const exact_plant ex(L, h);
    fmu_session s("flm_plant");
    begin(s, solver);
    EXPECT_EQ(s.set("L", L), fmi2OK);
    EXPECT_EQ(s.set("disturbance_time", t_d), fmi2OK);
    EXPECT_EQ(s.set("disturbance_angle", angle), fmi2OK);
    s.end_initialization();
    const double r = 1.0, N = K_eq7(0);
    Vector4d x = Vector4d::Zero();
    double worst = 0.0;
    const long n = std::lround(t_end / h);
    const long k_d = std::lround(t_d / h);
    for (long k = 0; k < n; ++k) {
        const double u = N * r - K_eq7 * read_state(s);
        const double u_exact = N * r - K_eq7 * x;
        EXPECT_EQ(s.set("V_m", u), fmi2OK);
        EXPECT_EQ(s.step(k, h), fmi2OK);
        x = ex.step(x, u_exact);
        if (angle != 0.0 && k + 1 == k_d)
            x[0] += angle; // right-continuous jump at t_d
        worst = std::max(worst, angle_error(read_state(s), x));
    }
    return worst;
}

// Accuracy, closed loop: within 1e-6 rad over 5 s at 0.1 ms (the hold itself costs ~1e-4 rad).
// exact_hold: the same products in another order, so round-off accumulates over 50,000 steps (1e-10).
TEST_P(plant_solver, closed_loop_lqr_matches_the_exact_sampled_data_loop) {
    for (const double L : {0.5, 1.0})
        EXPECT_LE(closed_loop_error(GetParam(), L, 2.0, 0.0, 5.0, 1e-4), GetParam() == "cvode" ? 1e-6 : 1e-10)
            << "L = " << L;
}

TEST_P(plant_solver, disturbance_jump_on_a_communication_point_shows_at_that_point) {
    EXPECT_LE(closed_loop_error(GetParam(), 0.75, 2.0, 0.5, 3.0, 1e-4), GetParam() == "cvode" ? 1e-6 : 1e-10);
    // The output read at t_d already carries the jump.
    fmu_session s("flm_plant");
    begin(s, GetParam());
    s.set("disturbance_time", 0.01);
    s.set("disturbance_angle", 0.5);
    s.end_initialization();
    for (long k = 0; k < 10; ++k)
        ASSERT_EQ(s.step(k, 1e-3), fmi2OK);
    EXPECT_NEAR(s.get("theta"), 0.5, 1e-12);
}

TEST_P(plant_solver, disturbance_jump_strictly_inside_a_step_stops_there) {
    const double h = 1e-3, t_d = 0.0105, angle = 0.5, V = 1.0;
    fmu_session s("flm_plant");
    begin(s, GetParam());
    s.set("disturbance_time", t_d);
    s.set("disturbance_angle", angle);
    s.end_initialization();
    const exact_plant full(0.5, h), first(0.5, t_d - 0.010), second(0.5, 0.011 - t_d);
    Vector4d x = Vector4d::Zero();
    for (long k = 0; k < 20; ++k) {
        s.set("V_m", V);
        ASSERT_EQ(s.step(k, h), fmi2OK);
        if (k == 10) {
            x = first.step(x, V);
            x[0] += angle;
            x = second.step(x, V);
        } else {
            x = full.step(x, V);
        }
        EXPECT_LE(angle_error(read_state(s), x), bound(GetParam(), 1e-8)) << "step " << k;
    }
}

TEST_P(plant_solver, torque_enters_the_link_equation_only) {
    const double h = 1e-3, tau = 0.01;
    const exact_plant ex(0.5, h);
    fmu_session s("flm_plant");
    begin(s, GetParam());
    s.end_initialization();
    Vector4d x = Vector4d::Zero();
    for (long k = 0; k < 200; ++k) {
        s.set("tau_d", tau);
        ASSERT_EQ(s.step(k, h), fmi2OK);
        x = ex.step(x, 0.0, tau);
    }
    EXPECT_LE(angle_error(read_state(s), x), bound(GetParam(), 1e-8));
    EXPECT_GT(std::fabs(x[1]), 1e-4); // the torque did move the link
}

TEST_P(plant_solver, voltage_saturation) {
    fmu_session a("flm_plant", "saturated"), b("flm_plant", "reference");
    begin(a, GetParam());
    a.set("V_max", 1.0);
    a.end_initialization();
    begin(b, GetParam());
    b.end_initialization();
    for (long k = 0; k < 100; ++k) {
        a.set("V_m", 5.0);
        b.set("V_m", 1.0);
        ASSERT_EQ(a.step(k, 1e-3), fmi2OK);
        ASSERT_EQ(b.step(k, 1e-3), fmi2OK);
    }
    EXPECT_EQ(a.get("theta"), b.get("theta"));
}

TEST(plant_parameters, calculated_link_inertia_in_initialization_mode) {
    fmu_session s("flm_plant");
    s.begin();
    EXPECT_NEAR(s.get("J_link"), 0.0549 * 0.125 / 3.0, 1e-15);
    s.set("L", 0.75);
    EXPECT_NEAR(s.get("J_link"), 0.0549 * std::pow(0.75, 3) / 3.0, 1e-15);
    s.set("theta_0", 0.3);
    EXPECT_EQ(s.get("theta"), 0.3); // initial state follows its parameter in Initialization Mode
}

TEST(plant_parameters, setup_experiment_tolerance_overrides_rtol) {
    const double h = 1e-3;
    const exact_plant ex(0.5, h);
    auto error_with = [&](double tolerance) {
        fmu_session s("flm_plant");
        begin(s, "cvode", 0.0, tolerance);
        s.end_initialization();
        Vector4d x = Vector4d::Zero();
        double worst = 0.0;
        for (long k = 0; k < 300; ++k) {
            const double V = (k / 50) % 2 == 0 ? 1.0 : -1.0;
            s.set("V_m", V);
            EXPECT_EQ(s.step(k, h), fmi2OK);
            x = ex.step(x, V);
            worst = std::max(worst, angle_error(read_state(s), x));
        }
        return worst;
    };
    const double tight = error_with(0.0);
    const double loose = error_with(1e-3);
    EXPECT_LE(tight, 1e-8);
    EXPECT_GT(loose, 10 * tight) << "a loose tolerance from fmi2SetupExperiment must be used";
    EXPECT_LT(loose, 1e-2);
}

// A step size that changes (the master's truncated last step, a variable-step importer) gets its own
// exact discretisation, not the cached one of the previous step.
TEST(plant_parameters, exact_hold_follows_a_changing_step_size) {
    const double L = 0.75;
    fmu_session s("flm_plant");
    begin(s, "exact_hold");
    ASSERT_EQ(s.set("L", L), fmi2OK);
    s.end_initialization();
    Vector4d x = Vector4d::Zero();
    double t = 0.0;
    for (int k = 0; k < 40; ++k) {
        const double h = 1e-3 * (1 + k % 5);
        const double V = k % 3 == 0 ? 1.0 : -0.5;
        ASSERT_EQ(s.set("V_m", V), fmi2OK);
        ASSERT_EQ(s.f().DoStep(s.handle(), t, h, fmi2True), fmi2OK);
        x = exact_plant(L, h).step(x, V);
        t += h;
        EXPECT_LE(angle_error(read_state(s), x), 1e-12) << "step " << k;
    }
}

TEST(plant_parameters, unknown_solver_is_an_error) {
    fmu_session s("flm_plant");
    begin(s, "rk4");
    EXPECT_EQ(s.f().ExitInitializationMode(s.handle()), fmi2Error);
    EXPECT_TRUE(s.sink().has_error_mentioning("rk4"));
}

TEST(plant_parameters, the_default_solver_is_exact_hold) {
    fmu_session s("flm_plant");
    const scalar* v = s.md().find("solver");
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(v->start, "exact_hold");
}

// Accurate or refuses: values outside the admitted ranges are refused when they are set, with
// fmi2Error and a message naming the variable and the value. The defects: exact_hold returned NaN
// states with fmi2OK at L = 1e-10 or V_m = 1e308, theta = -7.9e-87 rad with fmi2OK at L = 1e-10 and
// V_m = 1, and a result 11 % off with fmi2OK at L = 1e-5.
TEST(plant_parameters, values_outside_the_admitted_ranges_are_refused) {
    struct refused {
        const char* name;
        double value;
    };
    for (const refused r :
         {refused{"L", 1e-10}, refused{"L", 1e-5}, refused{"L", 0.0}, refused{"L", 0.2}, refused{"L", 1.3},
          refused{"V_m", 1e308}, refused{"V_m", -120.5}, refused{"tau_d", 2.0}, refused{"K_s", 100.0},
          refused{"theta_0", 1e6}, refused{"disturbance_angle", 4.0}, refused{"V_max", 1e3}}) {
        for (const auto& solver : solvers) {
            SCOPED_TRACE(std::string(r.name) + " = " + std::to_string(r.value) + ", " + solver);
            fmu_session s("flm_plant");
            begin(s, solver);
            EXPECT_EQ(s.set(r.name, r.value), fmi2Error);
            EXPECT_TRUE(s.sink().has_error_mentioning(std::string("'") + r.name + "'"));
        }
    }
    // The same in Step Mode, for an input.
    for (const auto& solver : solvers) {
        fmu_session s("flm_plant");
        begin(s, solver);
        s.end_initialization();
        ASSERT_EQ(s.step(0, 1e-4), fmi2OK);
        EXPECT_EQ(s.set("V_m", 1e308), fmi2Error);
        EXPECT_TRUE(s.sink().has_error_mentioning("'V_m' = 1e+308 is outside [-120, 120]"));
        // The message names the function once (it used to read "fmi2SetReal: fmi2SetReal: 'V_m' ...").
        EXPECT_TRUE(s.sink().has_error_mentioning("fmi2SetReal: 'V_m'"));
        EXPECT_FALSE(s.sink().contains("fmi2SetReal: fmi2SetReal"));
    }
}

// At the ends of the admitted ranges the FMU answers, and exactly: L = 0.25 and 1.25 m with
// V_m = +-120 V over 100 steps of 0.1 ms against the exact held-input solution (the unit tests check
// every range end).
TEST_P(plant_solver, the_ends_of_the_ranges_are_admitted_and_accurate) {
    for (const double L : {0.25, 1.25}) {
        for (const double V : {-120.0, 120.0}) {
            fmu_session s("flm_plant");
            begin(s, GetParam());
            ASSERT_EQ(s.set("L", L), fmi2OK);
            s.end_initialization();
            const exact_plant ex(L, 1e-4);
            Vector4d x = Vector4d::Zero();
            for (long k = 0; k < 100; ++k) {
                ASSERT_EQ(s.set("V_m", V), fmi2OK);
                ASSERT_EQ(s.step(k, 1e-4), fmi2OK);
                x = ex.step(x, V);
            }
            const Vector4d got = read_state(s);
            for (int i = 0; i < 4; ++i)
                EXPECT_NEAR(got[i], x[i], 1e-9 * x.cwiseAbs().maxCoeff()) << "L = " << L << ", V = " << V;
        }
    }
}

// Phi, Gamma and the new state are checked: a step so long that the matrix exponential overflows is
// fmi2Error with a message, never NaN states with fmi2OK.
TEST(plant_parameters, a_step_the_solution_cannot_represent_is_an_error) {
    fmu_session s("flm_plant");
    begin(s, "exact_hold");
    s.end_initialization();
    ASSERT_EQ(s.set("V_m", 100.0), fmi2OK);
    // The hub's speed settles at about 176 rad/s, so theta(h) overflows for h = 1e307 s.
    EXPECT_EQ(s.f().DoStep(s.handle(), 0.0, 1e307, fmi2True), fmi2Error);
    EXPECT_TRUE(s.sink().has_error_mentioning("not finite"));
}

// The defect: with logging on, the CVODE plant logged "CVODE error in CVLS/CVodeGetNumJacEvals ...
// Linear solver memory is NULL" at every step (linear-solver statistics asked of the fixed-point
// solver). A successful run says nothing in the solver's category, or any other warning.
TEST(plant_parameters, a_logging_run_of_the_cvode_plant_has_no_solver_message) {
    fmu_session s("flm_plant");
    ASSERT_EQ(s.f().SetDebugLogging(s.handle(), fmi2True, 0, nullptr), fmi2OK);
    begin(s, "cvode");
    s.end_initialization();
    for (long k = 0; k < 200; ++k) {
        ASSERT_EQ(s.set("V_m", k % 20 < 10 ? 1.0 : -1.0), fmi2OK);
        ASSERT_EQ(s.step(k, 1e-4), fmi2OK);
    }
    for (const auto& r : s.sink().records) {
        EXPECT_NE(r.category, "logSolver") << r.message;
        EXPECT_EQ(r.message.find("CVODE"), std::string::npos) << r.message;
        EXPECT_EQ(r.status, fmi2OK) << r.message;
    }
}

// The FMU's documentation/index.html says what the model is (flm_add_fmu's DOC text): the paper, the
// equations, the solvers, the admitted ranges and a usage example, before the variable table.
TEST(plant_documentation, the_page_describes_the_model) {
    std::ifstream in(load(built_fmu("flm_plant")).dir() + "/documentation/index.html", std::ios::binary);
    const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* part :
         {"Robustness and Disturbance Rejection", "x' = A x + B V_m + E tau_d", "<h2>Solvers</h2>",
          "<h2>Accurate or refuses</h2>", "<h2>Usage</h2>", "<h2>Variables</h2>"})
        EXPECT_NE(page.find(part), std::string::npos) << "no " << part;
    EXPECT_LT(page.find("<h2>Usage</h2>"), page.find("<h2>Variables</h2>"));
}

} // namespace
} // namespace flm::protocol
