#pragma once
// The flm-cosim subcommand table. A later issue adds a subcommand by writing its run function
// and adding one line to the table in subcommands.cpp.

#include <span>
#include <string>
#include <vector>

namespace flm::cosim_app {

struct subcommand {
    const char* name;
    const char* summary;
    /// Runs with the arguments after the subcommand name; returns the exit code, or throws
    /// flm::master::error (mapped to an exit code in main).
    int (*run)(const std::vector<std::string>& args);
};

/// All subcommands, in the order `flm-cosim --help` lists them.
std::span<const subcommand> subcommands();

int run_info(const std::vector<std::string>& args);
int run_simulate(const std::vector<std::string>& args);
int run_run(const std::vector<std::string>& args);
// Subcommands that live in their own libraries (master/check, master/paper); each library's CMake
// links itself into flm-cosim and defines FLM_HAVE_<NAME> on it.
int run_check(const std::vector<std::string>& args);
int run_paper(const std::vector<std::string>& args);
int run_sweep(const std::vector<std::string>& args); // master/sweep (FLM_HAVE_SWEEP)
int run_merge(const std::vector<std::string>& args); // master/sweep (FLM_HAVE_SWEEP)
int run_bench(const std::vector<std::string>& args); // master/bench (FLM_HAVE_BENCH)
int run_slave(const std::vector<std::string>& args); // isolation child (FLM_HAVE_SLAVE)

} // namespace flm::cosim_app
