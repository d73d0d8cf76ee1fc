#include "shared_library.hpp"

#include <cstring>
#include <dlfcn.h>
#include <fstream>

namespace flm::master::detail {

namespace {

// Why a file that exists cannot be a library of `platform` (linux64, x86_64-linux), when its ELF
// header tells: glibc reports a library for another machine as "No such file or directory", which
// misleads.
std::string elf_problem(const std::filesystem::path& so_path, const std::string& platform) {
    static constexpr unsigned char magic[4] = {0x7f, 'E', 'L', 'F'};
    unsigned char h[20] = {};
    std::ifstream in(so_path, std::ios::binary);
    in.read(reinterpret_cast<char*>(h), sizeof h);
    if (in.gcount() < static_cast<std::streamsize>(sizeof h) || std::memcmp(h, magic, sizeof magic) != 0)
        return "not an ELF shared library";
    if (h[4] != 2) // EI_CLASS: ELFCLASS64
        return "a 32-bit ELF file; " + platform + " needs a 64-bit library";
#if defined(__x86_64__)
    const unsigned lo = h[5] == 1 ? h[18] : h[19], hi = h[5] == 1 ? h[19] : h[18]; // EI_DATA: byte order
    const unsigned machine = lo | (hi << 8u);
    if (machine != 62) // EM_X86_64
        return "built for another machine (ELF e_machine " + std::to_string(machine) + "); " + platform +
               " needs x86-64";
#endif
    return {};
}

} // namespace

void* open_fmu_binary(const std::filesystem::path& so_path, const std::string& platform,
                      const std::string& model_identifier) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(so_path, ec))
        throw error(errc::dl_load_error, so_path.string() + ": no such shared library (binaries/" + platform +
                                             "/" + model_identifier + ".so is required)");
    void* handle = dlopen(so_path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
        const char* why = dlerror();
        const std::string detail = why != nullptr ? why : "unknown";
        const std::string elf = elf_problem(so_path, platform);
        throw error(errc::dl_load_error, so_path.string() + ": cannot load: " +
                                             (elf.empty() ? detail : elf + " (" + detail + ")"));
    }
    return handle;
}

void* find_symbol(void* handle, const std::filesystem::path& file, const char* name, bool required) {
    dlerror();
    void* sym = dlsym(handle, name);
    if (sym == nullptr && required)
        throw error(errc::dl_load_error, file.string() + ": required function " + name + " is not exported");
    return sym;
}

} // namespace flm::master::detail
