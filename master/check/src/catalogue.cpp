// The catalogue: the archive rules, the master's model-description rules, then the capability,
// binary, platform and run rules; then the FMI 3.0 family (catalogue_fmi3.cpp). FMI 2.0 = "Functional Mock-up
// Interface for Model Exchange and Co-Simulation", version 2.0 (2014-07-25); section numbers are those of
// that document.

#include <algorithm>
#include <vector>

#include "flm/check/check.hpp"
#include "internal.hpp"

namespace flm::check {

namespace {
constexpr severity E = severity::error;
constexpr severity W = severity::warning;

constexpr rule archive_rules[] = {
    {"AR-001", E, "the file is a readable zip archive", "FMI 2.0 §2.3 (an FMU is a zip file)"},
    {"AR-002", E,
     "entry names are relative paths with '/' separators and no '.', '..', empty or drive components",
     "FMI 2.0 §2.3 (zip layout; PKWARE APPNOTE 4.4.17 file names)"},
    {"AR-003", E, "entries are regular files or folders (no symbolic links), not encrypted",
     "FMI 2.0 §2.3 (zip file format, no encryption)"},
    {"AR-004", E, "no entry name appears twice", "FMI 2.0 §2.3 (zip layout)"},
    {"AR-005", E, "modelDescription.xml is at the root of the archive",
     "FMI 2.0 §2.3 (modelDescription.xml)"},
    {"AR-006", E,
     "every entry extracts intact (data matches the declared size and CRC, within the size limits)",
     "FMI 2.0 §2.3 (zip file format)"},
    {"AR-007", W,
     "top-level entries are those of the standard layout (modelDescription.xml, model.png, documentation, "
     "sources, binaries, resources, extra)",
     "FMI 2.0 §2.3 (FMU distribution layout; extra/ since FMI 2.0.2)"},
    {"AR-008", W,
     "folders under binaries/ are FMI 2.0 platform names (win32, win64, linux32, linux64, darwin32, "
     "darwin64)",
     "FMI 2.0 §2.3 (binaries/<platform>)"},
};

constexpr rule binary_rules[] = {
    {"CS-002", E, "each capability flag set to true has its functions exported",
     "FMI 2.0 §4.3.1, §2.1.8-2.1.9, §4.2"},
    {"BI-001", E,
     "the FMU carries a binary of its modelIdentifier for some platform (without a linux64 one the run stage "
     "is skipped, a NOTE)",
     "FMI 2.0 §2.3 (binaries/<platform>/<modelIdentifier>)"},
    {"BI-002", E, "the linux64 shared library loads (dlopen RTLD_NOW)", "FMI 2.0 §2.3 (binaries)"},
    {"BI-003", E, "every function required of a co-simulation FMU is exported by the linux64 library",
     "FMI 2.0 §2.1, §4.2 (required functions)"},
    {"BI-004", E, "fmi2GetVersion returns \"2.0\" and fmi2GetTypesPlatform \"default\"", "FMI 2.0 §2.1.4"},
    {"PL-001", E,
     "each platform folder under binaries/ holds the binary of the modelIdentifier (<id>.dll on win32/win64, "
     "<id>.so on linux32/linux64, <id>.dylib on darwin32/darwin64)",
     "FMI 2.0 §2.3 (binaries/<platform>/<modelIdentifier>.<extension>)"},
    {"PL-002", E,
     "a win64 binary is a PE32+ AMD64 DLL, a win32 one a PE32 i386 DLL, a linux32 one an ELF32 i386 shared "
     "object (linux64: BI-002)",
     "FMI 2.0 §2.3 (platform names: 32/64-bit Windows and Linux on Intel)"},
    {"PL-003", E,
     "a win32/win64 DLL exports the 34 functions of the FMI 2.0 common and co-simulation interface",
     "FMI 2.0 §2.1, §4.2 (fmi2Functions.h: the binary exports the functions of the interface)"},
    {"PL-004", E,
     "with --glibc-floor VERSION: a linux32/linux64 binary needs no GLIBC symbol version newer than VERSION "
     "(without the option the newest one is only noted)",
     "FMI 2.0 §2.3 (binaries/linux64: runs on the target's glibc)"},
    {"RT-001", E, "fmi2Instantiate returns an instance", "FMI 2.0 §2.1.5 (fmi2Instantiate)"},
    {"RT-002", E,
     "fmi2SetupExperiment, fmi2EnterInitializationMode, fmi2ExitInitializationMode return fmi2OK",
     "FMI 2.0 §2.1.6"},
    {"RT-003", E,
     "fmi2DoStep returns fmi2OK over the whole experiment (fmi2Discard with fmi2Terminated true ends it "
     "early)",
     "FMI 2.0 §4.2.2 (fmi2DoStep, fmi2GetBooleanStatus)"},
    {"RT-004", E, "every output can be read (fmi2GetXXX returns fmi2OK) and Real outputs are finite",
     "FMI 2.0 §2.1.7, §4.2.1"},
    {"RT-005", E, "fmi2Terminate returns fmi2OK", "FMI 2.0 §2.1.6 (fmi2Terminate)"},
};

std::vector<rule> assemble() {
    std::vector<rule> all(std::begin(archive_rules), std::end(archive_rules));
    const auto md = master::model_description_rules();
    all.insert(all.end(), md.begin(), md.end());
    all.insert(all.end(), std::begin(binary_rules), std::end(binary_rules));
    const auto fmi3 = detail::fmi3_rules();
    all.insert(all.end(), fmi3.begin(), fmi3.end());
    return all;
}

} // namespace

std::span<const rule> catalogue() noexcept {
    static const std::vector<rule> all = assemble(); // built once, never changed
    return all;
}

const rule* find_rule(std::string_view id) noexcept {
    const auto all = catalogue();
    const auto it = std::find_if(all.begin(), all.end(), [&](const rule& r) { return id == r.id; });
    return it == all.end() ? nullptr : &*it;
}

} // namespace flm::check
