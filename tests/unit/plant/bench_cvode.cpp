// Cost of one 0.1 ms communication step of the paper's loops through cvode_integrator, on the input
// trajectory of tests/bench/paper_loops.hpp (the same as fmu_step_bench's plant figures, so that the
// difference between the two is the FMI layer and the FMU's own work). Arguments:
//   loop:    0 = LQR (flm_lqr's gain at 50 cm), 1 = PD (Table 2)
//   method:  0 = Adams with fixed-point iteration (the FMU's), 1 = BDF with Newton and the dense solver
//   policy:  0 = every_step (CVodeReInit at every step, the FMU's), 1 = on_demand (history kept)
//   rtol:    -log10(rtol), e.g. 11 for 1e-11 (atol = rtol / 100)
//   stats:   1 = collect CVODE's counters (queries at every re-initialisation), 0 = not (the FMU's)
// Counters per communication step: CVODE internal steps, right-hand-side evaluations, re-initialisations.

#include <cmath>
#include <string>

#include <benchmark/benchmark.h>

#include "flm/plant/cvode_integrator.hpp"
#include "flm/plant/state_space.hpp"
#include "paper_loops.hpp"

namespace {

using flm::plant::cvode_integrator;
using flm::plant::cvode_method;
using flm::plant::reinit_policy;

void paper_loop_step(benchmark::State& state) {
    const auto& loop = state.range(0) == 0 ? flm::bench::lqr_loop : flm::bench::pd_loop;
    const auto method = state.range(1) == 0 ? cvode_method::adams : cvode_method::bdf;
    const auto policy = state.range(2) == 0 ? reinit_policy::every_step : reinit_policy::on_demand;
    const double rtol = std::pow(10.0, -static_cast<double>(state.range(3)));
    const bool collect = state.range(4) != 0;
    const auto m = flm::plant::state_space({});
    cvode_integrator integ(rtol, rtol * 1e-2, policy, method);
    integ.collect_statistics(collect);
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    integ.reset(m, 0.0, x);
    long k = 0;
    long advances = 0;
    for (auto _ : state) {
        if (k == flm::bench::steps_per_run) {
            k = 0;
            x.setZero();
            integ.reset(m, 0.0, x);
        }
        const double u = flm::bench::voltage(loop, x.data());
        try {
            integ.advance(static_cast<double>(k + 1) * flm::bench::step, u, 0.0, x);
        } catch (const flm::plant::integrator_error& e) {
            state.SkipWithError(e.flag_name().c_str());
            break;
        }
        ++k;
        ++advances;
        benchmark::DoNotOptimize(x.data());
    }
    const auto s = integ.stats();
    const double n = static_cast<double>(advances > 0 ? advances : 1);
    if (collect)
        state.counters["cvode_steps"] = static_cast<double>(s.num_steps) / n;
    state.counters["rhs_evals"] = static_cast<double>(s.num_rhs_evals) / n;
    state.counters["reinits"] = static_cast<double>(s.num_reinits) / n;
    state.SetLabel(std::string(loop.name) + (method == cvode_method::adams ? " adams" : " bdf") +
                   (policy == reinit_policy::every_step ? " every_step" : " on_demand") + " rtol 1e-" +
                   std::to_string(state.range(3)) + (collect ? " stats" : ""));
}

} // namespace

// The FMU's set-up (Adams, every_step, no statistics) on both loops at 1e-11 and 1e-12, the cost of
// collecting statistics, and BDF and on_demand for comparison.
BENCHMARK(paper_loop_step)
    ->ArgsProduct({{0, 1}, {0}, {0}, {11, 12}, {0, 1}})
    ->ArgsProduct({{0, 1}, {1}, {0}, {11}, {0}})
    ->ArgsProduct({{0}, {0}, {1}, {10}, {0}});
