// Cost of one communication step of the LQR closed loop (Eq. 7 gain) through cvode_integrator.
// Arguments: h in microseconds; policy (0 = every_step, 1 = on_demand); tolerances (0 = the defaults,
// 1 = rtol 1e-10 / atol 1e-12, where on_demand survives the input jumps; see the unit test); method
// (0 = Adams with fixed-point iteration, the default; 1 = BDF with Newton and the dense solver).

#include <algorithm>
#include <string>

#include <benchmark/benchmark.h>

#include "flm/plant/cvode_integrator.hpp"
#include "flm/plant/state_space.hpp"

namespace {

using flm::plant::cvode_integrator;
using flm::plant::cvode_method;
using flm::plant::reinit_policy;

void closed_loop_advance(benchmark::State& state) {
    const double h = static_cast<double>(state.range(0)) * 1e-6;
    const auto policy = state.range(1) == 0 ? reinit_policy::every_step : reinit_policy::on_demand;
    const bool defaults = state.range(2) == 0;
    const auto method = state.range(3) == 0 ? cvode_method::adams : cvode_method::bdf;
    const auto m = flm::plant::state_space({});
    const Eigen::RowVector4d K(17.3205, -7.8755, 0.8283, 0.3299);
    cvode_integrator integ(defaults ? cvode_integrator::default_rtol : 1e-10,
                           defaults ? cvode_integrator::default_atol : 1e-12, policy, method);
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    integ.reset(m, 0.0, x);
    const long per_run = static_cast<long>(5.0 / h + 0.5);
    long k = 0;
    long advances = 0;
    for (auto _ : state) {
        // Restart every 5 s of simulated time so the run stays on the paper's transient.
        if (k == per_run) {
            k = 0;
            x.setZero();
            integ.reset(m, 0.0, x);
        }
        const double u = K(0) * 1.0 - K.dot(x);
        try {
            integ.advance(static_cast<double>(k + 1) * h, u, 0.0, x);
        } catch (const flm::plant::integrator_error& e) {
            state.SkipWithError(e.flag_name().c_str());
            break;
        }
        ++k;
        ++advances;
        benchmark::DoNotOptimize(x.data());
    }
    const auto s = integ.stats();
    state.counters["cvode_steps_per_advance"] =
        static_cast<double>(s.num_steps) / static_cast<double>(std::max<long>(advances, 1));
    state.SetLabel(std::string(method == cvode_method::adams ? "adams " : "bdf ") +
                   (policy == reinit_policy::every_step ? "every_step" : "on_demand") +
                   (defaults ? " default tol" : " rtol 1e-10"));
}

} // namespace

BENCHMARK(closed_loop_advance)->ArgsProduct({{100, 1000}, {0, 1}, {0, 1}, {0, 1}});
