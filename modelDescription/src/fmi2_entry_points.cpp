// The FMI 2.0 co-simulation C API. Each function is one guarded call into the instance:
// NULL or foreign components, calls in the wrong state and every exception become statuses
// here, so nothing ever unwinds into the importer.

#include <string>
#include <type_traits>

#include <fmi2/fmi2Functions.h>

#include "call_state.hpp"
#include "flm/fmu/file_uri.hpp"
#include "instance.hpp"

using flm::fmu::fmi_standard;
using flm::fmu::detail::instance;
using flm::fmu::detail::status;
namespace allowed = flm::fmu::detail::allowed;

static_assert(std::is_same_v<fmi2ValueReference, unsigned>);
static_assert(std::is_same_v<fmi2Boolean, int> && std::is_same_v<fmi2Integer, int>);

namespace {

fmi2Status to_fmi2(status s) {
    return static_cast<fmi2Status>(s);
}

template <class Body>
fmi2Status guard(fmi2Component c, const char* fn, unsigned phases, Body&& body) noexcept {
    instance* self = instance::from(c, fmi_standard::fmi2);
    if (self == nullptr)
        return fmi2Error; // no logger to tell: the handle itself is bad
    return to_fmi2(self->call(fn, phases, [&] { return body(*self); }));
}

fmi2Status unsupported(fmi2Component c, const char* fn, unsigned phases, const char* why) noexcept {
    return guard(c, fn, phases, [&](instance&) -> status { throw flm::fmu::error(why); });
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
    if (functions == nullptr || functions->logger == nullptr)
        return nullptr;
    try {
        flm::fmu::detail::instance_request request;
        request.standard = fmi_standard::fmi2;
        request.function = "fmi2Instantiate";
        request.name = instanceName;
        request.token = fmuGUID;
        request.resource_dir = flm::fmu::local_path_of_file_uri(fmuResourceLocation); // "" for non-file URIs
        request.logging_on = loggingOn != fmi2False;
        const fmi2CallbackLogger logger = functions->logger;
        const fmi2ComponentEnvironment env = functions->componentEnvironment;
        const std::string shown = (instanceName != nullptr && *instanceName != '\0') ? instanceName : "?";
        request.log = [logger, env, shown](status s, const char* category, const char* message) {
            // The text is an argument, never the format: a '%' in it arrives as written.
            logger(env, shown.c_str(), to_fmi2(s), category, "%s", message);
        };
        if (fmuType != fmi2CoSimulation) {
            instance::refuse_instantiation(request, "fmuType " + std::to_string(static_cast<int>(fmuType)) +
                                                        " requested, but this FMU supports co-simulation "
                                                        "(fmi2CoSimulation = 1) only");
            return nullptr;
        }
        return instance::create(request);
    } catch (...) {
        return nullptr; // out of memory before a logger could be set up
    }
}

void fmi2FreeInstance(fmi2Component c) {
    delete instance::from(c, fmi_standard::fmi2);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    return guard(c, "fmi2SetDebugLogging", allowed::set_debug_logging, [&](instance& x) {
        return x.set_debug_logging(loggingOn != fmi2False, nCategories, categories);
    });
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    return guard(c, "fmi2SetupExperiment", allowed::setup_experiment, [&](instance& x) {
        return x.setup_experiment(toleranceDefined != fmi2False, tolerance, startTime,
                                  stopTimeDefined != fmi2False, stopTime);
    });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    return guard(c, "fmi2EnterInitializationMode", allowed::enter_initialization_mode,
                 [](instance& x) { return x.enter_initialization_mode(); });
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    return guard(c, "fmi2ExitInitializationMode", allowed::exit_initialization_mode,
                 [](instance& x) { return x.exit_initialization_mode(); });
}

fmi2Status fmi2Terminate(fmi2Component c) {
    return guard(c, "fmi2Terminate", allowed::terminate, [](instance& x) { return x.terminate(); });
}

fmi2Status fmi2Reset(fmi2Component c) {
    return guard(c, "fmi2Reset", allowed::reset, [](instance& x) { return x.reset(); });
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    return guard(c, "fmi2GetReal", allowed::get_values,
                 [&](instance& x) { return x.get_real("fmi2GetReal", vr, nvr, value); });
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    return guard(c, "fmi2GetInteger", allowed::get_values,
                 [&](instance& x) { return x.get_integer("fmi2GetInteger", vr, nvr, value); });
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    return guard(c, "fmi2GetBoolean", allowed::get_values,
                 [&](instance& x) { return x.get_boolean("fmi2GetBoolean", vr, nvr, value); });
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    return guard(c, "fmi2GetString", allowed::get_values,
                 [&](instance& x) { return x.get_string("fmi2GetString", vr, nvr, value); });
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    return guard(c, "fmi2SetReal", allowed::set_values,
                 [&](instance& x) { return x.set_real("fmi2SetReal", vr, nvr, value); });
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    return guard(c, "fmi2SetInteger", allowed::set_values,
                 [&](instance& x) { return x.set_integer("fmi2SetInteger", vr, nvr, value); });
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    return guard(c, "fmi2SetBoolean", allowed::set_values,
                 [&](instance& x) { return x.set_boolean("fmi2SetBoolean", vr, nvr, value); });
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    return guard(c, "fmi2SetString", allowed::set_values,
                 [&](instance& x) { return x.set_string("fmi2SetString", vr, nvr, value); });
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
    return guard(c, "fmi2GetFMUstate", allowed::fmu_state,
                 [&](instance& x) { return x.get_fmu_state("fmi2GetFMUstate", FMUstate); });
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    return guard(c, "fmi2SetFMUstate", allowed::fmu_state,
                 [&](instance& x) { return x.set_fmu_state("fmi2SetFMUstate", FMUstate); });
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
    return guard(c, "fmi2FreeFMUstate", allowed::fmu_state,
                 [&](instance& x) { return x.free_fmu_state("fmi2FreeFMUstate", FMUstate); });
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t* size) {
    return guard(c, "fmi2SerializedFMUstateSize", allowed::fmu_state, [&](instance& x) {
        return x.serialized_size("fmi2SerializedFMUstateSize", FMUstate, size);
    });
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size) {
    return guard(c, "fmi2SerializeFMUstate", allowed::fmu_state, [&](instance& x) {
        return x.serialize("fmi2SerializeFMUstate", FMUstate, serializedState, size);
    });
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate* FMUstate) {
    return guard(c, "fmi2DeSerializeFMUstate", allowed::fmu_state, [&](instance& x) {
        return x.deserialize("fmi2DeSerializeFMUstate", serializedState, size, FMUstate);
    });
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
    return guard(c, "fmi2DoStep", allowed::do_step,
                 [&](instance& x) { return x.do_step(currentCommunicationPoint, communicationStepSize); });
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    return unsupported(c, "fmi2CancelStep", flm::fmu::detail::refused_everywhere,
                       "no asynchronous step can be in progress (canRunAsynchronuously=\"false\")");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value) {
    return guard(c, "fmi2GetStatus", allowed::get_status, [&](instance& x) {
        if (value == nullptr)
            throw flm::fmu::error("fmi2GetStatus: value is NULL");
        if (s != fmi2DoStepStatus) {
            throw flm::fmu::error("fmi2GetStatus: status kind " + std::to_string(static_cast<int>(s)) +
                                  " is not provided (this FMU never returns fmi2Pending)");
        }
        *value = to_fmi2(x.last_step_status());
        return status::ok;
    });
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
    return guard(c, "fmi2GetRealStatus", allowed::get_status, [&](instance& x) {
        if (value == nullptr)
            throw flm::fmu::error("fmi2GetRealStatus: value is NULL");
        if (s != fmi2LastSuccessfulTime) {
            throw flm::fmu::error("fmi2GetRealStatus: only fmi2LastSuccessfulTime is provided, got kind " +
                                  std::to_string(static_cast<int>(s)));
        }
        *value = x.time();
        return status::ok;
    });
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
    return unsupported(c, "fmi2GetIntegerStatus", allowed::get_status, "no integer status kinds are defined");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
    return guard(c, "fmi2GetBooleanStatus", allowed::get_status, [&](instance&) {
        if (value == nullptr)
            throw flm::fmu::error("fmi2GetBooleanStatus: value is NULL");
        if (s != fmi2Terminated) {
            throw flm::fmu::error("fmi2GetBooleanStatus: only fmi2Terminated is provided, got kind " +
                                  std::to_string(static_cast<int>(s)));
        }
        *value = fmi2False; // the models never ask to end the simulation
        return status::ok;
    });
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
    return unsupported(c, "fmi2GetStringStatus", allowed::get_status,
                       "no string status is provided (fmi2PendingStatus needs an asynchronous step)");
}

} // extern "C"
