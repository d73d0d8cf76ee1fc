#include "flm/master/fmi2_library.hpp"

#include <cstring>
#include <dlfcn.h>
#include <fstream>
#include <string>

#include "flm/master/errors.hpp"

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

namespace {

// Why a file that exists cannot be a linux64 library, when its ELF header tells: glibc reports a
// library for another machine as "No such file or directory", which misleads.
std::string elf_problem(const std::filesystem::path& so_path) {
    static constexpr unsigned char magic[4] = {0x7f, 'E', 'L', 'F'};
    unsigned char h[20] = {};
    std::ifstream in(so_path, std::ios::binary);
    in.read(reinterpret_cast<char*>(h), sizeof h);
    if (in.gcount() < static_cast<std::streamsize>(sizeof h) || std::memcmp(h, magic, sizeof magic) != 0)
        return "not an ELF shared library";
    if (h[4] != 2) // EI_CLASS: ELFCLASS64
        return "a 32-bit ELF file; linux64 needs a 64-bit library";
#if defined(__x86_64__)
    const unsigned lo = h[5] == 1 ? h[18] : h[19], hi = h[5] == 1 ? h[19] : h[18]; // EI_DATA: byte order
    const unsigned machine = lo | (hi << 8u);
    if (machine != 62) // EM_X86_64
        return "built for another machine (ELF e_machine " + std::to_string(machine) +
               "); linux64 needs x86-64";
#endif
    return {};
}

template <class F>
void load(void* handle, const std::filesystem::path& file, const char* name, F*& slot, bool required) {
    dlerror();
    void* sym = dlsym(handle, name);
    if (sym == nullptr && required)
        throw error(errc::dl_load_error, file.string() + ": required function " + name + " is not exported");
    // POSIX guarantees that a data pointer from dlsym converts to a function pointer.
    slot = reinterpret_cast<F*>(sym);
}

} // namespace

fmi2_library::fmi2_library(const std::filesystem::path& so_path, const model_description& md)
    : path_(so_path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(so_path, ec))
        throw error(errc::dl_load_error, so_path.string() + ": no such shared library (binaries/linux64/" +
                                             md.co_simulation.model_identifier + ".so is required)");
    handle_ = dlopen(so_path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle_ == nullptr) {
        const char* why = dlerror();
        const std::string detail = why != nullptr ? why : "unknown";
        const std::string elf = elf_problem(so_path);
        throw error(errc::dl_load_error, so_path.string() + ": cannot load: " +
                                             (elf.empty() ? detail : elf + " (" + detail + ")"));
    }
    try {
        const auto& cs = md.co_simulation;
        auto& f = fn_;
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
