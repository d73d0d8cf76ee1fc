// CVODE's work on the paper's loops, for profiling (callgrind counts instructions repeatably on a
// shared machine; bench_cvode times the same thing): exactly one 5 s run at 0.1 ms of the LQR or PD
// loop of tests/bench/paper_loops.hpp through cvode_integrator with the FMU's set-up (Adams,
// re-initialised at every step), then the work per communication step.
//   cvode_profile [lqr|pd] [rtol=1e-11] [stats=0|1]
// stats=1 gathers CVODE's counters (internal steps, error-test failures), which costs queries at
// every re-initialisation; the FMU runs with stats=0.

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "flm/plant/cvode_integrator.hpp"
#include "flm/plant/state_space.hpp"
#include "paper_loops.hpp"

int main(int argc, char** argv) {
    const std::string which = argc > 1 ? argv[1] : "lqr";
    const double rtol = argc > 2 ? std::atof(argv[2]) : flm::plant::cvode_integrator::default_rtol;
    const bool collect = argc > 3 && std::string(argv[3]) == "1";
    if ((which != "lqr" && which != "pd") || !(rtol > 0.0)) {
        std::fprintf(stderr, "usage: cvode_profile [lqr|pd] [rtol] [stats 0|1]\n");
        return 2;
    }
    const auto& loop = which == "lqr" ? flm::bench::lqr_loop : flm::bench::pd_loop;
    try {
        flm::plant::cvode_integrator integ(rtol, rtol * 1e-2);
        integ.collect_statistics(collect);
        Eigen::Vector4d x = Eigen::Vector4d::Zero();
        integ.reset(flm::plant::state_space({}), 0.0, x);
        const std::clock_t start = std::clock(); // CPU time: the machine is shared
        for (long k = 0; k < flm::bench::steps_per_run; ++k) {
            const double u = flm::bench::voltage(loop, x.data());
            integ.advance(static_cast<double>(k + 1) * flm::bench::step, u, 0.0, x);
        }
        const double elapsed = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
        const auto s = integ.stats();
        const double n = static_cast<double>(flm::bench::steps_per_run);
        std::printf("%s rtol %.0e stats %d: theta(5 s) = %.9f rad; per 0.1 ms step: %.3f us CPU, "
                    "%.3f RHS evaluations, %.4f re-initialisations",
                    loop.name, rtol, collect ? 1 : 0, x(0), elapsed / n * 1e6,
                    static_cast<double>(s.num_rhs_evals) / n, static_cast<double>(s.num_reinits) / n);
        if (collect)
            std::printf(", %.3f internal steps, %.4f error-test failures",
                        static_cast<double>(s.num_steps) / n, static_cast<double>(s.num_err_test_fails) / n);
        std::printf("\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "cvode_profile: %s\n", e.what());
        return 1;
    }
    return 0;
}
