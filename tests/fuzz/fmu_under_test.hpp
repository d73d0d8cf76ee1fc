#pragma once
// The framework FMU the state entry and the seed generator link (the plant's objects and the
// framework's fmi2 entry points, see CMakeLists.txt): its GUID and variables from its own code,
// and callbacks whose logger formats every message (so a bad format reaches the sanitizers).

#include <string>
#include <vector>

#include <fmi2/fmi2Functions.h>

namespace flm::fuzz {

struct fmu_facts {
    std::string guid;
    std::vector<fmi2ValueReference> reals; ///< every Real variable
};

/// Computed once from describe_model() and create_model(), as the FMU's build does.
const fmu_facts& facts();

/// Logger that formats the message and drops it; no memory callbacks (not used, FMI 2.0 allows
/// canNotUseMemoryManagementFunctions).
fmi2CallbackFunctions callbacks();

/// Instantiated, set up at t = 0 and initialised: in stepping mode. Aborts if that fails.
fmi2Component instantiate_initialised();

} // namespace flm::fuzz
