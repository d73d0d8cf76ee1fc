#pragma once
// Library layer: dlopen an FMU's binaries/linux64/<modelIdentifier>.so and resolve its functions.

#include <filesystem>
#include <string>

#include <fmi2/fmi2FunctionTypes.h>

#include "flm/master/model_description.hpp"

namespace flm::master {

/// "fmi2OK", "fmi2Error", ...; "an invalid status" for a value outside the enum.
const char* fmi2_status_name(fmi2Status s) noexcept;

/// fmi2 function pointers. Optional ones are nullptr when the FMU does not export them.
struct fmi2_functions {
    // Required of every co-simulation FMU.
    fmi2GetTypesPlatformTYPE* getTypesPlatform = nullptr;
    fmi2GetVersionTYPE* getVersion = nullptr;
    fmi2SetDebugLoggingTYPE* setDebugLogging = nullptr;
    fmi2InstantiateTYPE* instantiate = nullptr;
    fmi2FreeInstanceTYPE* freeInstance = nullptr;
    fmi2SetupExperimentTYPE* setupExperiment = nullptr;
    fmi2EnterInitializationModeTYPE* enterInitializationMode = nullptr;
    fmi2ExitInitializationModeTYPE* exitInitializationMode = nullptr;
    fmi2TerminateTYPE* terminate = nullptr;
    fmi2ResetTYPE* reset = nullptr;
    fmi2GetRealTYPE* getReal = nullptr;
    fmi2GetIntegerTYPE* getInteger = nullptr;
    fmi2GetBooleanTYPE* getBoolean = nullptr;
    fmi2GetStringTYPE* getString = nullptr;
    fmi2SetRealTYPE* setReal = nullptr;
    fmi2SetIntegerTYPE* setInteger = nullptr;
    fmi2SetBooleanTYPE* setBoolean = nullptr;
    fmi2SetStringTYPE* setString = nullptr;
    fmi2DoStepTYPE* doStep = nullptr;
    // Required only with the matching capability flag.
    fmi2GetFMUstateTYPE* getFMUstate = nullptr;                           ///< canGetAndSetFMUstate
    fmi2SetFMUstateTYPE* setFMUstate = nullptr;                           ///< canGetAndSetFMUstate
    fmi2FreeFMUstateTYPE* freeFMUstate = nullptr;                         ///< canGetAndSetFMUstate
    fmi2SerializedFMUstateSizeTYPE* serializedFMUstateSize = nullptr;     ///< canSerializeFMUstate
    fmi2SerializeFMUstateTYPE* serializeFMUstate = nullptr;               ///< canSerializeFMUstate
    fmi2DeSerializeFMUstateTYPE* deSerializeFMUstate = nullptr;           ///< canSerializeFMUstate
    fmi2GetDirectionalDerivativeTYPE* getDirectionalDerivative = nullptr; ///< providesDirectionalDerivative
    fmi2SetRealInputDerivativesTYPE* setRealInputDerivatives = nullptr;   ///< canInterpolateInputs
    fmi2GetRealOutputDerivativesTYPE* getRealOutputDerivatives = nullptr; ///< maxOutputDerivativeOrder > 0
    fmi2CancelStepTYPE* cancelStep = nullptr;                             ///< canRunAsynchronuously
    // Never required (loaded when present).
    fmi2GetStatusTYPE* getStatus = nullptr;
    fmi2GetRealStatusTYPE* getRealStatus = nullptr;
    fmi2GetIntegerStatusTYPE* getIntegerStatus = nullptr;
    fmi2GetBooleanStatusTYPE* getBooleanStatus = nullptr;
    fmi2GetStringStatusTYPE* getStringStatus = nullptr;
};

/// An opened FMU shared library; dlclose on destruction. Move-only.
class fmi2_library {
public:
    /// Opens `so_path` (RTLD_NOW | RTLD_LOCAL) and resolves the functions `md`'s capabilities
    /// require. Throws error(dl_load_error) naming the file and the missing symbol, or a
    /// fmi2GetVersion/fmi2GetTypesPlatform mismatch.
    fmi2_library(const std::filesystem::path& so_path, const model_description& md);
    /// Opens `<fmu_root>/binaries/linux64/<modelIdentifier>.so`.
    static fmi2_library open_in(const std::filesystem::path& fmu_root, const model_description& md);

    fmi2_library(fmi2_library&& other) noexcept;
    fmi2_library& operator=(fmi2_library&&) = delete;
    fmi2_library(const fmi2_library&) = delete;
    fmi2_library& operator=(const fmi2_library&) = delete;
    ~fmi2_library();

    const fmi2_functions& functions() const noexcept { return fn_; }
    const std::filesystem::path& path() const noexcept { return path_; }

private:
    void* handle_ = nullptr;
    std::filesystem::path path_;
    fmi2_functions fn_;
};

/// `file:///...` URI of a folder, every byte outside RFC 3986's unreserved set and '/' percent-encoded.
std::string file_uri(const std::filesystem::path& absolute_path);

} // namespace flm::master
