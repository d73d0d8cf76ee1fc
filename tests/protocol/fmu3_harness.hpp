#pragma once
// Test-side loading of a real FMI 3.0 .fmu artifact, independent of the framework and the master:
// the FMI 3.0 modelDescription.xml read with libxml2 into the same `description` as FMI 2.0
// (types Float64/Int32/Boolean/String, guid = instantiationToken), and a dlsym table of the 64
// fmi3 functions an flm-fmu binary exports, loaded from binaries/x86_64-linux/.

#include <fmi3/fmi3Functions.h>
#include <string>

#include "fmu_harness.hpp"

namespace flm::protocol {

struct api3 {
#define FLM_API3(name) fmi3##name##TYPE* name;
    FLM_API3(GetVersion)
    FLM_API3(SetDebugLogging)
    FLM_API3(InstantiateModelExchange)
    FLM_API3(InstantiateCoSimulation)
    FLM_API3(InstantiateScheduledExecution)
    FLM_API3(FreeInstance)
    FLM_API3(EnterInitializationMode)
    FLM_API3(ExitInitializationMode)
    FLM_API3(EnterEventMode)
    FLM_API3(Terminate)
    FLM_API3(Reset)
    FLM_API3(GetFloat32)
    FLM_API3(GetFloat64)
    FLM_API3(GetInt8)
    FLM_API3(GetUInt8)
    FLM_API3(GetInt16)
    FLM_API3(GetUInt16)
    FLM_API3(GetInt32)
    FLM_API3(GetUInt32)
    FLM_API3(GetInt64)
    FLM_API3(GetUInt64)
    FLM_API3(GetBoolean)
    FLM_API3(GetString)
    FLM_API3(GetBinary)
    FLM_API3(GetClock)
    FLM_API3(SetFloat32)
    FLM_API3(SetFloat64)
    FLM_API3(SetInt8)
    FLM_API3(SetUInt8)
    FLM_API3(SetInt16)
    FLM_API3(SetUInt16)
    FLM_API3(SetInt32)
    FLM_API3(SetUInt32)
    FLM_API3(SetInt64)
    FLM_API3(SetUInt64)
    FLM_API3(SetBoolean)
    FLM_API3(SetString)
    FLM_API3(SetBinary)
    FLM_API3(SetClock)
    FLM_API3(GetNumberOfVariableDependencies)
    FLM_API3(GetVariableDependencies)
    FLM_API3(GetFMUState)
    FLM_API3(SetFMUState)
    FLM_API3(FreeFMUState)
    FLM_API3(SerializedFMUStateSize)
    FLM_API3(SerializeFMUState)
    FLM_API3(DeserializeFMUState)
    FLM_API3(GetDirectionalDerivative)
    FLM_API3(GetAdjointDerivative)
    FLM_API3(EnterConfigurationMode)
    FLM_API3(ExitConfigurationMode)
    FLM_API3(GetIntervalDecimal)
    FLM_API3(GetIntervalFraction)
    FLM_API3(GetShiftDecimal)
    FLM_API3(GetShiftFraction)
    FLM_API3(SetIntervalDecimal)
    FLM_API3(SetIntervalFraction)
    FLM_API3(SetShiftDecimal)
    FLM_API3(SetShiftFraction)
    FLM_API3(EvaluateDiscreteStates)
    FLM_API3(UpdateDiscreteStates)
    FLM_API3(EnterStepMode)
    FLM_API3(GetOutputDerivatives)
    FLM_API3(DoStep)
#undef FLM_API3
};

/// An unzipped and loaded FMI 3.0 FMU; the folder is removed and the library closed on destruction.
class loaded_fmu3 {
public:
    explicit loaded_fmu3(const fmu_under_test& f);
    ~loaded_fmu3();
    loaded_fmu3(const loaded_fmu3&) = delete;
    loaded_fmu3& operator=(const loaded_fmu3&) = delete;

    const api3& fmi() const { return api_; }
    const description& md() const { return md_; }
    const std::string& dir() const { return dir_; }
    /// FMI 3.0's resourcePath: a native folder path with a trailing separator.
    std::string resource_path() const { return dir_ + "/resources/"; }
    std::string binary_path() const {
        return dir_ + "/binaries/x86_64-linux/" + md_.model_identifier + ".so";
    }

private:
    std::string dir_;
    void* handle_ = nullptr;
    api3 api_{};
    description md_;
};

/// One cached load per FMU per test process.
loaded_fmu3& load3(const fmu_under_test& f);

/// The fmi3LogMessageCallback the tests hand to FMUs; instanceEnvironment is a log_sink*.
void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message);

} // namespace flm::protocol
