#pragma once
// The `bench` subcommand of flm-cosim.

#include "flm/cli/subcommand.hpp"

namespace flm::cosim_app {

subcommand bench_command();

} // namespace flm::cosim_app
