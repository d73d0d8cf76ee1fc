#pragma once
// Where each variable's value sits in a serialized flm-fmu FMU state, so that tests can craft
// payloads with a valid header (the format is the framework's, documented in
// modelDescription/src/instance.cpp): header = magic u64, version u32, GUID (u64 length + bytes),
// payload size u64; payload = 9 fixed fields (56 bytes), variable count u64, then each variable of
// the table in value-reference order (Real f64, Integer u32, Boolean u32, String u64 + bytes).

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "fmu_harness.hpp"

namespace flm::protocol {

struct state_slot {
    const scalar* variable;
    std::size_t offset; ///< of the value (a String: of its length field)
};

template <class Byte> std::uint64_t read_u64(const std::vector<Byte>& b, std::size_t at) {
    std::uint64_t v = 0;
    std::memcpy(&v, b.data() + at, sizeof v);
    return v;
}
template <class Byte, class T> void write_at(std::vector<Byte>& b, std::size_t at, T v) {
    std::memcpy(b.data() + at, &v, sizeof v);
}

/// The slot of every table variable in `bytes` (an FMI 3.0 description also lists the implicit
/// independent variable, which is not part of the table: it comes after the table's count).
template <class Byte>
std::vector<state_slot> state_slots(const std::vector<Byte>& bytes, const description& md) {
    const std::size_t header = 8 + 4 + 8 + md.guid.size() + 8;
    const std::size_t count_at = header + 56;
    const std::uint64_t count = read_u64(bytes, count_at);
    std::vector<const scalar*> vars;
    for (const auto& v : md.variables)
        vars.push_back(&v);
    std::sort(vars.begin(), vars.end(), [](const scalar* a, const scalar* b) { return a->vr < b->vr; });
    if (count > vars.size())
        throw std::runtime_error("FMU state counts more variables than modelDescription.xml lists");
    std::vector<state_slot> slots;
    std::size_t at = count_at + 8;
    for (std::size_t k = 0; k < count; ++k) {
        const scalar* v = vars[k];
        slots.push_back({v, at});
        if (v->type == "Real" || v->type == "Float64")
            at += 8;
        else if (v->type == "String")
            at += 8 + read_u64(bytes, at);
        else
            at += 4;
    }
    return slots;
}

} // namespace flm::protocol
