// Reference loops of the coupling error: the generic closed loop against the design library's builders,
// the sampled-data loop against the continuous loop as h -> 0, and the disturbance jump.
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <gtest/gtest.h>

#include "flm/design/flm_designs.hpp"
#include "flm/design/zoh.hpp"
#include "flm/paper/reference_loops.hpp"
#include "flm/plant/state_space.hpp"

namespace flm::paper {
namespace {

plant::plant_parameters at(double L) {
    plant::plant_parameters p;
    p.L = L;
    return p;
}

// Read-back values as an FMU would give them, from the design library.
std::map<std::string, double> lqr_values(const Eigen::RowVector4d& K) {
    return {{"K_1", K(0)}, {"K_2", K(1)}, {"K_3", K(2)}, {"K_4", K(3)}, {"N", K(0)}};
}

std::map<std::string, double> pd_hinf_values(const design::state_space_controller& k) {
    std::map<std::string, double> v{{"K_p", 100.0}, {"K_d", 2.0}, {"D_k", k.D_k(0, 0)}};
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j)
            v["A_k[" + std::to_string(i + 1) + "," + std::to_string(j + 1) + "]"] = k.A_k(i, j);
        v["B_k[" + std::to_string(i + 1) + "]"] = k.B_k(i, 0);
        v["C_k[" + std::to_string(i + 1) + "]"] = k.C_k(0, i);
    }
    return v;
}

value_lookup from(const std::map<std::string, double>& m) {
    return [&m](const std::string& n) {
        return m.at(n);
    };
}

// Same eigenvalues, up to ordering and round-off (relative 1e-9).
void expect_same_spectrum(const design::closed_loop& a, const design::closed_loop& b) {
    const auto ea = closed_loop_eigenvalues(a);
    const auto eb = closed_loop_eigenvalues(b);
    ASSERT_EQ(ea.size(), eb.size());
    for (const auto& z : ea) {
        double best = INFINITY;
        for (const auto& w : eb)
            best = std::min(best, std::abs(z - w));
        EXPECT_LT(best, 1e-9 * std::max(1.0, std::abs(z))) << z;
    }
}

TEST(ReferenceLoops, MatchTheDesignLibrarysClosedLoops) {
    for (const double L : {0.5, 0.75, 1.0}) {
        const auto K = design::paper_lqr_gain(at(0.5));
        const auto v = lqr_values(K);
        expect_same_spectrum(continuous_loop(at(L), controller_from_fmu("flm_lqr", from(v))),
                             design::lqr_closed_loop(at(L), K));
        const auto eq16 = design::paper_eq16_controller();
        const auto w = pd_hinf_values(eq16);
        expect_same_spectrum(continuous_loop(at(L), controller_from_fmu("flm_pd_hinf", from(w))),
                             design::pd_hinf_closed_loop(at(L)));
    }
}

TEST(ReferenceLoops, ReadbackNamesCoverWhatIsRead) {
    for (const char* fmu : {"flm_lqr", "flm_pd", "flm_pd_hinf", "flm_hinf_designed"}) {
        std::map<std::string, double> v;
        for (const auto& n : controller_readback_names(fmu))
            v[n] = 0.5;
        EXPECT_NO_THROW((void)controller_from_fmu(fmu, from(v))) << fmu;
    }
    EXPECT_THROW((void)controller_readback_names("flm_step"), std::invalid_argument);
    std::map<std::string, double> p;
    for (const auto& n : plant_readback_names())
        p[n] = 1.0;
    EXPECT_EQ(plant_from_fmu(from(p)).L, 1.0);
}

// For a static gain the exact sampled-data loop is x_{k+1} = Phi x_k + Gamma (N r - K x_k), u_k from x_k (no
// delay): iterated independently here, to round-off.
TEST(ReferenceLoops, SampledDataIsTheZohRecursion) {
    const auto K = design::paper_lqr_gain(at(0.5));
    const auto v = lqr_values(K);
    const auto k = controller_from_fmu("flm_lqr", from(v));
    const double h = 1e-3;
    const auto ss = plant::state_space(at(1.0));
    const auto z = design::zoh_discretise(ss.A, ss.B, h);
    const sampled_plan plan{h, 1000, 0.0, 1};
    const auto sd = sampled_data_response(at(1.0), k, plan, 1.0, std::nullopt);
    ASSERT_EQ(sd.theta.size(), 1001u);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
    for (int i = 0; i <= 1000; ++i) {
        const double u = K(0) * 1.0 - K.dot(x);
        EXPECT_NEAR(sd.theta[static_cast<std::size_t>(i)], x(0), 1e-12) << i;
        EXPECT_NEAR(sd.V_m[static_cast<std::size_t>(i)], u, 1e-10) << i;
        x = z.Phi * x + z.Gamma * u;
    }
}

