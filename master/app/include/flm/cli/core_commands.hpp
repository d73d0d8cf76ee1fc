#pragma once
// The subcommands of the command-line library itself: run, simulate, info, and the --isolate child.

#include <span>

#include "flm/cli/subcommand.hpp"

namespace flm::cosim_app {

/// `run`, `simulate`, `info`, in help order.
std::span<const subcommand> core_commands();
/// `slave`: serves one FMU instance over a socket for --isolate (not for direct use).
subcommand slave_command();

} // namespace flm::cosim_app
