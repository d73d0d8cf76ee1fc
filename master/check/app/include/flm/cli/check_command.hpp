#pragma once
// The `check` subcommand of flm-cosim.

#include "flm/cli/subcommand.hpp"

namespace flm::cosim_app {

subcommand check_command();

} // namespace flm::cosim_app
