#pragma once
// Building hostile zip files at test time. Two writers on purpose:
//  * libzip for archives a real zip tool would write (deflate, AES encryption, a 1 GiB entry
//    streamed from a generator), optionally with sizes patched afterwards to make them lie;
//  * the raw writer of the master's unit tests (tests/unit/master/test_support.hpp) for what no
//    zip tool writes: `..` and absolute names, symlink modes, duplicate names, the encryption flag.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace flm::hardening {

struct libzip_entry {
    std::string name;
    std::string data;
    bool deflate = true;
    bool aes = false;                             ///< AES-256 with a password
    std::optional<std::uint64_t> generated_zeros; ///< instead of data: this many zero bytes, streamed
    std::optional<std::uint32_t> lie_size;        ///< patch the declared uncompressed size afterwards
};

/// An ordinary deflated entry.
inline libzip_entry entry(std::string name, std::string data) {
    libzip_entry e;
    e.name = std::move(name);
    e.data = std::move(data);
    return e;
}

/// Writes `entries` with libzip; throws std::runtime_error on failure.
void write_libzip(const std::filesystem::path& file, const std::vector<libzip_entry>& entries);

std::string read_bytes(const std::filesystem::path& p);
void write_bytes(const std::filesystem::path& p, const std::string& bytes);

} // namespace flm::hardening