// The exact sampled-data LQR loop approaches the continuous loop linearly in h (ZOH of V_m).
TEST(ReferenceLoops, SampledDataConvergesToTheContinuousLoop) {
    const auto K = design::paper_lqr_gain(at(0.5));
    const auto v = lqr_values(K);
    const auto k = controller_from_fmu("flm_lqr", from(v));
    const auto cl = continuous_loop(at(0.75), k);
    std::vector<double> times;
    for (int i = 0; i <= 100; ++i)
        times.push_back(0.01 * i);
    const auto ct = continuous_response(cl, times, 1.0, std::nullopt);
    double err[2] = {0.0, 0.0};
    const double hs[2] = {1e-3, 5e-4};
    for (int j = 0; j < 2; ++j) {
        const sampled_plan plan{hs[j], std::llround(1.0 / hs[j]), 0.0, std::llround(0.01 / hs[j])};
        const auto sd = sampled_data_response(at(0.75), k, plan, 1.0, std::nullopt);
        ASSERT_EQ(sd.theta.size(), times.size());
        err[j] = max_state_difference(sd.theta, sd.alpha, ct);
    }
    EXPECT_LT(err[0], 5e-3);
    EXPECT_NEAR(err[0] / err[1], 2.0, 0.1); // first order in h
}

// A controller with states (Eq. 16) through the sampled-data path: same limit.
TEST(ReferenceLoops, SampledDataWithControllerStates) {
    const auto w = pd_hinf_values(design::paper_eq16_controller());
    const auto k = controller_from_fmu("flm_pd_hinf", from(w));
    const auto cl = continuous_loop(at(0.5), k);
    const std::vector<double> times{0.0, 0.05, 0.1, 0.15, 0.2};
    const auto ct = continuous_response(cl, times, 1.0, std::nullopt);
    const sampled_plan plan{1e-5, 20000, 0.0, 5000};
    const auto sd = sampled_data_response(at(0.5), k, plan, 1.0, std::nullopt);
    EXPECT_LT(max_state_difference(sd.theta, sd.alpha, ct), 1e-3);
}

// theta jumps at t_d in both loops; the sample at t_d is post-jump; a step containing t_d is split.
TEST(ReferenceLoops, DisturbanceJump) {
    const auto K = design::paper_lqr_gain(at(0.5));
    const auto v = lqr_values(K);
    const auto k = controller_from_fmu("flm_lqr", from(v));
    const auto cl = continuous_loop(at(0.5), k);
    const std::vector<double> times{0.0, 1.0, 1.5, 2.0};
    const auto no = continuous_response(cl, times, 1.0, std::nullopt);
    const auto yes = continuous_response(cl, times, 1.0, theta_jump{1.5, 0.5});
    EXPECT_EQ(no.theta[1], yes.theta[1]);
    EXPECT_NEAR(yes.theta[2] - no.theta[2], 0.5, 1e-12); // right-continuous: the sample at t_d jumped
    EXPECT_NE(yes.theta[3], no.theta[3]);
    // On and off the grid (t_d = 1.5 and 1.50005 with h = 1e-4) the sampled-data loop stays close to the
    // continuous one.
    for (const double t_d : {1.5, 1.50005}) {
        const sampled_plan plan{1e-4, 20000, 0.0, 5000};
        const auto sd = sampled_data_response(at(0.5), k, plan, 1.0, theta_jump{t_d, 0.5});
        const auto ct = continuous_response(cl, {0.0, 0.5, 1.0, 1.5, 2.0}, 1.0, theta_jump{t_d, 0.5});
        EXPECT_LT(max_state_difference(sd.theta, sd.alpha, ct), 1e-3) << t_d;
    }
}

TEST(ReferenceLoops, StaticGainHasNoStates) {
    std::map<std::string, double> v{{"K_p", 100.0}, {"K_d", 2.0}};
    const auto k = controller_from_fmu("flm_pd", from(v));
    EXPECT_EQ(k.A_k.rows(), 0);
    EXPECT_EQ(closed_loop_eigenvalues(continuous_loop(at(0.5), k)).size(), 4u);
    EXPECT_THROW((void)max_state_difference({1.0}, {1.0}, loop_samples{}), std::invalid_argument);
}

} // namespace
} // namespace flm::paper
