// The paper's closed loops, reference (flm_step, 1 rad at t = 0) -> controller -> plant (L) with the
// plant's measurements fed back, for every controller FMU at L = 0.50, 0.75 and 1.00 m, 0.1 ms
// communication step, 0 to 5 s, with each of the plant's solvers. Built for linux64 and for win64
// from this one source (tests/dist): each run writes theta, alpha and V_m after every step as raw
// doubles into $FLM_DIST_RESULTS, and with $FLM_DIST_COMPARE_WITH set the linux64 run compares its
// trajectories with the win64 ones. The coupling is a plain Jacobi loop of our own, the same on both
// platforms (not the master's).
//
// Bounds on the difference between the platforms:
//   exact_hold  1e-13 rad: the same arithmetic (matrix exponential, products) on both; only the
//               C library's last bits in the designs' exp/log may differ.
//   cvode       1e-11 rad, the plant's CVODE relative tolerance times the 1 rad reference: CVODE's
//               step-size control calls pow(), whose last bit differs between glibc and mingw-w64's
//               libm, so the two platforms take different (equally valid) internal steps and agree
//               only to the accuracy the integrator is asked for, not to 1e-13 (docs/platforms.md).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fmu_session.hpp"

namespace flm::protocol {
namespace {

constexpr double step = 1e-4, stop_time = 5.0;
constexpr int steps = 50000; // stop_time / step

struct scenario {
    const char* controller;
    const char* label;  // paper name
    double L;           // m
    const char* solver; // the plant's
    std::string name() const {
        return std::string(controller) + "_L" + std::to_string(static_cast<int>(std::lround(L * 100))) + "_" +
               solver;
    }
    /// rad, between the win64 and linux64 trajectories (see the top of the file).
    double max_angle_difference() const { return std::string(solver) == "cvode" ? 1e-11 : 1e-13; }
};

std::vector<scenario> scenarios() {
    std::vector<scenario> out;
    for (const auto& [id, label] :
         {std::pair{"flm_lqr", "LQR"}, std::pair{"flm_pd", "PD"}, std::pair{"flm_pd_hinf", "PD-Hinf"},
          std::pair{"flm_hinf_designed", "Hinf-designed"}}) {
        for (const double L : {0.50, 0.75, 1.00}) {
            for (const char* solver : {"cvode", "exact_hold"})
                out.push_back({id, label, L, solver});
        }
    }
    return out;
}

std::string env(const char* name) {
    const char* v = std::getenv(name);
    return v ? v : "";
}

/// One FMU instance of the loop with its inputs and outputs by name.
struct member {
    fmu_session s;
    explicit member(const std::string& id) : s(id, id.c_str()) {}
    std::vector<const scalar*> with(const char* causality) const {
        std::vector<const scalar*> out;
        for (const auto& v : s.md().variables) {
            if (v.type == "Real" && v.causality == causality)
                out.push_back(&v);
        }
        return out;
    }
};

/// theta, alpha, V_m after every step.
std::vector<double> run_loop(const scenario& sc) {
    member reference("flm_step"), controller(sc.controller), plant("flm_plant");
    for (member* m : {&reference, &controller, &plant})
        m->s.begin();
    EXPECT_EQ(reference.s.set("r_final", 1.0), fmi2OK);
    EXPECT_EQ(reference.s.set("t_step", 0.0), fmi2OK);
    EXPECT_EQ(plant.s.set("L", sc.L), fmi2OK);
    EXPECT_EQ(plant.s.set_string("solver", sc.solver), fmi2OK);

    const auto controller_inputs = controller.with("input");
    auto exchange = [&] {
        for (const scalar* in : controller_inputs) {
            member& from = in->name == "r" ? reference : plant;
            EXPECT_EQ(controller.s.set(in->name, from.s.get(in->name)), fmi2OK) << in->name;
        }
        EXPECT_EQ(plant.s.set("V_m", controller.s.get("V_m")), fmi2OK);
    };
    exchange();
    for (member* m : {&reference, &controller, &plant})
        m->s.end_initialization();

    std::vector<double> trace;
    trace.reserve(3 * steps);
    for (long k = 0; k < steps; ++k) {
        for (member* m : {&reference, &controller, &plant}) {
            const fmi2Status st = m->s.step(k, step);
            if (st != fmi2OK) {
                ADD_FAILURE() << sc.name() << ": fmi2DoStep failed at step " << k;
                return trace;
            }
        }
        exchange(); // Jacobi: every output of step k, then every input for step k + 1
        trace.push_back(plant.s.get("theta"));
        trace.push_back(plant.s.get("alpha"));
        trace.push_back(controller.s.get("V_m"));
    }
    return trace;
}

std::string result_file(const std::string& dir, const scenario& sc) {
    return dir + "/" + sc.name() + ".bin";
}

class closed_loop : public ::testing::TestWithParam<scenario> {};

TEST_P(closed_loop, runs_and_matches_the_other_platform) {
    const scenario sc = GetParam();
    const std::vector<double> trace = run_loop(sc);
    ASSERT_EQ(trace.size(), static_cast<std::size_t>(3 * steps));
    for (const double x : trace)
        ASSERT_TRUE(std::isfinite(x)) << sc.name();
    // The 1 rad step is followed: after 5 s theta is near the reference with every controller.
    EXPECT_NEAR(trace[trace.size() - 3], 1.0, 0.25) << sc.name();

    const std::string out = env("FLM_DIST_RESULTS");
    if (!out.empty()) {
        std::ofstream f(result_file(out, sc), std::ios::binary | std::ios::trunc);
        f.write(reinterpret_cast<const char*>(trace.data()),
                static_cast<std::streamsize>(trace.size() * sizeof(double)));
        ASSERT_TRUE(f.good()) << "cannot write " << result_file(out, sc);
    }

    const std::string other = env("FLM_DIST_COMPARE_WITH");
    if (other.empty())
        return; // the first platform's run: the second compares
    std::ifstream f(result_file(other, sc), std::ios::binary);
    ASSERT_TRUE(f.good()) << "no result of the other platform: " << result_file(other, sc);
    std::vector<double> theirs(trace.size());
    f.read(reinterpret_cast<char*>(theirs.data()),
           static_cast<std::streamsize>(theirs.size() * sizeof(double)));
    ASSERT_EQ(f.gcount(), static_cast<std::streamsize>(theirs.size() * sizeof(double))) << "short file";
    ASSERT_EQ(f.peek(), std::char_traits<char>::eof()) << "long file";
    double d_theta = 0, d_alpha = 0, d_v = 0;
    std::size_t differing = 0;
    for (std::size_t i = 0; i < trace.size(); ++i) {
        const double d = std::fabs(trace[i] - theirs[i]);
        differing += trace[i] != theirs[i] ? 1 : 0;
        double& worst = i % 3 == 0 ? d_theta : i % 3 == 1 ? d_alpha : d_v;
        worst = std::max(worst, d);
    }
    std::printf("closed loop %-13s L = %.2f m %-10s: %6zu of %zu values differ; max |d theta| = %.3g rad, "
                "|d alpha| = %.3g rad, |d V_m| = %.3g V\n",
                sc.label, sc.L, sc.solver, differing, trace.size(), d_theta, d_alpha, d_v);
    EXPECT_LT(d_theta, sc.max_angle_difference()) << sc.name();
    EXPECT_LT(d_alpha, sc.max_angle_difference()) << sc.name();
}

std::string scenario_name(const ::testing::TestParamInfo<scenario>& info) {
    return info.param.name();
}

INSTANTIATE_TEST_SUITE_P(paper, closed_loop, ::testing::ValuesIn(scenarios()), scenario_name);

} // namespace
} // namespace flm::protocol
