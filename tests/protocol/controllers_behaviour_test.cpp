// The controller FMUs through their FMI interface: each output equals its formula, designs
// are done inside the FMU from its parameters, and the closed loops built from values read
// back from the FMUs have the properties the controllers issue asks for.

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "flm/design/flm_designs.hpp"
#include "flm/design/lqr.hpp"
#include "flm/design/zoh.hpp"
#include "flm/plant/state_space.hpp"
#include "fmu_session.hpp"
#include "step_response.hpp"

namespace flm::protocol {
namespace {

Eigen::RowVector4d read_lqr_gain(fmu_session& s) {
    return {s.get("K_1"), s.get("K_2"), s.get("K_3"), s.get("K_4")};
}

TEST(lqr_fmu, default_gain_is_the_riccati_design_at_50_cm) {
    fmu_session s("flm_lqr");
    s.begin();
    const Eigen::RowVector4d K = read_lqr_gain(s);
    const auto ss = plant::state_space(plant::plant_parameters{});
    const Eigen::Matrix4d Q = Eigen::Vector4d(300, 300, 0, 0).asDiagonal();
    const auto ref = design::lqr(ss.A, ss.B, Q, Eigen::Matrix<double, 1, 1>(1.0));
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(K(i), ref.K(0, i), 1e-9 * std::fabs(ref.K(0, i)));
    // Against the paper's Eq. 7 [17.3205 -7.8755 0.8283 0.3299]: the physical plant differs from
    // Eq. 3's rounded matrices (A(3,3) by 0.16 %, J_link rounded), so K_2..K_4 differ by <= 0.6 %.
    const Eigen::RowVector4d eq7(17.3205, -7.8755, 0.8283, 0.3299);
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(K(i), eq7(i), 0.006 * std::fabs(eq7(i))) << "K_" << i + 1;
    EXPECT_NEAR(K(0), std::sqrt(300.0), 1e-6); // K_1 = sqrt(q_1 / R) for this plant (integrator in theta)
    EXPECT_EQ(s.get("N"), K(0));
}

TEST(lqr_fmu, changing_a_weight_in_initialization_mode_redesigns) {
    fmu_session s("flm_lqr");
    s.begin();
    const Eigen::RowVector4d before = read_lqr_gain(s);
    ASSERT_EQ(s.set("q_1", 100.0), fmi2OK);
    const Eigen::RowVector4d after = read_lqr_gain(s);
    EXPECT_NEAR(after(0), 10.0, 1e-6); // sqrt(100)
    EXPECT_GT((after - before).norm(), 1.0);
}

TEST(lqr_fmu, output_is_N_r_minus_K_x) {
    fmu_session s("flm_lqr");
    s.begin();
    s.end_initialization();
    const Eigen::RowVector4d K = read_lqr_gain(s);
    const Eigen::Vector4d x(0.3, -0.02, 1.5, -0.7);
    s.set("r", 1.0);
    s.set("theta", x(0));
    s.set("alpha", x(1));
    s.set("theta_dot", x(2));
    s.set("alpha_dot", x(3));
    EXPECT_NEAR(s.get("V_m"), K(0) * 1.0 - K * x, 1e-12);
}

TEST(lqr_fmu, an_uncontrollable_weighting_is_an_error) {
    fmu_session s("flm_lqr");
    s.begin();
    ASSERT_EQ(s.set("R", 0.0), fmi2OK); // R must be positive definite
    const fmi2ValueReference vr = s.vr("K_1");
    double k = 0;
    EXPECT_EQ(s.f().GetReal(s.handle(), &vr, 1, &k), fmi2Error);
    EXPECT_FALSE(s.sink().records.empty());
}

TEST(pd_fmu, output_is_Kp_error_minus_Kd_velocity) {
    fmu_session s("flm_pd");
    s.begin();
    s.end_initialization();
    s.set("r", 1.0);
    s.set("theta", 0.25);
    s.set("theta_dot", 3.0);
    EXPECT_NEAR(s.get("V_m"), 100.0 * 0.75 - 2.0 * 3.0, 1e-12);
}

// x_k' = A_k x_k + B_k alpha with alpha held over each step, exactly (ZOH), through the FMU.
TEST(hinf_paper_fmu, state_follows_the_exact_held_input_solution) {
    const auto k = design::paper_eq16_controller();
    const double h = 1e-4;
    const auto z = design::zoh_discretise(k.A_k, k.B_k, h);
    for (const char* id : {"flm_hinf_paper", "flm_pd_hinf"}) {
        fmu_session s(id);
        s.begin();
        s.end_initialization();
        Eigen::Vector4d x = Eigen::Vector4d::Zero();
        double worst = 0.0;
        for (long n = 0; n < 2000; ++n) {
            const double alpha = 0.01 * std::sin(40.0 * static_cast<double>(n) * h);
            s.set("alpha", alpha);
            const double u_expected = (k.C_k * x)(0, 0) + k.D_k(0, 0) * alpha;
            const double u = std::string(id) == "flm_pd_hinf" ? s.get("u_hinf") : s.get("V_m");
            worst = std::max(worst, std::fabs(u - u_expected));
            ASSERT_EQ(s.step(n, h), fmi2OK);
            x = z.Phi * x + z.Gamma * alpha;
        }
        EXPECT_LE(worst, 1e-10) << id;
    }
}

TEST(pd_hinf_fmu, output_is_pd_plus_hinf) {
    fmu_session s("flm_pd_hinf");
    s.begin();
    s.end_initialization();
    s.set("r", 1.0);
    s.set("theta", 0.4);
    s.set("theta_dot", -1.0);
    s.set("alpha", 0.0);
    EXPECT_NEAR(s.get("V_m"), 100.0 * 0.6 + 2.0 * 1.0 + s.get("u_hinf"), 1e-12);
}

TEST(step_fmu, steps_at_t_step_right_continuously) {
    fmu_session s("flm_step");
    s.begin();
    s.set("t_step", 0.003);
    s.set("r_final", 2.0);
    EXPECT_EQ(s.get("r"), 0.0);
    s.end_initialization();
    const double h = 1e-3;
    ASSERT_EQ(s.step(0, h), fmi2OK);
    ASSERT_EQ(s.step(1, h), fmi2OK);
    EXPECT_EQ(s.get("r"), 0.0);
    ASSERT_EQ(s.step(2, h), fmi2OK);
    EXPECT_EQ(s.get("r"), 2.0); // the value read at t_step is already r_final
}

// ---- closed loops from values read back from the FMUs --------------------------------------

design::state_space_controller read_eq16(fmu_session& s) {
    design::state_space_controller k;
    k.A_k.resize(4, 4);
    k.B_k.resize(4, 1);
    k.C_k.resize(1, 4);
    k.D_k.resize(1, 1);
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j)
            k.A_k(i, j) = s.get("A_k[" + std::to_string(i + 1) + "," + std::to_string(j + 1) + "]");
        k.B_k(i, 0) = s.get("B_k[" + std::to_string(i + 1) + "]");
        k.C_k(0, i) = s.get("C_k[" + std::to_string(i + 1) + "]");
    }
    k.D_k(0, 0) = s.get("D_k");
    return k;
}

