#pragma once
// Helpers for the master's unit tests: temporary folders, files, a tiny zip writer (so that the
// archive tests can build malformed zips that no zip tool would write).

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "flm/master/fmu_archive.hpp"

namespace flm::master::test {

inline void write_file(const std::filesystem::path& p, const std::string& text) {
    std::filesystem::create_directories(p.parent_path());
    std::ofstream out(p, std::ios::binary);
    out << text;
}

inline std::string read_file(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct zip_entry {
    std::string name;
    std::string data;
    std::uint32_t unix_mode = 0100644;         ///< S_IFLNK for a symlink, 040755 for a folder
    std::uint16_t flags = 0;                   ///< bit 0: encrypted
    std::uint32_t declared_size = 0xFFFFFFFFu; ///< override of the uncompressed size (else the real one)
    bool corrupt_crc = false;
};

inline std::uint32_t crc32(const std::string& data) {
    std::uint32_t crc = 0xFFFFFFFFu;
    for (unsigned char c : data) {
        crc ^= c;
        for (int k = 0; k < 8; ++k)
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

/// Writes a zip with stored (uncompressed) entries, exactly as described.
inline void write_zip(const std::filesystem::path& file, const std::vector<zip_entry>& entries) {
    std::string out;
    std::string central;
    auto u16 = [](std::string& s, unsigned v) {
        s += static_cast<char>(v & 0xFF);
        s += static_cast<char>((v >> 8) & 0xFF);
    };
    auto u32 = [](std::string& s, std::uint32_t v) {
        for (int k = 0; k < 4; ++k)
            s += static_cast<char>((v >> (8 * k)) & 0xFF);
    };
    for (const auto& e : entries) {
        const std::uint32_t offset = static_cast<std::uint32_t>(out.size());
        const std::uint32_t crc = crc32(e.data) ^ (e.corrupt_crc ? 1u : 0u);
        const std::uint32_t size = static_cast<std::uint32_t>(e.data.size());
        const std::uint32_t usize = e.declared_size != 0xFFFFFFFFu ? e.declared_size : size;
        u32(out, 0x04034b50u);
        u16(out, 20);
        u16(out, e.flags);
        u16(out, 0);
        u16(out, 0);
        u16(out, 0x21);
        u32(out, crc);
        u32(out, size);
        u32(out, usize);
        u16(out, static_cast<unsigned>(e.name.size()));
        u16(out, 0);
        out += e.name;
        out += e.data;
        u32(central, 0x02014b50u);
        u16(central, (3u << 8) | 20u); // made by Unix
        u16(central, 20);
        u16(central, e.flags);
        u16(central, 0);
        u16(central, 0);
        u16(central, 0x21);
        u32(central, crc);
        u32(central, size);
        u32(central, usize);
        u16(central, static_cast<unsigned>(e.name.size()));
        u16(central, 0);
        u16(central, 0);
        u16(central, 0);
        u16(central, 0);
        u32(central, e.unix_mode << 16);
        u32(central, offset);
        central += e.name;
    }
    const std::uint32_t cd_offset = static_cast<std::uint32_t>(out.size());
    out += central;
    u32(out, 0x06054b50u);
    u16(out, 0);
    u16(out, 0);
    u16(out, static_cast<unsigned>(entries.size()));
    u16(out, static_cast<unsigned>(entries.size()));
    u32(out, static_cast<std::uint32_t>(central.size()));
    u32(out, cd_offset);
    u16(out, 0);
    write_file(file, out);
}

/// "c12": built by appending (GCC 12 warns falsely on "literal" + std::string&& at -O3).
inline std::string numbered(const char* prefix, std::size_t i) {
    std::string s(prefix);
    s += std::to_string(i);
    return s;
}

inline std::filesystem::path fixture(const std::string& name) {
    return std::filesystem::path(FLM_FIXTURE_DIR) / name;
}

} // namespace flm::master::test
