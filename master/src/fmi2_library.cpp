#include "flm/master/fmi2_library.hpp"

#include <cstring>
#include <dlfcn.h>
#include <string>

#include "flm/master/errors.hpp"
#include "shared_library.hpp"

namespace flm::master {

const char* fmi2_status_name(fmi2Status s) noexcept {
    switch (s) {
    case fmi2OK:
        return "fmi2OK";
    case fmi2Warning:
        return "fmi2Warning";
    case fmi2Discard:
        return "fmi2Discard";
    case fmi2Error:
        return "fmi2Error";
    case fmi2Fatal:
        return "fmi2Fatal";
    case fmi2Pending:
        return "fmi2Pending";
    }
    return "an invalid status";
}

fmi2_library::fmi2_library(const std::filesystem::path& so_path, const model_description& md)
    : path_(so_path) {
    handle_ = detail::open_fmu_binary(so_path, "linux64", md.co_simulation.model_identifier);
    try {
        const auto& cs = md.co_simulation;
        auto& f = fn_;
        using detail::load;
        load(handle_, path_, "fmi2GetTypesPlatform", f.getTypesPlatform, true);
        load(handle_, path_, "fmi2GetVersion", f.getVersion, true);
        load(handle_, path_, "fmi2SetDebugLogging", f.setDebugLogging, true);
        load(handle_, path_, "fmi2Instantiate", f.instantiate, true);
        load(handle_, path_, "fmi2FreeInstance", f.freeInstance, true);
        load(handle_, path_, "fmi2SetupExperiment", f.setupExperiment, true);
        load(handle_, path_, "fmi2EnterInitializationMode", f.enterInitializationMode, true);
        load(handle_, path_, "fmi2ExitInitializationMode", f.exitInitializationMode, true);
        load(handle_, path_, "fmi2Terminate", f.terminate, true);
        load(handle_, path_, "fmi2Reset", f.reset, true);
        load(handle_, path_, "fmi2GetReal", f.getReal, true);
        load(handle_, path_, "fmi2GetInteger", f.getInteger, true);
        load(handle_, path_, "fmi2GetBoolean", f.getBoolean, true);
        load(handle_, path_, "fmi2GetString", f.getString, true);
        load(handle_, path_, "fmi2SetReal", f.setReal, true);
        load(handle_, path_, "fmi2SetInteger", f.setInteger, true);
        load(handle_, path_, "fmi2SetBoolean", f.setBoolean, true);
        load(handle_, path_, "fmi2SetString", f.setString, true);
        load(handle_, path_, "fmi2DoStep", f.doStep, true);
        load(handle_, path_, "fmi2GetFMUstate", f.getFMUstate, cs.can_get_and_set_fmu_state);
        load(handle_, path_, "fmi2SetFMUstate", f.setFMUstate, cs.can_get_and_set_fmu_state);
        load(handle_, path_, "fmi2FreeFMUstate", f.freeFMUstate, cs.can_get_and_set_fmu_state);
        load(handle_, path_, "fmi2SerializedFMUstateSize", f.serializedFMUstateSize,
             cs.can_serialize_fmu_state);
        load(handle_, path_, "fmi2SerializeFMUstate", f.serializeFMUstate, cs.can_serialize_fmu_state);
        load(handle_, path_, "fmi2DeSerializeFMUstate", f.deSerializeFMUstate, cs.can_serialize_fmu_state);
        load(handle_, path_, "fmi2GetDirectionalDerivative", f.getDirectionalDerivative,
             cs.provides_directional_derivative);
        load(handle_, path_, "fmi2SetRealInputDerivatives", f.setRealInputDerivatives,
             cs.can_interpolate_inputs);
        load(handle_, path_, "fmi2GetRealOutputDerivatives", f.getRealOutputDerivatives,
             cs.max_output_derivative_order > 0);
        load(handle_, path_, "fmi2CancelStep", f.cancelStep, cs.can_run_asynchronuously);
        load(handle_, path_, "fmi2GetStatus", f.getStatus, false);
        load(handle_, path_, "fmi2GetRealStatus", f.getRealStatus, false);
        load(handle_, path_, "fmi2GetIntegerStatus", f.getIntegerStatus, false);
        load(handle_, path_, "fmi2GetBooleanStatus", f.getBooleanStatus, false);
        load(handle_, path_, "fmi2GetStringStatus", f.getStringStatus, false);

        const char* version = f.getVersion();
        if (version == nullptr || std::strcmp(version, "2.0") != 0)
            throw error(errc::dl_load_error, path_.string() + ": fmi2GetVersion returned '" +
                                                 (version != nullptr ? version : "(null)") +
                                                 "', expected '2.0'");
        const char* platform = f.getTypesPlatform();
        if (platform == nullptr || std::strcmp(platform, "default") != 0)
            throw error(errc::dl_load_error, path_.string() + ": fmi2GetTypesPlatform returned '" +
                                                 (platform != nullptr ? platform : "(null)") +
                                                 "', expected 'default'");
    } catch (...) {
        dlclose(handle_);
        handle_ = nullptr;
        throw;
    }
}

fmi2_library fmi2_library::open_in(const std::filesystem::path& fmu_root, const model_description& md) {
    return fmi2_library(fmu_root / "binaries" / "linux64" / (md.co_simulation.model_identifier + ".so"), md);
}

fmi2_library::fmi2_library(fmi2_library&& other) noexcept
    : handle_(other.handle_), path_(std::move(other.path_)), fn_(other.fn_) {
    other.handle_ = nullptr;
    other.fn_ = {};
}

fmi2_library::~fmi2_library() {
    if (handle_ != nullptr)
        dlclose(handle_);
}

std::string file_uri(const std::filesystem::path& absolute_path) {
    static const char* hex = "0123456789ABCDEF";
    std::string out = "file://";
    for (unsigned char c : absolute_path.string()) {
        const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                          c == '-' || c == '.' || c == '_' || c == '~' || c == '/';
        if (keep) {
            out += static_cast<char>(c);
        } else {
            out += '%';
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    return out;
}

} // namespace flm::master
