#pragma once
// The `paper` subcommand of flm-cosim.

#include "flm/cli/subcommand.hpp"

namespace flm::cosim_app {

subcommand paper_command();

} // namespace flm::cosim_app
