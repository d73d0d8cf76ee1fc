// PE and ELF headers read from hostile bytes: every read goes through `bytes::get`, which refuses
// an offset or a size outside the file, so a corrupt header is a problem, never a crash.
// References: Microsoft's "PE Format" (COFF header, optional header, export directory); the
// System V ABI (ELF header, section headers, .dynsym) and the LSB's symbol versioning
// (.gnu.version, .gnu.version_r: Elfxx_Verneed, Elfxx_Vernaux).

#include "flm/master/platform_binaries.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <fstream>
#include <map>

namespace flm::master {

namespace {

namespace fs = std::filesystem;

/// Little-endian reads with bounds checks; a failed read sets `bad` and returns 0.
class bytes {
public:
    explicit bytes(std::string_view data) : data_(data) {}
    bool bad = false;

    std::uint64_t get(std::uint64_t offset, unsigned size) {
        if (offset > data_.size() || size > data_.size() - offset) {
            bad = true;
            return 0;
        }
        std::uint64_t v = 0;
        for (unsigned k = 0; k < size; ++k)
            v |= static_cast<std::uint64_t>(static_cast<unsigned char>(data_[offset + k])) << (8 * k);
        return v;
    }
    std::uint16_t u16(std::uint64_t offset) { return static_cast<std::uint16_t>(get(offset, 2)); }
    std::uint32_t u32(std::uint64_t offset) { return static_cast<std::uint32_t>(get(offset, 4)); }
    std::uint64_t u64(std::uint64_t offset) { return get(offset, 8); }
    /// A NUL-terminated string at `offset`, at most `limit` bytes after it (nullopt if none ends there).
    std::optional<std::string> c_string(std::uint64_t offset, std::uint64_t limit) {
        if (offset >= data_.size()) {
            bad = true;
            return std::nullopt;
        }
        const std::uint64_t end = std::min<std::uint64_t>(data_.size(), offset + limit);
        const auto nul = data_.find('\0', offset);
        if (nul == std::string_view::npos || nul >= end) {
            bad = true;
            return std::nullopt;
        }
        return std::string(data_.substr(offset, nul - offset));
    }
    std::uint64_t size() const { return data_.size(); }

private:
    std::string_view data_;
};

constexpr std::uint64_t max_name = 4096;       // longest symbol or library name read
constexpr std::uint64_t max_entries = 1 << 20; // symbols, exports, version entries

// --- PE ---

binary_image read_pe(std::string_view data) {
    binary_image img;
    bytes b(data);
    const std::uint32_t pe = b.u32(0x3c);
    if (b.bad || b.u32(pe) != 0x00004550u) { // "PE\0\0"
        img.problem = "an MZ file without a PE header";
        return img;
    }
    const std::uint64_t coff = std::uint64_t{pe} + 4;
    img.machine = b.u16(coff);
    const std::uint16_t sections = b.u16(coff + 2);
    const std::uint16_t optional_size = b.u16(coff + 16);
    img.shared_library = (b.u16(coff + 18) & 0x2000u) != 0; // IMAGE_FILE_DLL
    const std::uint64_t opt = coff + 20;
    const std::uint16_t magic = b.u16(opt);
    if (b.bad || (magic != 0x10b && magic != 0x20b)) {
        img.problem = "a PE file without a PE32 or PE32+ optional header";
        return img;
    }
    img.is_64bit = magic == 0x20b;
    img.kind = binary_image::format::pe;
    const std::uint64_t dirs = opt + (img.is_64bit ? 112 : 96);
    const std::uint32_t dir_count = b.u32(opt + (img.is_64bit ? 108 : 92));
    if (dir_count < 1 || optional_size < dirs - opt + 8)
        return img; // no export directory
    const std::uint32_t export_rva = b.u32(dirs);
    if (export_rva == 0 || b.bad)
        return img;
    // RVA -> file offset through the section table.
    const std::uint64_t table = opt + optional_size;
    auto file_offset = [&](std::uint32_t rva) -> std::optional<std::uint64_t> {
        for (std::uint16_t s = 0; s < sections; ++s) {
            const std::uint64_t h = table + 40ull * s;
            const std::uint32_t vaddr = b.u32(h + 12), raw_size = b.u32(h + 16), raw = b.u32(h + 20);
            if (b.bad)
                return std::nullopt;
            // Data past the raw size is zero-filled in memory: no export table lives there.
            if (rva >= vaddr && rva - vaddr < raw_size)
                return std::uint64_t{raw} + (rva - vaddr);
        }
        return std::nullopt;
    };
    const auto dir = file_offset(export_rva);
    if (!dir) {
        img.problem = "the export directory is outside every section";
        img.kind = binary_image::format::unknown;
        return img;
    }
    const std::uint32_t names = b.u32(*dir + 24);
    const auto name_table = file_offset(b.u32(*dir + 32));
    if (b.bad || names > max_entries || (names > 0 && !name_table)) {
        img.problem = "a corrupt export directory";
        img.kind = binary_image::format::unknown;
        return img;
    }
    for (std::uint32_t k = 0; k < names; ++k) {
        const auto at = file_offset(b.u32(*name_table + 4ull * k));
        auto name = at ? b.c_string(*at, max_name) : std::nullopt;
        if (b.bad || !name) {
            img.problem = "a corrupt export name table";
            img.kind = binary_image::format::unknown;
            img.exports.clear();
            return img;
        }
        img.exports.push_back(std::move(*name));
    }
    return img;
}

// --- ELF ---

struct elf_section {
    std::uint32_t type = 0, link = 0, info = 0;
    std::uint64_t offset = 0, size = 0;
};

binary_image read_elf(std::string_view data) {
    binary_image img;
    bytes b(data);
    const auto cls = static_cast<unsigned char>(data.size() > 4 ? data[4] : 0);
    const auto endian = static_cast<unsigned char>(data.size() > 5 ? data[5] : 0);
    if (cls != 1 && cls != 2) {
        img.problem = "an ELF file of unknown class";
        return img;
    }
    if (endian != 1) {
        img.problem = "a big-endian ELF file";
        return img;
    }
    const bool is64 = cls == 2;
    img.is_64bit = is64;
    img.shared_library = b.u16(16) == 3; // ET_DYN
    img.machine = b.u16(18);
    const std::uint64_t shoff = is64 ? b.u64(0x28) : b.u32(0x20);
    const std::uint16_t shentsize = b.u16(is64 ? 0x3a : 0x2e);
    const std::uint16_t shnum = b.u16(is64 ? 0x3c : 0x30);
    if (b.bad) {
        img.problem = "a truncated ELF header";
        return img;
    }
    img.kind = binary_image::format::elf;
    if (shnum == 0 || shentsize < (is64 ? 64u : 40u))
        return img; // no section headers: versions unknown
    std::vector<elf_section> sections(shnum);
    for (std::uint16_t s = 0; s < shnum; ++s) {
        const std::uint64_t h = shoff + std::uint64_t{shentsize} * s;
        auto& sec = sections[s];
        sec.type = b.u32(h + 4);
        sec.offset = is64 ? b.u64(h + 24) : b.u32(h + 16);
        sec.size = is64 ? b.u64(h + 32) : b.u32(h + 20);
        sec.link = b.u32(is64 ? h + 40 : h + 24);
        sec.info = b.u32(is64 ? h + 44 : h + 28);
    }
    if (b.bad) {
        img.problem = "section headers outside the file";
        img.kind = binary_image::format::unknown;
        return img;
    }
    auto find = [&](std::uint32_t type) -> const elf_section* {
        for (const auto& s : sections)
            if (s.type == type)
                return &s;
        return nullptr;
    };
    const elf_section* dynsym = find(11);           // SHT_DYNSYM
    const elf_section* versym = find(0x6fffffffu);  // SHT_GNU_versym
    const elf_section* verneed = find(0x6ffffffeu); // SHT_GNU_verneed
    if (dynsym == nullptr || dynsym->link >= sections.size())
        return img;
    const elf_section& dynstr = sections[dynsym->link];
    auto string_at = [&](const elf_section& strtab, std::uint64_t offset) -> std::optional<std::string> {
        if (offset >= strtab.size)
            return std::nullopt;
        return b.c_string(strtab.offset + offset, std::min(max_name, strtab.size - offset));
    };
    // Version index -> (library, version) from .gnu.version_r.
    std::map<std::uint16_t, std::size_t> need_of_index;
    if (verneed != nullptr && verneed->link < sections.size()) {
        img.has_version_table = true;
        const elf_section& strtab = sections[verneed->link];
        std::uint64_t at = verneed->offset;
        for (std::uint32_t n = 0; n < std::min<std::uint32_t>(verneed->info, max_entries); ++n) {
            const std::uint16_t count = b.u16(at + 2);
            const auto library = string_at(strtab, b.u32(at + 4));
            const std::uint32_t aux = b.u32(at + 8), next = b.u32(at + 12);
            std::uint64_t a = at + aux;
            for (std::uint16_t k = 0; k < count && !b.bad; ++k) {
                const std::uint16_t index = b.u16(a + 6);
                const auto version = string_at(strtab, b.u32(a + 8));
                if (!library || !version)
                    break;
                need_of_index[static_cast<std::uint16_t>(index & 0x7fff)] = img.needs.size();
                img.needs.push_back({*library, *version, {}});
                const std::uint32_t step = b.u32(a + 12);
                if (step == 0)
                    break;
                a += step;
            }
            if (b.bad || !library) {
                img.problem = "a corrupt .gnu.version_r section";
                img.kind = binary_image::format::unknown;
                img.needs.clear();
                return img;
            }
            if (next == 0)
                break;
            at += next;
        }
    }
    const std::uint64_t entsize = is64 ? 24 : 16;
    const std::uint64_t count = std::min<std::uint64_t>(dynsym->size / entsize, max_entries);
    for (std::uint64_t i = 0; i < count; ++i) {
        const std::uint64_t s = dynsym->offset + i * entsize;
        const std::uint32_t name_offset = b.u32(s);
        const auto info = static_cast<std::uint8_t>(b.get(is64 ? s + 4 : s + 12, 1));
        const std::uint16_t shndx = b.u16(is64 ? s + 6 : s + 14);
        if (b.bad)
            break;
        if (name_offset == 0)
            continue;
        const auto name = string_at(dynstr, name_offset);
        if (!name)
            continue;
        const unsigned bind = info >> 4, type = info & 0xfu;
        if (shndx != 0) {
            if ((bind == 1 || bind == 2) && type == 2) // GLOBAL/WEAK FUNC
                img.exports.push_back(*name);
            continue;
        }
        if (versym == nullptr || i * 2 + 2 > versym->size)
            continue;
        const auto index = static_cast<std::uint16_t>(b.u16(versym->offset + i * 2) & 0x7fff);
        if (auto it = need_of_index.find(index); it != need_of_index.end())
            img.needs[it->second].symbols.push_back(*name);
    }
    if (b.bad) {
        img.problem = "a corrupt dynamic symbol table";
        img.kind = binary_image::format::unknown;
        img.exports.clear();
        img.needs.clear();
    }
    return img;
}

} // namespace

binary_image read_binary_image(std::string_view data) {
    if (data.size() >= 2 && data[0] == 'M' && data[1] == 'Z')
        return read_pe(data);
    if (data.size() >= 4 && data.substr(0, 4) == "\x7f"
                                                 "ELF")
        return read_elf(data);
    binary_image img;
    img.problem = "neither a PE nor an ELF file";
    return img;
}

binary_image read_binary_file(const fs::path& file, std::uintmax_t max_bytes) {
    binary_image img;
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (ec) {
        img.problem = "cannot read: " + ec.message();
        return img;
    }
    if (size > max_bytes) {
        img.problem = std::to_string(size) + " bytes is too large";
        return img;
    }
    std::ifstream in(file, std::ios::binary);
    std::string data(static_cast<std::size_t>(size), '\0');
    if (!in.read(data.data(), static_cast<std::streamsize>(size))) {
        img.problem = "cannot read";
        return img;
    }
    return read_binary_image(data);
}

std::string machine_name(const binary_image& image) {
    if (image.kind == binary_image::format::pe) {
        switch (image.machine) {
        case 0x8664:
            return "AMD64";
        case 0x14c:
            return "i386";
        case 0xaa64:
            return "ARM64";
        case 0x1c4:
            return "ARMv7";
        }
    } else if (image.kind == binary_image::format::elf) {
        switch (image.machine) {
        case 62:
            return "x86-64";
        case 3:
            return "i386";
        case 183:
            return "AArch64";
        case 40:
            return "ARM";
        }
    }
    char buf[16];
    const auto r = std::to_chars(buf, buf + sizeof buf, image.machine, 16);
    return "machine 0x" + std::string(buf, r.ptr);
}

std::string describe(const binary_image& image) {
    switch (image.kind) {
    case binary_image::format::pe:
        return std::string(image.is_64bit ? "PE32+ " : "PE32 ") + machine_name(image) +
               (image.shared_library ? " DLL" : " executable");
    case binary_image::format::elf:
        return std::string(image.is_64bit ? "ELF64 " : "ELF32 ") + machine_name(image) +
               (image.shared_library ? " shared object" : " (not a shared object)");
    case binary_image::format::unknown:
        break;
    }
    return "unreadable (" + image.problem + ")";
}

std::optional<std::pair<int, int>> glibc_version(std::string_view text) {
    if (text.substr(0, 6) == "GLIBC_")
        text.remove_prefix(6);
    int major = 0, minor = 0;
    const char* end = text.data() + text.size();
    auto r = std::from_chars(text.data(), end, major);
    if (r.ec != std::errc{} || r.ptr == end || *r.ptr != '.')
        return std::nullopt;
    r = std::from_chars(r.ptr + 1, end, minor);
    if (r.ec != std::errc{})
        return std::nullopt;
    // A third component counts as its minor version: GLIBC_2.2.5 is 2.2.
    if (r.ptr != end && *r.ptr != '.')
        return std::nullopt;
    return std::pair(major, minor);
}

const binary_image::version_need* newest_glibc(const binary_image& image) {
    const binary_image::version_need* newest = nullptr;
    std::pair<int, int> version;
    for (const auto& n : image.needs)
        if (auto v = glibc_version(n.version); v && (newest == nullptr || *v > version)) {
            newest = &n;
            version = *v;
        }
    return newest;
}

std::vector<std::string> symbols_above_glibc(const binary_image& image, std::pair<int, int> floor) {
    std::vector<std::string> out;
    for (const auto& n : image.needs)
        if (auto v = glibc_version(n.version); v && *v > floor)
            for (const auto& s : n.symbols)
                out.push_back(s + "@" + n.version);
    return out;
}

std::optional<std::string> binary_file_name(std::string_view platform, std::string_view model_identifier) {
    static constexpr std::array<std::pair<std::string_view, std::string_view>, 6> extensions = {
        {{"win32", ".dll"},
         {"win64", ".dll"},
         {"linux32", ".so"},
         {"linux64", ".so"},
         {"darwin32", ".dylib"},
         {"darwin64", ".dylib"}}};
    for (const auto& [name, ext] : extensions)
        if (platform == name)
            return std::string(model_identifier) + std::string(ext);
    return std::nullopt;
}

namespace {
constexpr std::array<std::string_view, 8> fmi3_architectures = {"aarch32", "aarch64", "riscv32", "riscv64",
                                                                "x86",     "x86_64",  "ppc32",   "ppc64"};
constexpr std::array<std::pair<std::string_view, std::string_view>, 3> fmi3_systems = {
    {{"darwin", ".dylib"}, {"linux", ".so"}, {"windows", ".dll"}}};

/// The extension of <arch>-<sys>[-...]'s shared library, and whether an ABI part follows; nullopt for
/// another name.
std::optional<std::pair<std::string_view, bool>> fmi3_tuple(std::string_view name) {
    const auto dash = name.find('-');
    if (dash == std::string_view::npos || std::find(fmi3_architectures.begin(), fmi3_architectures.end(),
                                                    name.substr(0, dash)) == fmi3_architectures.end())
        return std::nullopt;
    const std::string_view rest = name.substr(dash + 1);
    const auto next = rest.find('-');
    const std::string_view sys = rest.substr(0, next);
    for (const auto& [s, ext] : fmi3_systems)
        if (sys == s && (next == std::string_view::npos || next + 1 < rest.size()))
            return std::pair(ext, next != std::string_view::npos);
    return std::nullopt;
}
} // namespace

bool is_fmi3_platform_tuple(std::string_view name) {
    return fmi3_tuple(name).has_value();
}

std::optional<std::string> fmi3_binary_file_name(std::string_view tuple, std::string_view model_identifier) {
    const auto t = fmi3_tuple(tuple);
    if (!t || t->second)
        return std::nullopt;
    return std::string(model_identifier) + std::string(t->first);
}

std::vector<platform_binary> list_platform_binaries(const fs::path& fmu_root,
                                                    std::string_view model_identifier, bool fmi3) {
    std::vector<platform_binary> out;
    std::error_code ec;
    const fs::path binaries = fmu_root / "binaries";
    if (!fs::is_directory(binaries, ec))
        return out;
    for (const auto& dir : fs::directory_iterator(binaries, ec)) {
        if (!dir.is_directory(ec))
            continue;
        platform_binary p;
        p.platform = dir.path().filename().string();
        const auto expected = fmi3 ? fmi3_binary_file_name(p.platform, model_identifier)
                                   : binary_file_name(p.platform, model_identifier);
        p.known_platform = expected.has_value();
        for (const auto& f : fs::directory_iterator(dir.path(), ec)) {
            if (!f.is_regular_file(ec))
                continue;
            if (expected && f.path().filename() == *expected)
                p.file = f.path();
            else
                ++p.other_files;
        }
        out.push_back(std::move(p));
    }
    std::sort(out.begin(), out.end(),
              [](const platform_binary& a, const platform_binary& b) { return a.platform < b.platform; });
    return out;
}

} // namespace flm::master