design::state_space_controller read_designed(fmu_session& s) {
    design::state_space_controller k;
    k.A_k.resize(4, 4);
    k.B_k.resize(4, 5);
    k.C_k.resize(1, 4);
    k.D_k = Eigen::MatrixXd::Zero(1, 5);
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j)
            k.A_k(i, j) = s.get("A_k[" + std::to_string(i + 1) + "," + std::to_string(j + 1) + "]");
        for (int j = 0; j < 5; ++j)
            k.B_k(i, j) = s.get("B_k[" + std::to_string(i + 1) + "," + std::to_string(j + 1) + "]");
        k.C_k(0, i) = s.get("C_k[" + std::to_string(i + 1) + "]");
    }
    return k;
}

plant::plant_parameters at_length(double L) {
    plant::plant_parameters p;
    p.L = L;
    return p;
}

TEST(closed_loops_from_fmus, lqr_and_pd_hinf_are_stable_at_every_paper_length) {
    fmu_session lqr("flm_lqr"), pdh("flm_pd_hinf");
    lqr.begin();
    pdh.begin();
    const Eigen::RowVector4d K = read_lqr_gain(lqr);
    const auto eq16 = read_eq16(pdh);
    for (const double L : {0.5, 0.75, 1.0}) {
        const auto a = design::test::poles(design::lqr_closed_loop(at_length(L), K).A);
        const auto b = design::test::poles(
            design::pd_hinf_closed_loop(at_length(L), pdh.get("K_p"), pdh.get("K_d"), eq16).A);
        EXPECT_LT(a.max_re, 0.0) << "LQR at L = " << L;
        EXPECT_LT(b.max_re, 0.0) << "PD/H-infinity at L = " << L;
        RecordProperty("lqr_max_re_L" + std::to_string(static_cast<int>(L * 100)), std::to_string(a.max_re));
        RecordProperty("pd_hinf_max_re_L" + std::to_string(static_cast<int>(L * 100)),
                       std::to_string(b.max_re));
    }
}

