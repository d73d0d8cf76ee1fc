#include "subcommand.hpp"

namespace flm::cosim_app {

std::span<const subcommand> subcommands() {
    static const subcommand table[] = {
        {"run", "run a system (.ssd or .ssp) of co-simulation FMUs", run_run},
        {"simulate", "simulate one co-simulation FMU alone (like fmusim)", run_simulate},
        {"info", "print an FMU's attributes, capabilities, variables and default experiment", run_info},
    };
    return table;
}

} // namespace flm::cosim_app
