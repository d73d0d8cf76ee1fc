#pragma once
// Library layer, FMI 3.0: dlopen an FMU's binaries/x86_64-linux/<modelIdentifier>.so and resolve the
// fmi3 functions a co-simulation master needs (those of the types flm-cosim imports).

#include <filesystem>
#include <fmi3/fmi3FunctionTypes.h>
#include <string>

#include "flm/master/model_description.hpp"

namespace flm::master {

/// "fmi3OK", "fmi3Error", ...; "an invalid status" for a value outside the enum.
const char* fmi3_status_name(fmi3Status s) noexcept;

/// fmi3 function pointers: those up to fmi3SetString are required of every FMI 3.0 co-simulation
/// FMU, the get/set of the other numeric types of an FMU with variables of that type.
struct fmi3_functions {
    fmi3GetVersionTYPE* getVersion = nullptr;
    fmi3InstantiateCoSimulationTYPE* instantiateCoSimulation = nullptr;
    fmi3FreeInstanceTYPE* freeInstance = nullptr;
    fmi3EnterInitializationModeTYPE* enterInitializationMode = nullptr;
    fmi3ExitInitializationModeTYPE* exitInitializationMode = nullptr;
    fmi3TerminateTYPE* terminate = nullptr;
    fmi3DoStepTYPE* doStep = nullptr;
    fmi3GetFloat64TYPE* getFloat64 = nullptr;
    fmi3SetFloat64TYPE* setFloat64 = nullptr;
    fmi3GetInt32TYPE* getInt32 = nullptr;
    fmi3SetInt32TYPE* setInt32 = nullptr;
    fmi3GetBooleanTYPE* getBoolean = nullptr;
    fmi3SetBooleanTYPE* setBoolean = nullptr;
    fmi3GetStringTYPE* getString = nullptr;
    fmi3SetStringTYPE* setString = nullptr;
    // Required only of an FMU that has a variable of their type (nullptr otherwise).
    fmi3GetFloat32TYPE* getFloat32 = nullptr;
    fmi3SetFloat32TYPE* setFloat32 = nullptr;
    fmi3GetInt8TYPE* getInt8 = nullptr;
    fmi3SetInt8TYPE* setInt8 = nullptr;
    fmi3GetUInt8TYPE* getUInt8 = nullptr;
    fmi3SetUInt8TYPE* setUInt8 = nullptr;
    fmi3GetInt16TYPE* getInt16 = nullptr;
    fmi3SetInt16TYPE* setInt16 = nullptr;
    fmi3GetUInt16TYPE* getUInt16 = nullptr;
    fmi3SetUInt16TYPE* setUInt16 = nullptr;
    fmi3GetUInt32TYPE* getUInt32 = nullptr;
    fmi3SetUInt32TYPE* setUInt32 = nullptr;
    fmi3GetInt64TYPE* getInt64 = nullptr;
    fmi3SetInt64TYPE* setInt64 = nullptr;
    fmi3GetUInt64TYPE* getUInt64 = nullptr;
    fmi3SetUInt64TYPE* setUInt64 = nullptr;
    fmi3GetBinaryTYPE* getBinary = nullptr;
    fmi3SetBinaryTYPE* setBinary = nullptr;
};

/// An opened FMI 3.0 shared library; dlclose on destruction. Move-only.
class fmi3_library {
public:
    /// Opens `so_path` (RTLD_NOW | RTLD_LOCAL) and resolves the functions. Throws
    /// error(dl_load_error) naming the file and the missing symbol, or a fmi3GetVersion that is not 3.x.
    fmi3_library(const std::filesystem::path& so_path, const model_description& md);
    /// Opens `<fmu_root>/binaries/x86_64-linux/<modelIdentifier>.so`.
    static fmi3_library open_in(const std::filesystem::path& fmu_root, const model_description& md);

    fmi3_library(fmi3_library&& other) noexcept;
    fmi3_library& operator=(fmi3_library&&) = delete;
    fmi3_library(const fmi3_library&) = delete;
    fmi3_library& operator=(const fmi3_library&) = delete;
    ~fmi3_library();

    const fmi3_functions& functions() const noexcept { return fn_; }
    const std::filesystem::path& path() const noexcept { return path_; }

private:
    void* handle_ = nullptr;
    std::filesystem::path path_;
    fmi3_functions fn_;
};

} // namespace flm::master
