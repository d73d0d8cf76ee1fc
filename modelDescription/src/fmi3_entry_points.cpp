// The FMI 3.0 co-simulation C API, served by the same instances, guard and state machine as the
// FMI 2.0 one. What this framework does not offer (Model Exchange, Scheduled Execution, Event
// Mode, clocks, structural parameters, intermediate update, early return, derivatives) is
// refused with fmi3Error and a message naming the capability flag of modelDescription.xml.

#include <fmi3/fmi3Functions.h>
#include <string>
#include <type_traits>

#include "call_state.hpp"
#include "instance.hpp"

using flm::fmu::fmi_standard;
using flm::fmu::detail::instance;
using flm::fmu::detail::status;
namespace allowed = flm::fmu::detail::allowed3;
using flm::fmu::detail::refused_everywhere;

static_assert(std::is_same_v<fmi3ValueReference, unsigned>);
static_assert(std::is_same_v<fmi3Int32, int>);

namespace {

fmi3Status to_fmi3(status s) {
    return static_cast<fmi3Status>(s);
}

template <class Body>
fmi3Status guard(fmi3Instance c, const char* fn, unsigned phases, Body&& body) noexcept {
    instance* self = instance::from(c, fmi_standard::fmi3);
    if (self == nullptr)
        return fmi3Error; // no logger to tell: the handle itself is bad
    return to_fmi3(self->call(fn, phases, [&] { return body(*self); }));
}

fmi3Status unsupported(fmi3Instance c, const char* fn, const char* why) noexcept {
    return guard(c, fn, refused_everywhere, [&](instance&) -> status { throw flm::fmu::error(why); });
}

/// Every variable here is a scalar: one value per value reference.
void check_scalars(const char* fn, size_t nValueReferences, size_t nValues) {
    if (nValues != nValueReferences) {
        throw flm::fmu::error(std::string(fn) + ": nValues = " + std::to_string(nValues) +
                              " but nValueReferences = " + std::to_string(nValueReferences) +
                              " (this FMU has scalar variables only)");
    }
}

fmi3Instance refuse_interface(fmi3String instanceName, fmi3InstanceEnvironment env,
                              fmi3LogMessageCallback log_message, const char* fn,
                              const char* interface) noexcept {
    if (log_message != nullptr) {
        try {
            const std::string text = std::string(fn) + ": " + (instanceName ? instanceName : "?") +
                                     ": this FMU supports Co-Simulation only (no <" + interface +
                                     "> in modelDescription.xml); use fmi3InstantiateCoSimulation";
            log_message(env, fmi3Error, "logStatusError", text.c_str());
        } catch (...) {
            log_message(env, fmi3Error, "logStatusError", "this FMU supports Co-Simulation only");
        }
    }
    return nullptr;
}

constexpr const char* no_event_mode = "Event Mode is not provided (hasEventMode=\"false\")";
constexpr const char* no_clocks = "this FMU has no clocks";
constexpr const char* no_structural =
    "this FMU has no structural parameters, so Configuration Mode must not be entered (FMI 3.0)";

} // namespace

// The getters and setters of one type that this FMU's variables have.
#define FLM_FMI3_ACCESSORS(T, method, ctype)                                                                 \
    fmi3Status fmi3Get##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, ctype values[],         \
                          size_t nValues) {                                                                  \
        return guard(c, "fmi3Get" #T, allowed::get_values, [&](instance& x) {                                \
            check_scalars("fmi3Get" #T, nvr, nValues);                                                       \
            return x.get_##method("fmi3Get" #T, vr, nvr, values);                                            \
        });                                                                                                  \
    }                                                                                                        \
    fmi3Status fmi3Set##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const ctype values[],   \
                          size_t nValues) {                                                                  \
        return guard(c, "fmi3Set" #T, allowed::set_values, [&](instance& x) {                                \
            check_scalars("fmi3Set" #T, nvr, nValues);                                                       \
            return x.set_##method("fmi3Set" #T, vr, nvr, values);                                            \
        });                                                                                                  \
    }

