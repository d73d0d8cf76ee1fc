#pragma once
// Our own transcription of the FMI 3.0 co-simulation state machine (standard: the common states
// of "State Machine and Semantics" and the Co-Simulation chapter's Step Mode), kept apart from the
// framework's masks on purpose: the suite checks the FMUs against the standard, not against
// themselves. Per state, the functions the standard allows there (before capability flags):
//   super state FMU State Setable (every state below): fmi3SetDebugLogging, fmi3Reset, the six
//     FMU-state functions; an fmi3Error there leads to Terminated;
//   Instantiated: fmi3Get* (start values), fmi3Set* (exact/approx variables and inputs),
//     fmi3EnterInitializationMode, fmi3EnterConfigurationMode (structural parameters only);
//   Initialization Mode: fmi3Get*, fmi3Set*, fmi3ExitInitializationMode, directional and adjoint
//     derivatives, clock intervals and shifts;
//   super state Initialized (Step Mode, Event Mode): fmi3Terminate;
//   Step Mode: fmi3Get*, fmi3Set* (inputs, tunable parameters), fmi3DoStep,
//     fmi3GetOutputDerivatives, derivatives, fmi3EnterEventMode (eventModeUsed only),
//     fmi3EnterConfigurationMode (tunable structural parameters only);
//   Event Mode only: fmi3EnterStepMode, fmi3UpdateDiscreteStates, fmi3EvaluateDiscreteStates,
//     fmi3GetClock/fmi3SetClock;
//   Configuration and Reconfiguration Mode only: fmi3ExitConfigurationMode;
//   Terminated: fmi3Get*, fmi3GetOutputDerivatives, derivatives.
// Tested columns: Instantiated, Initialization Mode, Step Mode, Terminated (after fmi3Terminate)
// and Terminated after an fmi3Error. Event Mode, (Re)Configuration Mode and Intermediate Update
// Mode are not reachable for an FMU with hasEventMode="false", no structural parameters and no
// intermediate update; Fatal is not reachable on purpose.

#include <set>
#include <string>

namespace flm::protocol {

enum class fmu3_state { instantiated, initialization_mode, step_mode, terminated, after_error };

inline const char* name_of(fmu3_state s) {
    switch (s) {
    case fmu3_state::instantiated:
        return "Instantiated";
    case fmu3_state::initialization_mode:
        return "InitializationMode";
    case fmu3_state::step_mode:
        return "StepMode";
    case fmu3_state::terminated:
        return "Terminated";
    case fmu3_state::after_error:
        return "Terminated(after fmi3Error)";
    }
    return "?";
}

using S3 = fmu3_state;
inline const std::set<fmu3_state> all_tested3 = {S3::instantiated, S3::initialization_mode, S3::step_mode,
                                                 S3::terminated, S3::after_error};

inline bool starts_with(const std::string& s, const char* prefix) {
    return s.rfind(prefix, 0) == 0;
}

/// States in which the FMI 3.0 standard allows `function` (for the tested columns).
inline std::set<fmu3_state> standard_allows3(const std::string& function) {
    const bool clock_fn = function == "fmi3GetClock" || function == "fmi3SetClock" ||
                          function.find("Interval") != std::string::npos ||
                          function.find("Shift") != std::string::npos;
    if (function == "fmi3SetDebugLogging" || function == "fmi3Reset" ||
        function.find("FMUState") != std::string::npos)
        return all_tested3;
    if (function == "fmi3EnterInitializationMode")
        return {S3::instantiated};
    if (function == "fmi3ExitInitializationMode")
        return {S3::initialization_mode};
    if (function == "fmi3Terminate")
        return {S3::step_mode};
    if (function == "fmi3DoStep")
        return {S3::step_mode};
    if (function == "fmi3EnterEventMode")
        return {S3::step_mode}; // with eventModeUsed only
    if (function == "fmi3EnterConfigurationMode")
        return {S3::instantiated, S3::step_mode}; // with (tunable) structural parameters only
    if (function == "fmi3ExitConfigurationMode" || function == "fmi3EnterStepMode" ||
        function == "fmi3UpdateDiscreteStates" || function == "fmi3EvaluateDiscreteStates" ||
        function == "fmi3GetClock" || function == "fmi3SetClock")
        return {}; // (Re)Configuration Mode or Event Mode only
    if (clock_fn)
        return {S3::initialization_mode}; // and Event Mode, not reachable here
    if (function == "fmi3GetDirectionalDerivative" || function == "fmi3GetAdjointDerivative")
        return {S3::initialization_mode, S3::step_mode, S3::terminated, S3::after_error};
    if (function == "fmi3GetOutputDerivatives")
        return {S3::step_mode, S3::terminated, S3::after_error};
    if (function == "fmi3GetNumberOfVariableDependencies" || function == "fmi3GetVariableDependencies")
        return all_tested3; // with providesPerElementDependencies only
    if (starts_with(function, "fmi3Get"))
        return {S3::instantiated, S3::initialization_mode, S3::step_mode, S3::terminated, S3::after_error};
    if (starts_with(function, "fmi3Set"))
        return {S3::instantiated, S3::initialization_mode, S3::step_mode};
    return {};
}

} // namespace flm::protocol
