#pragma once
// A flm-cosim subcommand: name, one-line summary and entry function. Each command library exports
// the subcommands it implements through a header of its own (flm/cli/core_commands.hpp here,
// flm/cli/check_command.hpp, flm/cli/paper_command.hpp, ...); the executable's main.cpp lists them
// in the order `flm-cosim --help` shows. Nothing registers itself behind the linker's back.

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

} // namespace flm::cosim_app