// The getters and setters of a type no variable has: OK with no value references, else an error.
#define FLM_FMI3_ABSENT(T)                                                                                   \
    fmi3Status fmi3Get##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3##T[],              \
                          size_t nValues) {                                                                  \
        return guard(c, "fmi3Get" #T, allowed::get_values, [&](instance& x) {                                \
            check_scalars("fmi3Get" #T, nvr, nValues);                                                       \
            return x.no_variable_of_type("fmi3Get" #T, vr, nvr, #T);                                         \
        });                                                                                                  \
    }                                                                                                        \
    fmi3Status fmi3Set##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3##T[],        \
                          size_t nValues) {                                                                  \
        return guard(c, "fmi3Set" #T, allowed::set_values, [&](instance& x) {                                \
            check_scalars("fmi3Set" #T, nvr, nValues);                                                       \
            return x.no_variable_of_type("fmi3Set" #T, vr, nvr, #T);                                         \
        });                                                                                                  \
    }

extern "C" {

const char* fmi3GetVersion(void) {
    return fmi3Version;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)visible;            // there is no window to show
    (void)earlyReturnAllowed; // fmi3DoStep never returns early (mightReturnEarlyFromDoStep="false")
    (void)intermediateUpdate; // never called (providesIntermediateUpdate="false")
    (void)requiredIntermediateVariables;
    try {
        flm::fmu::detail::instance_request request;
        request.standard = fmi_standard::fmi3;
        request.function = "fmi3InstantiateCoSimulation";
        request.name = instanceName;
        request.token = instantiationToken;
        request.resource_dir = resourcePath != nullptr ? resourcePath : "";
        request.logging_on = loggingOn;
        if (logMessage != nullptr) {
            request.log = [logMessage, instanceEnvironment](status s, const char* category,
                                                            const char* message) {
                logMessage(instanceEnvironment, to_fmi3(s), category, message);
            };
        }
        if (eventModeUsed) {
            instance::refuse_instantiation(request,
                                           std::string("eventModeUsed = true, but ") + no_event_mode);
            return nullptr;
        }
        if (nRequiredIntermediateVariables != 0) {
            instance::refuse_instantiation(
                request,
                std::to_string(nRequiredIntermediateVariables) +
                    " required intermediate variables, but no variable has intermediateUpdate=\"true\" "
                    "(providesIntermediateUpdate=\"false\")");
            return nullptr;
        }
        return instance::create(request);
    } catch (...) {
        return nullptr; // out of memory before a logger could be set up
    }
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String, fmi3String, fmi3Boolean,
                                          fmi3Boolean, fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    return refuse_interface(instanceName, instanceEnvironment, logMessage, "fmi3InstantiateModelExchange",
                            "ModelExchange");
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String, fmi3String, fmi3Boolean,
                                               fmi3Boolean, fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback,
                                               fmi3LockPreemptionCallback, fmi3UnlockPreemptionCallback) {
    return refuse_interface(instanceName, instanceEnvironment, logMessage,
                            "fmi3InstantiateScheduledExecution", "ScheduledExecution");
}

void fmi3FreeInstance(fmi3Instance c) {
    delete instance::from(c, fmi_standard::fmi3);
}

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    return guard(c, "fmi3SetDebugLogging", allowed::set_debug_logging,
                 [&](instance& x) { return x.set_debug_logging(loggingOn, nCategories, categories); });
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined,
                                       fmi3Float64 stopTime) {
    return guard(c, "fmi3EnterInitializationMode", allowed::enter_initialization_mode, [&](instance& x) {
        x.setup_experiment(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime);
        return x.enter_initialization_mode();
    });
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    return guard(c, "fmi3ExitInitializationMode", allowed::exit_initialization_mode,
                 [](instance& x) { return x.exit_initialization_mode(); });
}

fmi3Status fmi3EnterEventMode(fmi3Instance c) {
    return unsupported(c, "fmi3EnterEventMode", no_event_mode);
}

