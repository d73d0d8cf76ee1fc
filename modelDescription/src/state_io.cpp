#include "flm/fmu/state_io.hpp"

#include <cstring>
#include <string>

#include "flm/fmu/errors.hpp"

namespace flm::fmu {

void state_writer::put_raw(const void* p, std::size_t n) {
    if (n == 0)
        return;
    const auto* c = static_cast<const char*>(p);
    bytes_.insert(bytes_.end(), c, c + n);
}
void state_writer::put_u32(std::uint32_t v) {
    put_raw(&v, sizeof v);
}
void state_writer::put_u64(std::uint64_t v) {
    put_raw(&v, sizeof v);
}
void state_writer::put_double(double v) {
    put_raw(&v, sizeof v);
}
void state_writer::put_doubles(std::span<const double> v) {
    put_u64(v.size());
    put_raw(v.data(), v.size_bytes());
}
void state_writer::put_string(const std::string& s) {
    put_u64(s.size());
    put_raw(s.data(), s.size());
}

void state_reader::get_raw(void* p, std::size_t n) {
    if (n == 0)
        return; // memcpy with a null pointer is undefined even for 0 bytes
    if (n > remaining()) {
        throw error("FMU state is truncated: needed " + std::to_string(n) + " more bytes at offset " +
                    std::to_string(pos_) + ", " + std::to_string(remaining()) + " left");
    }
    std::memcpy(p, bytes_.data() + pos_, n);
    pos_ += n;
}
std::uint32_t state_reader::get_u32() {
    std::uint32_t v = 0;
    get_raw(&v, sizeof v);
    return v;
}
std::uint64_t state_reader::get_u64() {
    std::uint64_t v = 0;
    get_raw(&v, sizeof v);
    return v;
}
double state_reader::get_double() {
    double v = 0.0;
    get_raw(&v, sizeof v);
    return v;
}
void state_reader::get_doubles(std::span<double> out) {
    const auto n = get_u64();
    if (n != out.size()) {
        throw error("FMU state holds " + std::to_string(n) + " values where " + std::to_string(out.size()) +
                    " were expected");
    }
    get_raw(out.data(), out.size_bytes());
}
std::string state_reader::get_string() {
    const auto n = get_u64();
    if (n > remaining())
        throw error("FMU state is truncated inside a string");
    std::string s(static_cast<std::size_t>(n), '\0');
    get_raw(s.data(), s.size());
    return s;
}

} // namespace flm::fmu
