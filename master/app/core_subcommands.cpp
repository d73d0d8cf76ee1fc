#include "flm/cli/core_commands.hpp"

namespace flm::cosim_app {

int run_info(const std::vector<std::string>& args);     // cmd_info.cpp
int run_simulate(const std::vector<std::string>& args); // cmd_simulate.cpp
int run_run(const std::vector<std::string>& args);      // cmd_run.cpp
int run_slave(const std::vector<std::string>& args);    // cmd_slave.cpp

std::span<const subcommand> core_commands() {
    static const subcommand table[] = {
        {"run", "run a system (.ssd or .ssp) of co-simulation FMUs", run_run},
        {"simulate", "simulate one co-simulation FMU alone (like fmusim)", run_simulate},
        {"info", "print an FMU's attributes, capabilities, variables and default experiment", run_info},
    };
    return table;
}

subcommand slave_command() {
    return {"slave", "serve one FMU instance over a pipe (used by --isolate; not for direct use)", run_slave};
}

} // namespace flm::cosim_app
