#pragma once
// Small PE and ELF files made in memory for the platform rules, so that the tests need neither
// mingw nor a foreign toolchain: a PE DLL with an export table (the headers Windows' loader and
// objdump -p read), and an ELF shared object with .dynsym, .gnu.version and .gnu.version_r (what
// objdump -T reads for "calloc@GLIBC_2.2.5").

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace flm::check::test {

inline void put(std::string& s, std::size_t at, std::uint64_t v, unsigned size) {
    if (s.size() < at + size)
        s.resize(at + size, '\0');
    for (unsigned k = 0; k < size; ++k)
        s[at + k] = static_cast<char>((v >> (8 * k)) & 0xFF);
}

/// The 34 functions of the FMI 2.0 common and co-simulation interface.
inline std::vector<std::string> fmi2_functions() {
    return {"fmi2GetTypesPlatform",
            "fmi2GetVersion",
            "fmi2SetDebugLogging",
            "fmi2Instantiate",
            "fmi2FreeInstance",
            "fmi2SetupExperiment",
            "fmi2EnterInitializationMode",
            "fmi2ExitInitializationMode",
            "fmi2Terminate",
            "fmi2Reset",
            "fmi2GetReal",
            "fmi2GetInteger",
            "fmi2GetBoolean",
            "fmi2GetString",
            "fmi2SetReal",
            "fmi2SetInteger",
            "fmi2SetBoolean",
            "fmi2SetString",
            "fmi2GetFMUstate",
            "fmi2SetFMUstate",
            "fmi2FreeFMUstate",
            "fmi2SerializedFMUstateSize",
            "fmi2SerializeFMUstate",
            "fmi2DeSerializeFMUstate",
            "fmi2GetDirectionalDerivative",
            "fmi2SetRealInputDerivatives",
            "fmi2GetRealOutputDerivatives",
            "fmi2DoStep",
            "fmi2CancelStep",
            "fmi2GetStatus",
            "fmi2GetRealStatus",
            "fmi2GetIntegerStatus",
            "fmi2GetBooleanStatus",
            "fmi2GetStringStatus"};
}

/// The 62 functions of the FMI 3.0 common and co-simulation interface (fmi3Functions.h without
/// fmi3InstantiateModelExchange, fmi3InstantiateScheduledExecution and the Model Exchange and
/// Scheduled Execution functions).
inline std::vector<std::string> fmi3_functions() {
    std::vector<std::string> out = {"fmi3GetVersion",
                                    "fmi3SetDebugLogging",
                                    "fmi3InstantiateCoSimulation",
                                    "fmi3FreeInstance",
                                    "fmi3EnterInitializationMode",
                                    "fmi3ExitInitializationMode",
                                    "fmi3EnterEventMode",
                                    "fmi3Terminate",
                                    "fmi3Reset",
                                    "fmi3GetNumberOfVariableDependencies",
                                    "fmi3GetVariableDependencies",
                                    "fmi3GetFMUState",
                                    "fmi3SetFMUState",
                                    "fmi3FreeFMUState",
                                    "fmi3SerializedFMUStateSize",
                                    "fmi3SerializeFMUState",
                                    "fmi3DeserializeFMUState",
                                    "fmi3GetDirectionalDerivative",
                                    "fmi3GetAdjointDerivative",
                                    "fmi3EnterConfigurationMode",
                                    "fmi3ExitConfigurationMode",
                                    "fmi3GetIntervalDecimal",
                                    "fmi3GetIntervalFraction",
                                    "fmi3GetShiftDecimal",
                                    "fmi3GetShiftFraction",
                                    "fmi3SetIntervalDecimal",
                                    "fmi3SetIntervalFraction",
                                    "fmi3SetShiftDecimal",
                                    "fmi3SetShiftFraction",
                                    "fmi3EvaluateDiscreteStates",
                                    "fmi3UpdateDiscreteStates",
                                    "fmi3EnterStepMode",
                                    "fmi3GetOutputDerivatives",
                                    "fmi3DoStep"};
    for (const char* type : {"Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32",
                             "Int64", "UInt64", "Boolean", "String", "Binary", "Clock"}) {
        out.push_back(std::string("fmi3Get") + type);
        out.push_back(std::string("fmi3Set") + type);
    }
    return out;
}

/// A PE DLL (PE32+ when `pe32_plus`, else PE32) for `machine` (0x8664 AMD64, 0x14c i386) with one
/// section holding an export directory that names `exports`.
inline std::string pe_dll(bool pe32_plus, std::uint16_t machine, const std::vector<std::string>& exports,
                          bool dll = true) {
    std::string f;
    f += "MZ";
    const std::size_t pe = 0x80;
    put(f, 0x3c, pe, 4);
    put(f, pe, 0x00004550u, 4); // "PE\0\0"
    const std::size_t coff = pe + 4;
    const unsigned optional_size = (pe32_plus ? 112u : 96u) + 16u * 8u;
    put(f, coff, machine, 2);
    put(f, coff + 2, 1, 2); // one section
    put(f, coff + 16, optional_size, 2);
    put(f, coff + 18, 0x0002u | (dll ? 0x2000u : 0u) | (pe32_plus ? 0x0020u : 0x0100u), 2);
    const std::size_t opt = coff + 20;
    put(f, opt, pe32_plus ? 0x20b : 0x10b, 2);
    put(f, opt + (pe32_plus ? 108 : 92), 16, 4); // NumberOfRvaAndSizes
    const std::uint32_t rva = 0x1000, raw = 0x200;
    // The export directory, its three tables, the DLL's name and the exported names.
    std::string edata(40, '\0');
    const auto n = static_cast<std::uint32_t>(exports.size());
    const std::uint32_t functions = 40, names = functions + 4 * n, ordinals = names + 4 * n;
    std::uint32_t strings = ordinals + 2 * n;
    std::string text = "fixture.dll";
    text += '\0';
    std::vector<std::uint32_t> name_at;
    for (const auto& e : exports) {
        name_at.push_back(strings + static_cast<std::uint32_t>(text.size()));
        text += e;
        text += '\0';
    }
    put(edata, 12, rva + strings, 4); // Name
    put(edata, 16, 1, 4);             // Base
    put(edata, 20, n, 4);             // NumberOfFunctions
    put(edata, 24, n, 4);             // NumberOfNames
    put(edata, 28, rva + functions, 4);
    put(edata, 32, rva + names, 4);
    put(edata, 36, rva + ordinals, 4);
    for (std::uint32_t k = 0; k < n; ++k) {
        put(edata, functions + 4 * k, 0x2000 + 16 * k, 4);
        put(edata, names + 4 * k, rva + name_at[k], 4);
        put(edata, ordinals + 2 * k, k, 2);
    }
    edata.resize(strings);
    edata += text;
    put(f, opt + (pe32_plus ? 112 : 96), rva, 4); // data directory 0: exports
    put(f, opt + (pe32_plus ? 116 : 100), static_cast<std::uint32_t>(edata.size()), 4);
    const std::size_t section = opt + optional_size;
    f.resize(section + 40, '\0');
    f.replace(section, 6, ".edata");
    const auto raw_size = static_cast<std::uint32_t>((edata.size() + 0x1ff) & ~std::size_t{0x1ff});
    put(f, section + 8, static_cast<std::uint32_t>(edata.size()), 4); // VirtualSize
    put(f, section + 12, rva, 4);
    put(f, section + 16, raw_size, 4);
    put(f, section + 20, raw, 4);
    put(f, section + 36, 0x40000040u, 4);
    f.resize(raw, '\0');
    f += edata;
    f.resize(raw + raw_size, '\0');
    return f;
}

struct elf_symbol {
    std::string name;
    std::string library;  ///< for an undefined symbol with a version: "libc.so.6"
    std::string version;  ///< "GLIBC_2.34"; empty: no version
    bool defined = false; ///< a function the object exports
};

/// An ELF64 x86-64 (or `machine`) shared object with .dynsym, .dynstr, .gnu.version and
/// .gnu.version_r for `symbols`.
inline std::string elf_shared_object(const std::vector<elf_symbol>& symbols, std::uint16_t machine = 62) {
    std::string dynstr(1, '\0');
    auto str = [&](const std::string& s) {
        const auto at = static_cast<std::uint32_t>(dynstr.size());
        dynstr += s;
        dynstr += '\0';
        return at;
    };
    // Versions by library, numbered from 2 (0 and 1 are local and global).
    std::map<std::string, std::map<std::string, std::uint16_t>> versions;
    std::uint16_t next_index = 2;
    for (const auto& s : symbols)
        if (!s.defined && !s.version.empty() && versions[s.library].count(s.version) == 0)
            versions[s.library][s.version] = next_index++;
    std::string dynsym(24, '\0');
    std::string versym(2, '\0');
    for (const auto& s : symbols) {
        std::string e(24, '\0');
        put(e, 0, str(s.name), 4);
        e[4] = static_cast<char>(0x12); // GLOBAL FUNC
        put(e, 6, s.defined ? 1 : 0, 2);
        dynsym += e;
        std::string v(2, '\0');
        put(v, 0, s.defined || s.version.empty() ? 1 : versions[s.library][s.version], 2);
        versym += v;
    }
    std::string verneed;
    std::size_t remaining = versions.size();
    for (const auto& [library, list] : versions) {
        std::string need(16, '\0');
        put(need, 0, 1, 2);
        put(need, 2, list.size(), 2);
        put(need, 4, str(library), 4);
        put(need, 8, 16, 4);
        put(need, 12, --remaining == 0 ? 0 : 16 + 16 * list.size(), 4);
        std::size_t left = list.size();
        for (const auto& [version, index] : list) {
            std::string aux(16, '\0');
            put(aux, 6, index, 2);
            put(aux, 8, str(version), 4);
            put(aux, 12, --left == 0 ? 0 : 16, 4);
            need += aux;
        }
        verneed += need;
    }
    const std::string shstrtab =
        std::string("\0.dynsym\0.dynstr\0.gnu.version\0.gnu.version_r\0.shstrtab\0", 55);
    std::string f(64, '\0');
    f.replace(0, 4,
              "\x7f"
              "ELF");
    f[4] = 2; // ELFCLASS64
    f[5] = 1; // little-endian
    f[6] = 1;
    put(f, 16, 3, 2); // ET_DYN
    put(f, 18, machine, 2);
    put(f, 20, 1, 4);
    put(f, 52, 64, 2);
    put(f, 58, 64, 2);
    struct section {
        std::uint32_t name, type, link, info;
        std::string data;
    };
    const std::vector<section> sections = {
        {0, 0, 0, 0, ""},
        {1, 11, 2, 1, dynsym},
        {9, 3, 0, 0, dynstr},
        {17, 0x6fffffffu, 1, 0, versym},
        {30, 0x6ffffffeu, 2, static_cast<std::uint32_t>(versions.size()), verneed},
        {45, 3, 0, 0, shstrtab},
    };
    std::vector<std::size_t> offsets;
    for (const auto& s : sections) {
        while (f.size() % 8 != 0)
            f += '\0';
        offsets.push_back(f.size());
        f += s.data;
    }
    while (f.size() % 8 != 0)
        f += '\0';
    put(f, 40, f.size(), 8); // e_shoff
    put(f, 60, sections.size(), 2);
    put(f, 62, sections.size() - 1, 2);
    for (std::size_t k = 0; k < sections.size(); ++k) {
        std::string h(64, '\0');
        put(h, 0, sections[k].name, 4);
        put(h, 4, sections[k].type, 4);
        put(h, 24, k == 0 ? 0 : offsets[k], 8);
        put(h, 32, sections[k].data.size(), 8);
        put(h, 40, sections[k].link, 4);
        put(h, 44, sections[k].info, 4);
        put(h, 56, sections[k].type == 11 ? 24 : 0, 8);
        f += h;
    }
    return f;
}

/// An ELF32 header only (no sections): enough to tell its class and machine.
inline std::string elf32_header(std::uint16_t machine) {
    std::string f(52, '\0');
    f.replace(0, 4,
              "\x7f"
              "ELF");
    f[4] = 1;
    f[5] = 1;
    f[6] = 1;
    put(f, 16, 3, 2);
    put(f, 18, machine, 2);
    return f;
}

} // namespace flm::check::test
