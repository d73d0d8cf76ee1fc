#include "subcommand.hpp"

namespace flm::cosim_app {

std::span<const subcommand> subcommands() {
    static const subcommand table[] = {
        {"run", "run a system (.ssd or .ssp) of co-simulation FMUs", run_run},
        {"simulate", "simulate one co-simulation FMU alone (like fmusim)", run_simulate},
        {"info", "print an FMU's attributes, capabilities, variables and default experiment", run_info},
#ifdef FLM_HAVE_CHECK
        {"check", "validate an FMU against the FMI 2.0 co-simulation rules (exit 5 on violations)",
         run_check},
#endif
#ifdef FLM_HAVE_PAPER
        {"paper", "run the paper's study: 24 scenarios, metrics, report and figures", run_paper},
#endif
#ifdef FLM_HAVE_SWEEP
        {"sweep", "run one system many times over varied parameters (grid or random samples, shards)",
         run_sweep},
        {"merge", "join the sweep.csv files of shards, checking for missing and duplicate runs", run_merge},
#endif
#ifdef FLM_HAVE_BENCH
        {"bench", "measure the master's overhead, the FMUs' steps and the paper suite", run_bench},
#endif
#ifdef FLM_HAVE_SLAVE
        {"slave", "serve one FMU instance over a pipe (used by --isolate; not for direct use)", run_slave},
#endif
    };
    return table;
}

} // namespace flm::cosim_app
