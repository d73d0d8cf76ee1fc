#pragma once
// Byte-level writer and reader for FMU states. The reader treats its buffer as untrusted:
// every read is bounds-checked and throws flm::fmu::error on underflow.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace flm::fmu {

class state_writer {
public:
    void put_u32(std::uint32_t v);
    void put_u64(std::uint64_t v);
    void put_double(double v);
    void put_doubles(std::span<const double> v);
    void put_string(const std::string& s);
    [[nodiscard]] const std::vector<char>& bytes() const { return bytes_; }
    [[nodiscard]] std::vector<char>&& take() { return std::move(bytes_); }

private:
    void put_raw(const void* p, std::size_t n);
    std::vector<char> bytes_;
};

class state_reader {
public:
    explicit state_reader(std::span<const char> bytes) : bytes_(bytes) {}
    std::uint32_t get_u32();
    std::uint64_t get_u64();
    double get_double();
    /// Reads exactly out.size() doubles (the writer's count is checked against it).
    void get_doubles(std::span<double> out);
    std::string get_string();
    [[nodiscard]] std::size_t remaining() const { return bytes_.size() - pos_; }

private:
    void get_raw(void* p, std::size_t n);
    std::span<const char> bytes_;
    std::size_t pos_ = 0;
};

} // namespace flm::fmu
