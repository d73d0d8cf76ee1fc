// The FMI 2.0 co-simulation C API. Each function is one guarded call into the instance:
// NULL or foreign components, calls in the wrong state and every exception become statuses
// here, so nothing ever unwinds into the importer.

#include <fmi2/fmi2Functions.h>

#include "call_state.hpp"
#include "instance.hpp"

using flm::fmu::detail::instance;
namespace allowed = flm::fmu::detail::allowed;

namespace {

template <class Body>
fmi2Status guard(fmi2Component c, const char* fn, unsigned phases, Body&& body) noexcept {
    instance* self = instance::from(c);
    if (self == nullptr)
        return fmi2Error; // no logger to tell: the handle itself is bad
    return self->call(fn, phases, body);
}

fmi2Status unsupported(fmi2Component c, const char* fn, unsigned phases, const char* why) noexcept {
    return guard(c, fn, phases, [&]() -> fmi2Status { throw flm::fmu::error(why); });
}

} // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) {
    return fmi2TypesPlatform;
}
const char* fmi2GetVersion(void) {
    return "2.0";
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)visible; // there is no window to show
    return instance::create(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions, loggingOn);
}

void fmi2FreeInstance(fmi2Component c) {
    delete instance::from(c);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    return guard(c, "fmi2SetDebugLogging", allowed::set_debug_logging,
                 [&] { return instance::from(c)->set_debug_logging(loggingOn, nCategories, categories); });
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    return guard(c, "fmi2SetupExperiment", allowed::setup_experiment, [&] {
        return instance::from(c)->setup_experiment(toleranceDefined, tolerance, startTime, stopTimeDefined,
                                                   stopTime);
    });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    return guard(c, "fmi2EnterInitializationMode", allowed::enter_initialization_mode,
                 [&] { return instance::from(c)->enter_initialization_mode(); });
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    return guard(c, "fmi2ExitInitializationMode", allowed::exit_initialization_mode,
                 [&] { return instance::from(c)->exit_initialization_mode(); });
}

fmi2Status fmi2Terminate(fmi2Component c) {
    return guard(c, "fmi2Terminate", allowed::terminate, [&] { return instance::from(c)->terminate(); });
}

fmi2Status fmi2Reset(fmi2Component c) {
    return guard(c, "fmi2Reset", allowed::reset, [&] { return instance::from(c)->reset(); });
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    return guard(c, "fmi2GetReal", allowed::get_values,
                 [&] { return instance::from(c)->get_real(vr, nvr, value); });
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    return guard(c, "fmi2GetInteger", allowed::get_values,
                 [&] { return instance::from(c)->get_integer(vr, nvr, value); });
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    return guard(c, "fmi2GetBoolean", allowed::get_values,
                 [&] { return instance::from(c)->get_boolean(vr, nvr, value); });
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    return guard(c, "fmi2GetString", allowed::get_values,
                 [&] { return instance::from(c)->get_string(vr, nvr, value); });
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    return guard(c, "fmi2SetReal", allowed::set_values,
                 [&] { return instance::from(c)->set_real(vr, nvr, value); });
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    return guard(c, "fmi2SetInteger", allowed::set_values,
                 [&] { return instance::from(c)->set_integer(vr, nvr, value); });
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    return guard(c, "fmi2SetBoolean", allowed::set_values,
                 [&] { return instance::from(c)->set_boolean(vr, nvr, value); });
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    return guard(c, "fmi2SetString", allowed::set_values,
                 [&] { return instance::from(c)->set_string(vr, nvr, value); });
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
    return guard(c, "fmi2GetFMUstate", allowed::fmu_state,
                 [&] { return instance::from(c)->get_fmu_state(FMUstate); });
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    return guard(c, "fmi2SetFMUstate", allowed::fmu_state,
                 [&] { return instance::from(c)->set_fmu_state(FMUstate); });
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
    return guard(c, "fmi2FreeFMUstate", allowed::fmu_state,
                 [&] { return instance::from(c)->free_fmu_state(FMUstate); });
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t* size) {
    return guard(c, "fmi2SerializedFMUstateSize", allowed::fmu_state,
                 [&] { return instance::from(c)->serialized_size(FMUstate, size); });
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size) {
    return guard(c, "fmi2SerializeFMUstate", allowed::fmu_state,
                 [&] { return instance::from(c)->serialize(FMUstate, serializedState, size); });
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate* FMUstate) {
    return guard(c, "fmi2DeSerializeFMUstate", allowed::fmu_state,
                 [&] { return instance::from(c)->deserialize(serializedState, size, FMUstate); });
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2ValueReference[], size_t, const fmi2Real[], fmi2Real[]) {
    return unsupported(c, "fmi2GetDirectionalDerivative", allowed::directional_derivative,
                       "directional derivatives are not provided (providesDirectionalDerivative=\"false\")");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t,
                                       const fmi2Integer[], const fmi2Real[]) {
    return unsupported(c, "fmi2SetRealInputDerivatives", allowed::set_input_derivatives,
                       "input derivatives are not supported (canInterpolateInputs=\"false\")");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2Integer[], fmi2Real[]) {
    return unsupported(c, "fmi2GetRealOutputDerivatives", allowed::get_output_derivatives,
                       "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint; // states are cheap to keep; the hint changes nothing
    return guard(c, "fmi2DoStep", allowed::do_step, [&] {
        return instance::from(c)->do_step(currentCommunicationPoint, communicationStepSize);
    });
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    return unsupported(c, "fmi2CancelStep", flm::fmu::detail::allowed::all_but_fatal,
                       "no asynchronous step can be in progress (canRunAsynchronuously=\"false\")");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value) {
    return guard(c, "fmi2GetStatus", allowed::get_status,
                 [&] { return instance::from(c)->get_status(s, value); });
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
    return guard(c, "fmi2GetRealStatus", allowed::get_status,
                 [&] { return instance::from(c)->get_real_status(s, value); });
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
    return unsupported(c, "fmi2GetIntegerStatus", allowed::get_status, "no integer status kinds are defined");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
    return guard(c, "fmi2GetBooleanStatus", allowed::get_status,
                 [&] { return instance::from(c)->get_boolean_status(s, value); });
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
    return unsupported(c, "fmi2GetStringStatus", allowed::get_status,
                       "no string status is provided (fmi2PendingStatus needs an asynchronous step)");
}

} // extern "C"
