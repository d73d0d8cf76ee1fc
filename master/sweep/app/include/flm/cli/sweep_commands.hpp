#pragma once
// The `sweep` and `merge` subcommands of flm-cosim.

#include <span>

#include "flm/cli/subcommand.hpp"

namespace flm::cosim_app {

/// `sweep`, `merge`, in help order.
std::span<const subcommand> sweep_commands();

} // namespace flm::cosim_app
