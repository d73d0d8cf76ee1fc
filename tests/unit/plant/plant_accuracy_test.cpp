// Accurate or refuses: both plant solvers (exact_hold_stepper, cvode_integrator at its default
// tolerances) against an independent solution (reference_solution.hpp: long double Taylor series of
// the augmented matrix exponential) at the ends of every admitted range (Table 1's min/max and the
// inputs', initial states' and jump's limits) and at two corners of the parameter box, the stiffest and
// the softest. The bound: 1e-9 relative to the state's scale, each state component against the largest
// magnitude that component takes on the trajectory (fmu_plant/README.md, "Accuracy").

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flm/plant/admitted_ranges.hpp"
#include "flm/plant/cvode_integrator.hpp"
#include "flm/plant/exact_hold.hpp"
#include "flm/plant/state_space.hpp"
#include "flm/plant/table1.hpp"
#include "reference_solution.hpp"

namespace {

using flm::plant::plant_parameters;
using flm::plant::test::ld;
using flm::plant::test::reference_plant;
using flm::plant::test::vector4;
namespace admitted = flm::plant::admitted;

constexpr double relative_bound = 1e-9; // the bound, relative to the state's scale

struct scenario {
    std::string name;
    plant_parameters p;
};

// Table 1 at its nominal values, each entry at each end of its range with the others nominal, and
// two corners: every entry at the end that makes the plant fastest (largest |A|: strong motor, light
// hub, stiff short light link) or slowest.
std::vector<scenario> range_ends() {
    std::vector<scenario> out{{"nominal", {}}};
    for (const auto& d : flm::plant::table1()) {
        for (const bool at_max : {false, true}) {
            scenario s{std::string(d.name) + (at_max ? "=max" : "=min"), {}};
            s.p.*d.value = at_max ? d.max : d.min;
            out.push_back(s);
        }
    }
    // Ends that raise the eigenvalues' magnitudes: damping (eta K_t K_m K_g^2 / (J_eq R_m) + B_eq / J_eq),
    // hub coupling K_s / J_eq and link stiffness K_s / J_link.
    const std::vector<std::string> up = {"B_eq", "eta_m", "eta_g", "K_m", "K_g", "K_t", "K_s"};
    scenario stiff{"stiffest corner", {}}, soft{"softest corner", {}};
    for (const auto& d : flm::plant::table1()) {
        const bool raises = std::find(up.begin(), up.end(), std::string(d.name)) != up.end();
        stiff.p.*d.value = raises ? d.max : d.min;
        soft.p.*d.value = raises ? d.min : d.max;
    }
    out.push_back(stiff);
    out.push_back(soft);
    return out;
}

std::string sci(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3e", v);
    return buf;
}

// One leg of a trajectory: `steps` communication steps of length h.
struct leg {
    double h;
    int steps;
};

// Drives a solver along the legs from x0 with inputs at the ends of their ranges, alternating sign
// (V_m every 7 steps, tau_d every 11), beside the reference. Returns the worst error of each component
// relative to that component's largest magnitude on the trajectory.
template <class Advance>
double worst_relative_error(const plant_parameters& p, const Eigen::Vector4d& x0,
                            const std::vector<leg>& legs, double V, double tau, Advance&& advance,
                            std::string& where) {
    const auto m = flm::plant::state_space(p);
    Eigen::Vector4d x = x0;
    vector4 ref = x0.cast<ld>();
    std::vector<Eigen::Vector4d> got{x}, want{x0};
    int k = 0;
    double t = 0.0;
    for (const leg& l : legs) {
        const reference_plant exact(m, l.h);
        for (int i = 0; i < l.steps; ++i, ++k) {
            const double V_k = (k / 7) % 2 == 0 ? V : -V;
            const double tau_k = (k / 11) % 2 == 0 ? tau : -tau;
            advance(t, l.h, V_k, tau_k, x);
            t += l.h;
            ref = exact.step(ref, V_k, tau_k);
            got.push_back(x);
            want.push_back(ref.cast<double>());
        }
    }
    Eigen::Vector4d scale = Eigen::Vector4d::Zero();
    for (const auto& w : want)
        scale = scale.cwiseMax(w.cwiseAbs());
    double worst = 0.0;
    for (std::size_t j = 0; j < got.size(); ++j) {
        for (int i = 0; i < 4; ++i) {
            if (scale(i) == 0.0) {
                if (got[j](i) != 0.0) {
                    worst = std::max(worst, 1.0);
                    where = "component " + std::to_string(i) + " should stay 0";
                }
                continue;
            }
            const double e = std::abs(got[j](i) - want[j](i)) / scale(i);
            if (e > worst) {
                worst = e;
                where = "component " + std::to_string(i) + " at sample " + std::to_string(j) + " (scale " +
                        sci(scale(i)) + ")";
            }
        }
    }
    return worst;
}

// The two extreme initial states: everything at its limit (signs mixed so the link is wound up against
// the hub), and at rest.
const Eigen::Vector4d extreme_state(admitted::angle, admitted::deflection, admitted::rate, -admitted::rate);

// Communication steps from 0.1 ms (the paper's) to 10 ms, then long steps for exact_hold.
const std::vector<leg> fine_legs = {{1e-4, 300}, {1e-3, 30}, {1e-2, 3}};
const std::vector<leg> long_legs = {{0.1, 2}, {1.0, 2}, {5.0, 1}};

void PrintTo(const scenario& s, std::ostream* os) {
    *os << s.name;
}

class plant_accuracy : public ::testing::TestWithParam<scenario> {};

double exact_hold_error(const plant_parameters& p, const Eigen::Vector4d& x0, const std::vector<leg>& legs,
                        double V, double tau, std::string& where) {
    flm::plant::exact_hold_stepper s(flm::plant::state_space(p));
    return worst_relative_error(
        p, x0, legs, V, tau,
        [&](double, double h, double u, double d, Eigen::Vector4d& x) { s.advance(h, u, d, x); }, where);
}

double cvode_error(const plant_parameters& p, const Eigen::Vector4d& x0, const std::vector<leg>& legs,
                   double V, double tau, std::string& where) {
    flm::plant::cvode_integrator c;
    c.reset(flm::plant::state_space(p), 0.0, x0);
    return worst_relative_error(
        p, x0, legs, V, tau,
        [&](double t, double h, double u, double d, Eigen::Vector4d& x) { c.advance(t + h, u, d, x); },
        where);
}

TEST_P(plant_accuracy, exact_hold_at_the_range_ends) {
    const scenario& s = GetParam();
    for (const auto& x0 : {extreme_state, Eigen::Vector4d::Zero().eval()}) {
        std::vector<leg> legs = fine_legs;
        legs.insert(legs.end(), long_legs.begin(), long_legs.end());
        std::string where;
        const double e = exact_hold_error(s.p, x0, legs, admitted::voltage, admitted::torque, where);
        RecordProperty(x0.isZero() ? "from_rest" : "from_extreme_state", sci(e));
        EXPECT_LE(e, relative_bound) << s.name << ", x0 = " << x0.transpose() << ": " << where;
    }
}

TEST_P(plant_accuracy, cvode_at_the_range_ends) {
    const scenario& s = GetParam();
    for (const auto& x0 : {extreme_state, Eigen::Vector4d::Zero().eval()}) {
        std::string where;
        const double e = cvode_error(s.p, x0, fine_legs, admitted::voltage, admitted::torque, where);
        RecordProperty(x0.isZero() ? "from_rest" : "from_extreme_state", sci(e));
        EXPECT_LE(e, relative_bound) << s.name << ", x0 = " << x0.transpose() << ": " << where;
    }
}

std::string test_name(const ::testing::TestParamInfo<scenario>& p) {
    std::string n = p.param.name;
    for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c)))
            c = '_';
    return n;
}

INSTANTIATE_TEST_SUITE_P(table1, plant_accuracy, ::testing::ValuesIn(range_ends()), test_name);

} // namespace
