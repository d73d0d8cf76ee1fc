#pragma once
// Test-side loading of a real .fmu artifact, independent of the framework and the master:
// its own unzip (libzip), its own dlopen/dlsym table and its own XML reading (libxml2).
// The same suites also build for Windows (tests/dist, run under wine): there an FMU is a folder
// unpacked on the host, with the description in flat_description.txt (write_flat_description)
// and the DLL loaded with LoadLibrary (fmu_loader_win32.cpp; fmu_loader_posix.cpp here).

#include <cstdarg>
#include <functional>
#include <istream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <fmi2/fmi2Functions.h>

namespace flm::protocol {

struct fmu_under_test {
    std::string id;
    std::string fmu_path;
    std::map<std::string, std::string> hints; ///< flm_add_fmu(... PROTOCOL name=value ...)
};

/// Test names show the FMU, not its bytes.
inline void PrintTo(const fmu_under_test& f, std::ostream* os) {
    *os << f.id;
}

/// The FMU list that CMake writes for this build (one per flm_add_fmu), or the file named by the
/// environment variable FLM_PROTOCOL_FMU_LIST (the distribution tests: other FMUs, same suites).
std::vector<fmu_under_test> built_fmus();

struct scalar {
    std::string name;
    fmi2ValueReference vr = 0;
    std::string type; ///< Real, Integer, Boolean, String
    std::string causality;
    std::string variability;
    std::string initial;
    std::optional<std::string> start;
};

struct description {
    std::string guid;
    std::string model_identifier;
    std::map<std::string, std::string> cosim; ///< CoSimulation attributes
    double default_step = 1e-3;
    double default_stop = 1.0;
    std::vector<scalar> variables;
    [[nodiscard]] const scalar* find(const std::string& name) const;
    [[nodiscard]] bool capability(const std::string& flag) const;
};

struct api {
    fmi2GetTypesPlatformTYPE* GetTypesPlatform;
    fmi2GetVersionTYPE* GetVersion;
    fmi2SetDebugLoggingTYPE* SetDebugLogging;
    fmi2InstantiateTYPE* Instantiate;
    fmi2FreeInstanceTYPE* FreeInstance;
    fmi2SetupExperimentTYPE* SetupExperiment;
    fmi2EnterInitializationModeTYPE* EnterInitializationMode;
    fmi2ExitInitializationModeTYPE* ExitInitializationMode;
    fmi2TerminateTYPE* Terminate;
    fmi2ResetTYPE* Reset;
    fmi2GetRealTYPE* GetReal;
    fmi2GetIntegerTYPE* GetInteger;
    fmi2GetBooleanTYPE* GetBoolean;
    fmi2GetStringTYPE* GetString;
    fmi2SetRealTYPE* SetReal;
    fmi2SetIntegerTYPE* SetInteger;
    fmi2SetBooleanTYPE* SetBoolean;
    fmi2SetStringTYPE* SetString;
    fmi2GetFMUstateTYPE* GetFMUstate;
    fmi2SetFMUstateTYPE* SetFMUstate;
    fmi2FreeFMUstateTYPE* FreeFMUstate;
    fmi2SerializedFMUstateSizeTYPE* SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE* SerializeFMUstate;
    fmi2DeSerializeFMUstateTYPE* DeSerializeFMUstate;
    fmi2GetDirectionalDerivativeTYPE* GetDirectionalDerivative;
    fmi2SetRealInputDerivativesTYPE* SetRealInputDerivatives;
    fmi2GetRealOutputDerivativesTYPE* GetRealOutputDerivatives;
    fmi2DoStepTYPE* DoStep;
    fmi2CancelStepTYPE* CancelStep;
    fmi2GetStatusTYPE* GetStatus;
    fmi2GetRealStatusTYPE* GetRealStatus;
    fmi2GetIntegerStatusTYPE* GetIntegerStatus;
    fmi2GetBooleanStatusTYPE* GetBooleanStatus;
    fmi2GetStringStatusTYPE* GetStringStatus;
};

/// An unzipped and loaded FMU; the folder is removed and the library closed on destruction.
class loaded_fmu {
public:
    explicit loaded_fmu(const fmu_under_test& f);
    ~loaded_fmu();
    loaded_fmu(const loaded_fmu&) = delete;
    loaded_fmu& operator=(const loaded_fmu&) = delete;

    const api& fmi() const { return api_; }
    const description& md() const { return md_; }
    const std::string& dir() const { return dir_; }
    /// file:///tmp/x/resources, or file:///Z:/x/resources for a Windows path.
    std::string resource_uri() const {
        return (dir_.front() == '/' ? "file://" : "file:///") + dir_ + "/resources";
    }

private:
    std::string dir_;
    void* handle_ = nullptr;
    api api_{};
    description md_;
};

/// One cached load per FMU per test process.
loaded_fmu& load(const fmu_under_test& f);

struct log_record {
    fmi2Status status;
    std::string category;
    std::string message;
};

/// A componentEnvironment that collects formatted log messages (thread-safe).
struct log_sink {
    std::mutex mutex;
    std::vector<log_record> records;
    [[nodiscard]] bool contains(const std::string& needle) const;
    [[nodiscard]] bool has_error_mentioning(const std::string& needle);
    void clear();
};

/// The logger the tests hand to FMUs: formats printf-style like FMPy does.
void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
            fmi2String message, ...);

/// Callbacks with the test logger and the given sink.
fmi2CallbackFunctions callbacks(log_sink* sink);

/// Parses a start attribute as a double (std::strtod), for Real comparisons.
double parse_double(const std::string& s);

/// Fills every entry of `fmi` with lookup(name), which returns NULL for a missing function.
/// @throws std::runtime_error naming the first missing function.
void bind_api(api& fmi, const std::function<void*(const char*)>& lookup);

/// The description as plain lines (what the Windows build of the suites reads instead of the XML).
void write_flat_description(const description& md, std::ostream& out);
/// @throws std::runtime_error for a line it does not understand.
description read_flat_description(std::istream& in);

#ifndef _WIN32
/// Host side only (libzip, libxml2): unpacks an .fmu into `dir`, reads a modelDescription.xml.
void extract(const std::string& fmu, const std::string& dir);
description read_description(const std::string& path);
#endif

} // namespace flm::protocol