// The controllers issue's acceptance of our robust design, on the linear loop with the plant.
TEST(closed_loops_from_fmus, designed_hinf_meets_the_acceptance_over_50_to_100_cm) {
    fmu_session s("flm_hinf_designed");
    s.begin();
    const auto k = read_designed(s);
    EXPECT_GT(s.get("gamma"), 0.0);
    EXPECT_GE(s.get("gamma"), s.get("gamma_opt"));
    for (int i = 0; i <= 10; ++i) {
        const double L = 0.5 + 0.05 * i;
        const auto pm = design::test::poles(design::controller_closed_loop(at_length(L), k).A);
        EXPECT_LE(pm.max_re, -0.8) << "L = " << L;
        EXPECT_GE(pm.min_damping, 0.2) << "L = " << L;
    }
    const double paper_lqr_p2p[] = {0.566, 0.680, 0.769}; // Tables 4, 7, 10
    int idx = 0;
    for (const double L : {0.5, 0.75, 1.0}) {
        const auto m = design::test::unit_step(design::controller_closed_loop(at_length(L), k));
        EXPECT_LE(m.settling_time, 2.0) << "L = " << L;
        EXPECT_LE(m.overshoot, 10.0) << "L = " << L;
        EXPECT_LE(std::fabs(m.ess), 1e-3) << "L = " << L;
        if (L > 0.6) {
            EXPECT_LT(m.alpha_p2p, paper_lqr_p2p[idx]) << "L = " << L;
        }
        EXPECT_LE(m.peak_u, 10.0) << "L = " << L;
        ++idx;
    }
}

// Each FMU's documentation/index.html says what the model is: the paper, its equations, a usage
// example (flm_add_fmu's DOC text), and still lists the variables.
TEST(documentation, every_controller_page_describes_its_model) {
    for (const char* id :
         {"flm_lqr", "flm_pd", "flm_hinf_paper", "flm_pd_hinf", "flm_hinf_designed", "flm_step"}) {
        std::ifstream in(load(built_fmu(id)).dir() + "/documentation/index.html", std::ios::binary);
        const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        for (const char* part : {"<h2>What it is</h2>", "<h2>Equations</h2>", "<h2>Usage</h2>",
                                 "Robustness and Disturbance Rejection", "<h2>Variables</h2>"})
            EXPECT_NE(page.find(part), std::string::npos) << id << ": no " << part;
    }
}

} // namespace
} // namespace flm::protocol
