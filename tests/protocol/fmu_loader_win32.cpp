// The Windows loader of the protocol suites (tests/dist, run under wine): the FMU is a folder the
// host unpacked, with flat_description.txt beside modelDescription.xml; the DLL is loaded with
// LoadLibrary from binaries/win64/. The folder stays: the host made it and removes it.

#include <fstream>
#include <stdexcept>
#include <windows.h>

#include "fmu_harness.hpp"

namespace flm::protocol {

loaded_fmu::loaded_fmu(const fmu_under_test& f) : dir_(f.fmu_path) {
    std::ifstream flat(dir_ + "/flat_description.txt");
    if (!flat)
        throw std::runtime_error("cannot read " + dir_ + "/flat_description.txt");
    md_ = read_flat_description(flat);
    const std::string dll = dir_ + "/binaries/win64/" + md_.model_identifier + ".dll";
    HMODULE h = LoadLibraryA(dll.c_str());
    if (h == nullptr)
        throw std::runtime_error("LoadLibrary failed for " + dll + " (error " +
                                 std::to_string(GetLastError()) + ")");
    handle_ = reinterpret_cast<void*>(h);
    bind_api(api_, [h](const char* name) { return reinterpret_cast<void*>(GetProcAddress(h, name)); });
}

loaded_fmu::~loaded_fmu() {
    if (handle_)
        FreeLibrary(static_cast<HMODULE>(handle_));
}

} // namespace flm::protocol
