#include "flm/master/fmi3_library.hpp"

#include <algorithm>
#include <cstring>
#include <dlfcn.h>

#include "flm/master/errors.hpp"
#include "shared_library.hpp"

namespace flm::master {

const char* fmi3_status_name(fmi3Status s) noexcept {
    switch (s) {
    case fmi3OK:
        return "fmi3OK";
    case fmi3Warning:
        return "fmi3Warning";
    case fmi3Discard:
        return "fmi3Discard";
    case fmi3Error:
        return "fmi3Error";
    case fmi3Fatal:
        return "fmi3Fatal";
    }
    return "an invalid status";
}

fmi3_library::fmi3_library(const std::filesystem::path& so_path, const model_description& md)
    : path_(so_path) {
    handle_ = detail::open_fmu_binary(so_path, "x86_64-linux", md.co_simulation.model_identifier);
    try {
        using detail::load;
        auto& f = fn_;
        load(handle_, path_, "fmi3GetVersion", f.getVersion, true);
        load(handle_, path_, "fmi3InstantiateCoSimulation", f.instantiateCoSimulation, true);
        load(handle_, path_, "fmi3FreeInstance", f.freeInstance, true);
        load(handle_, path_, "fmi3EnterInitializationMode", f.enterInitializationMode, true);
        load(handle_, path_, "fmi3ExitInitializationMode", f.exitInitializationMode, true);
        load(handle_, path_, "fmi3Terminate", f.terminate, true);
        load(handle_, path_, "fmi3DoStep", f.doStep, true);
        load(handle_, path_, "fmi3GetFloat64", f.getFloat64, true);
        load(handle_, path_, "fmi3SetFloat64", f.setFloat64, true);
        load(handle_, path_, "fmi3GetInt32", f.getInt32, true);
        load(handle_, path_, "fmi3SetInt32", f.setInt32, true);
        load(handle_, path_, "fmi3GetBoolean", f.getBoolean, true);
        load(handle_, path_, "fmi3SetBoolean", f.setBoolean, true);
        load(handle_, path_, "fmi3GetString", f.getString, true);
        load(handle_, path_, "fmi3SetString", f.setString, true);
        auto has = [&md](number_type n) {
            return std::any_of(md.variables.begin(), md.variables.end(),
                               [n](const scalar_variable& v) { return v.number == n; });
        };
        const bool f32 = has(number_type::float32), i8 = has(number_type::int8), u8 = has(number_type::uint8),
                   i16 = has(number_type::int16), u16 = has(number_type::uint16),
                   u32 = has(number_type::uint32), i64 = has(number_type::int64),
                   u64 = has(number_type::uint64);
        load(handle_, path_, "fmi3GetFloat32", f.getFloat32, f32);
        load(handle_, path_, "fmi3SetFloat32", f.setFloat32, f32);
        load(handle_, path_, "fmi3GetInt8", f.getInt8, i8);
        load(handle_, path_, "fmi3SetInt8", f.setInt8, i8);
        load(handle_, path_, "fmi3GetUInt8", f.getUInt8, u8);
        load(handle_, path_, "fmi3SetUInt8", f.setUInt8, u8);
        load(handle_, path_, "fmi3GetInt16", f.getInt16, i16);
        load(handle_, path_, "fmi3SetInt16", f.setInt16, i16);
        load(handle_, path_, "fmi3GetUInt16", f.getUInt16, u16);
        load(handle_, path_, "fmi3SetUInt16", f.setUInt16, u16);
        load(handle_, path_, "fmi3GetUInt32", f.getUInt32, u32);
        load(handle_, path_, "fmi3SetUInt32", f.setUInt32, u32);
        load(handle_, path_, "fmi3GetInt64", f.getInt64, i64);
        load(handle_, path_, "fmi3SetInt64", f.setInt64, i64);
        load(handle_, path_, "fmi3GetUInt64", f.getUInt64, u64);
        load(handle_, path_, "fmi3SetUInt64", f.setUInt64, u64);
        const bool bin = std::any_of(md.variables.begin(), md.variables.end(),
                                     [](const scalar_variable& v) { return v.type == var_type::binary; });
        load(handle_, path_, "fmi3GetBinary", f.getBinary, bin);
        load(handle_, path_, "fmi3SetBinary", f.setBinary, bin);
        // The standard's version strings are "3.0", "3.0.1", ...: the major version must be 3.
        const char* version = f.getVersion();
        if (version == nullptr || std::strncmp(version, "3.", 2) != 0)
            throw error(errc::dl_load_error, path_.string() + ": fmi3GetVersion returned '" +
                                                 (version != nullptr ? version : "(null)") +
                                                 "', expected '3.x'");
    } catch (...) {
        dlclose(handle_);
        handle_ = nullptr;
        throw;
    }
}

fmi3_library fmi3_library::open_in(const std::filesystem::path& fmu_root, const model_description& md) {
    return fmi3_library(fmu_root / "binaries" / "x86_64-linux" / (md.co_simulation.model_identifier + ".so"),
                        md);
}

fmi3_library::fmi3_library(fmi3_library&& other) noexcept
    : handle_(other.handle_), path_(std::move(other.path_)), fn_(other.fn_) {
    other.handle_ = nullptr;
    other.fn_ = {};
}

fmi3_library::~fmi3_library() {
    if (handle_ != nullptr)
        dlclose(handle_);
}

} // namespace flm::master
