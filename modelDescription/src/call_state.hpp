#pragma once
// The FMI 2.0 co-simulation call sequence (standard section 4.2.4, Fig. 8 and the table of
// allowed calls) as bit masks, in the manner of Reference-FMUs. "startAndEnd" is the absence
// of an instance; stepInProgress and stepCanceled are never entered (no asynchronous steps).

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

inline const char* phase_name(unsigned p) {
    switch (p) {
    case instantiated:
        return "Instantiated";
    case initialization_mode:
        return "InitializationMode";
    case step_complete:
        return "StepComplete";
    case step_failed:
        return "StepFailed";
    case terminated:
        return "Terminated";
    case error_state:
        return "Error";
    case fatal_state:
        return "Fatal";
    default:
        return "unknown";
    }
}

// Which phases allow each function. After fmi2Error only the getters, the FMU-state
// functions, fmi2Reset, fmi2SetDebugLogging and fmi2FreeInstance remain; after fmi2Fatal
// only fmi2FreeInstance.
namespace allowed {
inline constexpr phase_mask all_but_fatal =
    instantiated | initialization_mode | step_complete | step_failed | terminated | error_state;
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

} // namespace flm::fmu::detail