fmi3Status fmi3Terminate(fmi3Instance c) {
    return guard(c, "fmi3Terminate", allowed::terminate, [](instance& x) { return x.terminate(); });
}

fmi3Status fmi3Reset(fmi3Instance c) {
    return guard(c, "fmi3Reset", allowed::reset, [](instance& x) { return x.reset(); });
}

FLM_FMI3_ACCESSORS(Float64, real, fmi3Float64)
FLM_FMI3_ACCESSORS(Int32, integer, fmi3Int32)
FLM_FMI3_ACCESSORS(Boolean, boolean, fmi3Boolean)
FLM_FMI3_ACCESSORS(String, string, fmi3String)
FLM_FMI3_ABSENT(Float32)
FLM_FMI3_ABSENT(Int8)
FLM_FMI3_ABSENT(UInt8)
FLM_FMI3_ABSENT(Int16)
FLM_FMI3_ABSENT(UInt16)
FLM_FMI3_ABSENT(UInt32)
FLM_FMI3_ABSENT(Int64)
FLM_FMI3_ABSENT(UInt64)

fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, size_t[], fmi3Binary[],
                         size_t nValues) {
    return guard(c, "fmi3GetBinary", allowed::get_values, [&](instance& x) {
        check_scalars("fmi3GetBinary", nvr, nValues);
        return x.no_variable_of_type("fmi3GetBinary", vr, nvr, "Binary");
    });
}
fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const size_t[],
                         const fmi3Binary[], size_t nValues) {
    return guard(c, "fmi3SetBinary", allowed::set_values, [&](instance& x) {
        check_scalars("fmi3SetBinary", nvr, nValues);
        return x.no_variable_of_type("fmi3SetBinary", vr, nvr, "Binary");
    });
}
fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference[], size_t, fmi3Clock[]) {
    return unsupported(c, "fmi3GetClock", no_clocks);
}
fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3Clock[]) {
    return unsupported(c, "fmi3SetClock", no_clocks);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference, size_t*) {
    return unsupported(c, "fmi3GetNumberOfVariableDependencies",
                       "per-element dependencies are not provided (providesPerElementDependencies=\"false\"; "
                       "see <ModelStructure> in modelDescription.xml)");
}
fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference, size_t[], fmi3ValueReference[],
                                       size_t[], fmi3DependencyKind[], size_t) {
    return unsupported(c, "fmi3GetVariableDependencies",
                       "per-element dependencies are not provided (providesPerElementDependencies=\"false\"; "
                       "see <ModelStructure> in modelDescription.xml)");
}

fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState* FMUState) {
    return guard(c, "fmi3GetFMUState", allowed::fmu_state,
                 [&](instance& x) { return x.get_fmu_state("fmi3GetFMUState", FMUState); });
}
fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState FMUState) {
    return guard(c, "fmi3SetFMUState", allowed::fmu_state,
                 [&](instance& x) { return x.set_fmu_state("fmi3SetFMUState", FMUState); });
}
fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState* FMUState) {
    return guard(c, "fmi3FreeFMUState", allowed::fmu_state,
                 [&](instance& x) { return x.free_fmu_state("fmi3FreeFMUState", FMUState); });
}
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState FMUState, size_t* size) {
    return guard(c, "fmi3SerializedFMUStateSize", allowed::fmu_state, [&](instance& x) {
        return x.serialized_size("fmi3SerializedFMUStateSize", FMUState, size);
    });
}
fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size) {
    return guard(c, "fmi3SerializeFMUState", allowed::fmu_state, [&](instance& x) {
        return x.serialize("fmi3SerializeFMUState", FMUState, serializedState, size);
    });
}
fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState* FMUState) {
    return guard(c, "fmi3DeserializeFMUState", allowed::fmu_state, [&](instance& x) {
        return x.deserialize("fmi3DeserializeFMUState", serializedState, size, FMUState);
    });
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference[], size_t,
                                        const fmi3ValueReference[], size_t, const fmi3Float64[], size_t,
                                        fmi3Float64[], size_t) {
    return unsupported(c, "fmi3GetDirectionalDerivative",
                       "directional derivatives are not provided (providesDirectionalDerivatives=\"false\")");
}
fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference[], size_t,
                                    const fmi3ValueReference[], size_t, const fmi3Float64[], size_t,
                                    fmi3Float64[], size_t) {
    return unsupported(c, "fmi3GetAdjointDerivative",
                       "adjoint derivatives are not provided (providesAdjointDerivatives=\"false\")");
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) {
    return unsupported(c, "fmi3EnterConfigurationMode", no_structural);
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) {
    return unsupported(c, "fmi3ExitConfigurationMode", no_structural);
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference[], size_t, fmi3Float64[],
                                  fmi3IntervalQualifier[]) {
    return unsupported(c, "fmi3GetIntervalDecimal", no_clocks);
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference[], size_t, fmi3UInt64[],
                                   fmi3UInt64[], fmi3IntervalQualifier[]) {
    return unsupported(c, "fmi3GetIntervalFraction", no_clocks);
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference[], size_t, fmi3Float64[]) {
    return unsupported(c, "fmi3GetShiftDecimal", no_clocks);
}
fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference[], size_t, fmi3UInt64[],
                                fmi3UInt64[]) {
    return unsupported(c, "fmi3GetShiftFraction", no_clocks);
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3Float64[]) {
    return unsupported(c, "fmi3SetIntervalDecimal", no_clocks);
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3UInt64[],
                                   const fmi3UInt64[]) {
    return unsupported(c, "fmi3SetIntervalFraction", no_clocks);
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3Float64[]) {
    return unsupported(c, "fmi3SetShiftDecimal", no_clocks);
}
fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3UInt64[],
                                const fmi3UInt64[]) {
    return unsupported(c, "fmi3SetShiftFraction", no_clocks);
}
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c) {
    return unsupported(c, "fmi3EvaluateDiscreteStates", no_event_mode);
}
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean*, fmi3Boolean*, fmi3Boolean*, fmi3Boolean*,
                                    fmi3Boolean*, fmi3Float64*) {
    return unsupported(c, "fmi3UpdateDiscreteStates", no_event_mode);
}

fmi3Status fmi3EnterStepMode(fmi3Instance c) {
    return unsupported(c, "fmi3EnterStepMode",
                       "Step Mode follows fmi3ExitInitializationMode directly: Event Mode is not provided "
                       "(hasEventMode=\"false\")");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3Int32[],
                                    fmi3Float64[], size_t) {
    return unsupported(c, "fmi3GetOutputDerivatives",
                       "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")");
}

fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean* eventHandlingNeeded, fmi3Boolean* terminateSimulation,
                      fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime) {
    (void)noSetFMUStatePriorToCurrentPoint; // states are cheap to keep; the hint changes nothing
    const fmi3Status s = guard(c, "fmi3DoStep", allowed::do_step, [&](instance& x) {
        if (eventHandlingNeeded == nullptr || terminateSimulation == nullptr || earlyReturn == nullptr ||
            lastSuccessfulTime == nullptr) {
            throw flm::fmu::error("fmi3DoStep: eventHandlingNeeded, terminateSimulation, earlyReturn and "
                                  "lastSuccessfulTime must not be NULL");
        }
        return x.do_step(currentCommunicationPoint, communicationStepSize);
    });
    // Whatever the outcome: no event, no request to stop, no early return; the time reached.
    if (const instance* self = instance::from(c, fmi_standard::fmi3)) {
        if (eventHandlingNeeded != nullptr)
            *eventHandlingNeeded = fmi3False;
        if (terminateSimulation != nullptr)
            *terminateSimulation = fmi3False;
        if (earlyReturn != nullptr)
            *earlyReturn = fmi3False;
        if (lastSuccessfulTime != nullptr)
            *lastSuccessfulTime = self->time();
    }
    return s;
}

} // extern "C"
