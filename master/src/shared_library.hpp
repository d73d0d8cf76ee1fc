#pragma once
// Opening an FMU's shared library, for both FMI versions: the file checks, dlopen and the
// symbol lookup that fmi2_library and fmi3_library share.

#include <filesystem>
#include <string>

#include "flm/master/errors.hpp"

namespace flm::master::detail {

/// dlopen(RTLD_NOW | RTLD_LOCAL) of `so_path`, the binary binaries/<platform>/<model_identifier>.so.
/// Throws error(dl_load_error) naming the file: missing, or why it does not load (the ELF header
/// says when it is for another machine, which glibc reports as a missing file).
void* open_fmu_binary(const std::filesystem::path& so_path, const std::string& platform,
                      const std::string& model_identifier);

/// Resolves `name` into `slot`; a missing `required` function throws error(dl_load_error).
void* find_symbol(void* handle, const std::filesystem::path& file, const char* name, bool required);

template <class F>
void load(void* handle, const std::filesystem::path& file, const char* name, F*& slot, bool required) {
    // POSIX guarantees that a data pointer from dlsym converts to a function pointer.
    slot = reinterpret_cast<F*>(find_symbol(handle, file, name, required));
}

} // namespace flm::master::detail
