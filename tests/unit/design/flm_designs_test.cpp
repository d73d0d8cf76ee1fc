// The paper's designs (Eq. 7, Eq. 16 with PD) and flm-fmu's robust H-infinity controller: closed-loop
// eigenvalues and the acceptance tests of the brief, on the linear plant state_space(p) at each length.
#include <cmath>
#include <cstdio>
#include <sstream>

#include <gtest/gtest.h>

#include "flm/design/checks.hpp"
#include "flm/design/flm_designs.hpp"
#include "step_response.hpp"

namespace flm::design {
namespace {

plant::plant_parameters at_length(double L) {
    plant::plant_parameters p;
    p.L = L;
    return p;
}

std::string eig_text(const Eigen::MatrixXd& A) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
    std::ostringstream os;
    for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
        os << (i ? " " : "") << format_complex(es.eigenvalues()(i));
    }
    return os.str();
}

TEST(PaperDesigns, Eq16IsThePrintedData) {
    const state_space_controller K = paper_eq16_controller();
    ASSERT_EQ(K.A_k.rows(), 4);
    ASSERT_EQ(K.B_k.cols(), 1);
    EXPECT_EQ(K.C_k, (Eigen::RowVector4d(-2.0, -0.025, -0.057, -0.030)).matrix());
    EXPECT_EQ(K.A_k(3, 1), -1279.57);
    EXPECT_EQ(K.B_k(1, 0), 41.083);
    EXPECT_EQ(K.D_k(0, 0), 0.0);
}

TEST(PaperDesigns, LqrDesignedAtHalfMetreIsStableAtEveryLength) {
    const Eigen::RowVector4d K =
        paper_lqr_gain(at_length(0.5)); // designed once at 50 cm (docs/paper-notes.md)
    for (const double L : {0.5, 0.75, 1.0}) {
        const closed_loop cl = lqr_closed_loop(at_length(L), K);
        const test::pole_metrics pm = test::poles(cl.A);
        EXPECT_LT(pm.max_re, 0.0) << "L = " << L;
        RecordProperty("lqr_eigenvalues_L" + std::to_string(static_cast<int>(L * 100)), eig_text(cl.A));
        std::printf("LQR L=%.2f: %s\n", L, eig_text(cl.A).c_str());
        if (L == 1.0) {
            // docs/paper-notes.md: slowest poles "about -0.97 +- 6.1j"; 0.02 / 0.1 cover its two printed
            // digits.
            EXPECT_NEAR(pm.max_re, -0.97, 0.02);
        }
    }
}

TEST(PaperDesigns, PdHinfIsStableAtEveryLength) {
    for (const double L : {0.5, 0.75, 1.0}) {
        const closed_loop cl = pd_hinf_closed_loop(at_length(L));
        EXPECT_EQ(cl.A.rows(), 8);
        EXPECT_LT(test::poles(cl.A).max_re, 0.0) << "L = " << L << ": " << eig_text(cl.A);
        RecordProperty("pd_hinf_eigenvalues_L" + std::to_string(static_cast<int>(L * 100)), eig_text(cl.A));
        std::printf("PD/Hinf L=%.2f: %s\n", L, eig_text(cl.A).c_str());
        // DC gain r -> theta is 1: the equilibrium is theta = r. (Not tested at 5 s: the link mode is almost
        // undamped, e.g. -0.07 +- 8.4j at 100 cm, as docs/paper-notes.md says, so theta is still ringing
        // then.)
        const double dc = (cl.D - cl.C * cl.A.partialPivLu().solve(cl.B))(0, 0);
        EXPECT_NEAR(dc, 1.0, 1e-9) << "L = " << L; // a linear solve on an O(1e3)-scaled matrix
    }
}

TEST(PaperDesigns, PdHinfRejectsWrongControllerSize) {
    state_space_controller K = paper_eq16_controller();
    K.B_k = Eigen::MatrixXd::Zero(4, 2);
    EXPECT_THROW((void)pd_hinf_closed_loop(at_length(0.5), 100.0, 2.0, K), std::invalid_argument);
}

// ---- flm-fmu's robust controller: designed ONCE at flm_hinf_L_design, tested at 50..100 cm. ----

class FlmHinf : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        design_ = new flm_hinf_design(design_flm_hinf({}, at_length(flm_hinf_L_design)));
    }
    static void TearDownTestSuite() {
        delete design_;
        design_ = nullptr;
    }
    static flm_hinf_design* design_;
};
flm_hinf_design* FlmHinf::design_ = nullptr;

