#pragma once
// The call-sequence states of one instance as bit masks, in the manner of Reference-FMUs, and for
// each exported function the states that allow it: FMI 2.0 co-simulation (standard section 4.2.4,
// Fig. 8 and the table of allowed calls) and FMI 3.0 co-simulation (the common states of section
// 2.3 and Step Mode of chapter 4). "startAndEnd" is the absence of an instance.
//
// One set of states serves both standards: FMI 2.0's stepComplete is FMI 3.0's Step Mode, and
// step_failed (after a discarded step) is FMI 3.0's Step Mode after fmi3Discard. States the
// framework never enters are not represented: stepInProgress and stepCanceled (no asynchronous
// steps), Event Mode (hasEventMode="false"), Configuration and Reconfiguration Mode (no structural
// parameters), Intermediate Update Mode (providesIntermediateUpdate="false").

#include "flm/fmu/standard.hpp"

namespace flm::fmu::detail {

enum phase : unsigned {
    instantiated = 1U << 0,
    initialization_mode = 1U << 1,
    step_complete = 1U << 2,
    step_failed = 1U << 3,
    terminated = 1U << 4,
    error_state = 1U << 5,
    fatal_state = 1U << 6,
};
using phase_mask = unsigned;

/// The state's name in the standard the instance follows.
inline const char* phase_name(fmi_standard standard, unsigned p) {
    const bool v2 = standard == fmi_standard::fmi2;
    switch (p) {
    case instantiated:
        return "Instantiated";
    case initialization_mode:
        return "InitializationMode";
    case step_complete:
        return v2 ? "StepComplete" : "StepMode";
    case step_failed:
        return v2 ? "StepFailed" : "StepMode after fmi3Discard";
    case terminated:
        return "Terminated";
    case error_state:
        // FMI 3.0: an fmi3Error in the super state "FMU State Setable" leads to Terminated.
        return v2 ? "Error" : "Terminated (after fmi3Error)";
    case fatal_state:
        return "Fatal";
    default:
        return "unknown";
    }
}

inline constexpr phase_mask all_but_fatal =
    instantiated | initialization_mode | step_complete | step_failed | terminated | error_state;
/// For functions that are refused with a reason in every state (the capability is not provided).
inline constexpr phase_mask refused_everywhere = all_but_fatal;

// FMI 2.0: after fmi2Error only the getters, the FMU-state functions, fmi2Reset,
// fmi2SetDebugLogging and fmi2FreeInstance remain; after fmi2Fatal only fmi2FreeInstance.
namespace allowed {
inline constexpr phase_mask set_debug_logging = all_but_fatal;
inline constexpr phase_mask setup_experiment = instantiated;
inline constexpr phase_mask enter_initialization_mode = instantiated;
inline constexpr phase_mask exit_initialization_mode = initialization_mode;
inline constexpr phase_mask terminate = step_complete | step_failed;
inline constexpr phase_mask reset = all_but_fatal;
inline constexpr phase_mask get_values =
    initialization_mode | step_complete | step_failed | terminated | error_state;
inline constexpr phase_mask set_values = instantiated | initialization_mode | step_complete;
inline constexpr phase_mask fmu_state = all_but_fatal;
inline constexpr phase_mask directional_derivative = get_values;
inline constexpr phase_mask set_input_derivatives = instantiated | initialization_mode | step_complete;
inline constexpr phase_mask get_output_derivatives = step_complete | step_failed | terminated | error_state;
inline constexpr phase_mask do_step = step_complete;
inline constexpr phase_mask cancel_step = 0; // stepInProgress is never entered
inline constexpr phase_mask get_status = step_complete | step_failed | terminated;
} // namespace allowed

// FMI 3.0 co-simulation. The super state "FMU State Setable" (every state until fmi3Fatal) allows
// fmi3SetDebugLogging, fmi3Reset and the FMU-state functions; an fmi3Error there leads to
// Terminated, where the getters remain. Getters in Instantiated return the start values.
namespace allowed3 {
inline constexpr phase_mask set_debug_logging = all_but_fatal;
inline constexpr phase_mask enter_initialization_mode = instantiated;
inline constexpr phase_mask exit_initialization_mode = initialization_mode;
inline constexpr phase_mask terminate = step_complete | step_failed; // the super state Initialized
inline constexpr phase_mask reset = all_but_fatal;
inline constexpr phase_mask get_values =
    instantiated | initialization_mode | step_complete | step_failed | terminated | error_state;
inline constexpr phase_mask set_values = instantiated | initialization_mode | step_complete;
inline constexpr phase_mask fmu_state = all_but_fatal;
inline constexpr phase_mask do_step = step_complete;
} // namespace allowed3

} // namespace flm::fmu::detail
