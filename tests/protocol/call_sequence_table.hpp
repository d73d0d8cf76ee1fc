#pragma once
// Our own transcription of the FMI 2.0 co-simulation call-sequence table (standard section
// 4.2.4, "allowed function calls" per state), kept apart from the framework's masks on purpose:
// the suite checks the FMUs against the standard, not against themselves.
// Columns tested: Instantiated, InitializationMode, StepComplete, Terminated, Error.
// (StepInProgress/StepFailed/StepCanceled are not reachable with synchronous FMUs that never
// return fmi2Discard; Fatal is not reachable on purpose.)

#include <set>
#include <string>

namespace flm::protocol {

enum class fmu_state { instantiated, initialization_mode, step_complete, terminated, error };

inline const char* name_of(fmu_state s) {
    switch (s) {
    case fmu_state::instantiated:
        return "Instantiated";
    case fmu_state::initialization_mode:
        return "InitializationMode";
    case fmu_state::step_complete:
        return "StepComplete";
    case fmu_state::terminated:
        return "Terminated";
    case fmu_state::error:
        return "Error";
    }
    return "?";
}

using S = fmu_state;
inline const std::set<fmu_state> all_tested = {S::instantiated, S::initialization_mode, S::step_complete,
                                               S::terminated, S::error};

/// States in which the standard allows `function` (for the tested columns).
inline std::set<fmu_state> standard_allows(const std::string& function) {
    if (function == "fmi2SetDebugLogging")
        return all_tested;
    if (function == "fmi2SetupExperiment" || function == "fmi2EnterInitializationMode")
        return {S::instantiated};
    if (function == "fmi2ExitInitializationMode")
        return {S::initialization_mode};
    if (function == "fmi2Terminate")
        return {S::step_complete};
    if (function == "fmi2Reset")
        return all_tested;
    if (function.rfind("fmi2Get", 0) == 0 && (function == "fmi2GetReal" || function == "fmi2GetInteger" ||
                                              function == "fmi2GetBoolean" || function == "fmi2GetString")) {
        return {S::initialization_mode, S::step_complete, S::terminated, S::error};
    }
    if (function == "fmi2SetReal" || function == "fmi2SetInteger" || function == "fmi2SetBoolean" ||
        function == "fmi2SetString") {
        return {S::instantiated, S::initialization_mode, S::step_complete};
    }
    if (function == "fmi2GetFMUstate" || function == "fmi2SetFMUstate" || function == "fmi2FreeFMUstate" ||
        function == "fmi2SerializedFMUstateSize" || function == "fmi2SerializeFMUstate" ||
        function == "fmi2DeSerializeFMUstate") {
        return all_tested;
    }
    if (function == "fmi2GetDirectionalDerivative") {
        return {S::initialization_mode, S::step_complete, S::terminated, S::error};
    }
    if (function == "fmi2SetRealInputDerivatives")
        return {S::instantiated, S::initialization_mode, S::step_complete};
    if (function == "fmi2GetRealOutputDerivatives")
        return {S::step_complete, S::terminated, S::error};
    if (function == "fmi2DoStep")
        return {S::step_complete};
    if (function == "fmi2CancelStep")
        return {}; // StepInProgress only
    if (function == "fmi2GetStatus" || function == "fmi2GetRealStatus" ||
        function == "fmi2GetIntegerStatus" || function == "fmi2GetBooleanStatus" ||
        function == "fmi2GetStringStatus") {
        return {S::step_complete, S::terminated};
    }
    return {};
}

} // namespace flm::protocol