TEST_F(FlmHinf, ControllerShapeAndGamma) {
    const state_space_controller& K = design_->controller;
    EXPECT_EQ(K.A_k.rows(), 4);
    EXPECT_EQ(K.B_k.cols(), 5); // [r, theta, alpha, theta_dot, alpha_dot]
    EXPECT_EQ(K.C_k.rows(), 1);
    EXPECT_EQ(K.D_k.norm(), 0.0);
    EXPECT_EQ((K.B_k.col(0) + K.B_k.col(1)).norm(), 0.0); // reference enters as theta - r
    EXPECT_GT(design_->gamma, design_->gamma_opt_estimate);
    EXPECT_DOUBLE_EQ(design_->L_design, flm_hinf_L_design);
    RecordProperty("gamma", std::to_string(design_->gamma));
    std::printf("flm H-inf: gamma %.6g (gamma_opt %.6g), controller poles %s\n", design_->gamma,
                design_->gamma_opt_estimate, eig_text(K.A_k).c_str());
}

TEST_F(FlmHinf, PolesOverLengthRange) {
    // Acceptance: min damping ratio >= 0.2 and every Re(lambda) <= -0.8 for L = 0.50:0.05:1.00 m.
    for (int i = 0; i <= 10; ++i) {
        const double L = 0.5 + 0.05 * i;
        const closed_loop cl = controller_closed_loop(at_length(L), design_->controller);
        const test::pole_metrics pm = test::poles(cl.A);
        EXPECT_GE(pm.min_damping, 0.2) << "L = " << L << ": " << eig_text(cl.A);
        EXPECT_LE(pm.max_re, -0.8) << "L = " << L << ": " << eig_text(cl.A);
        std::printf("flm H-inf L=%.2f: min zeta %.3f, max Re %.3f\n", L, pm.min_damping, pm.max_re);
    }
}

TEST_F(FlmHinf, StepResponsesAtPaperLengths) {
    // Acceptance, unit step in r, exact ZOH on the paper's 2 ms / 5 s grid: settled in +-2 % from t <= 2 s,
    // overshoot <= 10 %, |ess| <= 1e-3 rad at 5 s, alpha p2p below the paper's LQR (Tables: 0.680 rad at
    // 75 cm, 0.769 rad at 100 cm). Peak |V_m| is reported and held to the +-10 V of a real servo.
    struct row {
        double L, alpha_p2p_lqr;
    };
    for (const row r : {row{0.5, 1e9}, row{0.75, 0.680}, row{1.0, 0.769}}) {
        const closed_loop cl = controller_closed_loop(at_length(r.L), design_->controller);
        const test::step_metrics s = test::unit_step(cl, 0.002, 2501);
        const test::pole_metrics pm = test::poles(cl.A);
        EXPECT_LE(s.settling_time, 2.0) << "L = " << r.L;
        EXPECT_LE(s.overshoot, 10.0) << "L = " << r.L;
        EXPECT_LE(std::abs(s.ess), 1e-3) << "L = " << r.L;
        EXPECT_LT(s.alpha_p2p, r.alpha_p2p_lqr) << "L = " << r.L;
        EXPECT_LE(s.peak_u, 10.0) << "L = " << r.L;
        std::printf("flm H-inf L=%.2f: zeta %.3f maxRe %.3f Ts %.3f s OS %.2f %% ess %.2e alpha_p2p %.4f "
                    "peak|V_m| %.3f V\n",
                    r.L, pm.min_damping, pm.max_re, s.settling_time, s.overshoot, s.ess, s.alpha_p2p,
                    s.peak_u);
    }
}

TEST_F(FlmHinf, BadWeightThrows) {
    hinf_design_weights w;
    w.w_u = 0.0;
    EXPECT_THROW((void)design_flm_hinf(w, at_length(0.65)), std::invalid_argument);
}

TEST(PaperDesigns, LqrStepMatchesNotesAtOneMetre) {
    // Cross-check of the simulator helper against docs/paper-notes.md: the 100 cm LQR deflection p2p is the
    // paper's 0.769 rad within 0.3 % (docs/paper-notes.md: physical plant matches to about 0.3 %).
    const closed_loop cl = lqr_closed_loop(at_length(1.0), paper_lqr_gain(at_length(0.5)));
    const test::step_metrics s = test::unit_step(cl, 0.002, 2501);
    std::printf("LQR L=1.00: alpha p2p %.4f, peak|V_m| %.3f V\n", s.alpha_p2p, s.peak_u);
    EXPECT_NEAR(s.alpha_p2p, 0.769, 0.769 * 0.01);
}

} // namespace
} // namespace flm::design
