#include "zip_building.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

#include <zip.h>

namespace flm::hardening {
namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in)
        throw std::runtime_error("cannot read " + p.string());
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& p, const std::string& bytes) {
    fs::create_directories(p.parent_path());
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out)
        throw std::runtime_error("cannot write " + p.string());
}

namespace {

// A libzip source that yields `size` zero bytes without ever holding them in memory.
struct zeros_source {
    std::uint64_t size;
    std::uint64_t position = 0;
    zip_error_t error;
};

zip_int64_t zeros_callback(void* user, void* data, zip_uint64_t len, zip_source_cmd_t cmd) {
    auto* z = static_cast<zeros_source*>(user);
    switch (cmd) {
    case ZIP_SOURCE_OPEN:
        z->position = 0;
        return 0;
    case ZIP_SOURCE_READ: {
        const zip_uint64_t n = std::min<zip_uint64_t>(len, z->size - z->position);
        std::memset(data, 0, n);
        z->position += n;
        return static_cast<zip_int64_t>(n);
    }
    case ZIP_SOURCE_CLOSE:
        return 0;
    case ZIP_SOURCE_STAT: {
        auto* st = static_cast<zip_stat_t*>(data);
        zip_stat_init(st);
        st->size = z->size;
        st->valid |= ZIP_STAT_SIZE;
        return sizeof(zip_stat_t);
    }
    case ZIP_SOURCE_ERROR:
        return zip_error_to_data(&z->error, data, len);
    case ZIP_SOURCE_FREE:
        zip_error_fini(&z->error);
        delete z;
        return 0;
    case ZIP_SOURCE_SUPPORTS:
        return zip_source_make_command_bitmap(ZIP_SOURCE_OPEN, ZIP_SOURCE_READ, ZIP_SOURCE_CLOSE,
                                              ZIP_SOURCE_STAT, ZIP_SOURCE_ERROR, ZIP_SOURCE_FREE, -1);
    default:
        zip_error_set(&z->error, ZIP_ER_OPNOTSUPP, 0);
        return -1;
    }
}

std::uint32_t get_u32(const std::string& b, std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k)
        v = (v << 8) | static_cast<unsigned char>(b.at(at + static_cast<std::size_t>(k)));
    return v;
}
unsigned get_u16(const std::string& b, std::size_t at) {
    return static_cast<unsigned char>(b.at(at)) |
           (static_cast<unsigned>(static_cast<unsigned char>(b.at(at + 1))) << 8);
}
void put_u32(std::string& b, std::size_t at, std::uint32_t v) {
    for (std::size_t k = 0; k < 4; ++k)
        b.at(at + k) = static_cast<char>((v >> (8 * k)) & 0xFFu);
}

// Rewrites the declared uncompressed size of `name` in its central and its local header, so that
// both agree with each other (libzip compares them) and both lie about the data.
void lie_about_size(std::string& zip, const std::string& name, std::uint32_t size) {
    const std::size_t eocd = zip.rfind(std::string("PK\x05\x06", 4));
    if (eocd == std::string::npos)
        throw std::runtime_error("no end of central directory");
    const unsigned count = get_u16(zip, eocd + 10);
    std::size_t at = get_u32(zip, eocd + 16);
    for (unsigned i = 0; i < count; ++i) {
        if (get_u32(zip, at) != 0x02014b50u)
            throw std::runtime_error("bad central directory header");
        const unsigned name_len = get_u16(zip, at + 28);
        const unsigned extra_len = get_u16(zip, at + 30);
        const unsigned comment_len = get_u16(zip, at + 32);
        if (zip.compare(at + 46, name_len, name) == 0 && name_len == name.size()) {
            put_u32(zip, at + 24, size);
            const std::size_t local = get_u32(zip, at + 42);
            put_u32(zip, local + 22, size);
            return;
        }
        at += 46 + name_len + extra_len + comment_len;
    }
    throw std::runtime_error("entry " + name + " not found to patch");
}

} // namespace

void write_libzip(const fs::path& file, const std::vector<libzip_entry>& entries) {
    fs::create_directories(file.parent_path());
    fs::remove(file);
    int err = 0;
    zip_t* z = zip_open(file.c_str(), ZIP_CREATE | ZIP_EXCL, &err);
    if (z == nullptr)
        throw std::runtime_error("zip_open failed for " + file.string());
    auto fail = [&](const std::string& what) {
        const std::string why = zip_strerror(z);
        zip_discard(z);
        throw std::runtime_error(file.string() + ": " + what + ": " + why);
    };
    for (const auto& e : entries) {
        zip_source_t* src = nullptr;
        if (e.generated_zeros) {
            auto* state = new zeros_source{*e.generated_zeros, 0, {}};
            zip_error_init(&state->error);
            src = zip_source_function(z, zeros_callback, state);
            if (src == nullptr) {
                zip_error_fini(&state->error);
                delete state;
            }
        } else {
            // libzip copies nothing: the buffer must outlive zip_close, so it frees its own copy.
            void* copy = std::malloc(e.data.empty() ? 1 : e.data.size());
            if (copy != nullptr)
                std::memcpy(copy, e.data.data(), e.data.size());
            src = zip_source_buffer(z, copy, e.data.size(), 1);
            if (src == nullptr)
                std::free(copy);
        }
        if (src == nullptr)
            fail("cannot create source for " + e.name);
        const zip_int64_t index = zip_file_add(z, e.name.c_str(), src, ZIP_FL_ENC_UTF_8);
        if (index < 0) {
            zip_source_free(src);
            fail("cannot add " + e.name);
        }
        const auto i = static_cast<zip_uint64_t>(index);
        // Level 1: fast; zeros still compress about 1000:1.
        if (zip_set_file_compression(z, i, e.deflate ? ZIP_CM_DEFLATE : ZIP_CM_STORE, e.deflate ? 1 : 0) != 0)
            fail("cannot set compression of " + e.name);
        if (e.aes && zip_file_set_encryption(z, i, ZIP_EM_AES_256, "secret") != 0)
            fail("cannot encrypt " + e.name);
    }
    if (zip_close(z) != 0)
        fail("zip_close");
    bool any_lie = false;
    for (const auto& e : entries)
        any_lie = any_lie || e.lie_size.has_value();
    if (!any_lie)
        return;
    std::string bytes = read_bytes(file);
    for (const auto& e : entries)
        if (e.lie_size)
            lie_about_size(bytes, e.name, *e.lie_size);
    write_bytes(file, bytes);
}

} // namespace flm::hardening
