#include "flm/fmu/guid.hpp"

#include <cstdint>
#include <cstdio>
#include <string_view>

#include "flm/fmu/number_format.hpp"

namespace flm::fmu {
namespace {

std::uint64_t fnv1a(std::string_view text, std::uint64_t basis) {
    std::uint64_t h = basis;
    for (const unsigned char c : text) {
        h ^= c;
        h *= 0x100000001b3ULL;
    }
    return h;
}

// Fields are length-prefixed so that no two different tables give the same text.
void field(std::string& out, std::string_view v) {
    out += std::to_string(v.size());
    out += ':';
    out += v;
    out += ';';
}

} // namespace

std::string canonical_interface(const model_info& info, const variable_table& table, fmi_standard standard) {
    std::string t;
    field(t, standard == fmi_standard::fmi2 ? "fmi2-cs" : "fmi3-cs");
    field(t, info.model_identifier);
    field(t, info.model_name);
    const auto& c = info.caps;
    field(t, std::to_string(c.can_handle_variable_step) + std::to_string(c.can_interpolate_inputs) +
                 std::to_string(c.max_output_derivative_order) + std::to_string(c.can_get_and_set_fmu_state) +
                 std::to_string(c.can_serialize_fmu_state));
    for (const auto& v : table.entries()) {
        const auto& s = v.spec;
        field(t, s.name);
        field(t, std::to_string(s.value_reference));
        field(t, to_string(s.type));
        field(t, to_string(s.causality));
        field(t, to_string(s.variability));
        field(t, to_string(s.initial));
        field(t, value_text(v.ref));
        field(t, s.unit);
        field(t, s.display_unit);
        field(t, s.description);
        field(t, s.min ? format_double(*s.min) : "");
        field(t, s.max ? format_double(*s.max) : "");
        for (const auto& d : s.dependencies)
            field(t, d);
        field(t, "|");
    }
    return t;
}

std::string interface_guid(const model_info& info, const variable_table& table, fmi_standard standard) {
    const std::string text = canonical_interface(info, table, standard);
    const std::uint64_t a = fnv1a(text, 0xcbf29ce484222325ULL);
    const std::uint64_t b = fnv1a(text, 0x84222325cbf29ce4ULL);
    char buf[40];
    std::snprintf(buf, sizeof buf, "{%08x-%04x-%04x-%04x-%012llx}", static_cast<unsigned>(a >> 32),
                  static_cast<unsigned>((a >> 16) & 0xffffU), static_cast<unsigned>(a & 0xffffU),
                  static_cast<unsigned>(b >> 48), static_cast<unsigned long long>(b & 0xffffffffffffULL));
    return buf;
}

std::uint64_t instance_tag(const std::string& guid) {
    // A basis of its own, so that the tag is not a word of the GUID text itself.
    return fnv1a(guid, 0x464c4d2d54414721ULL) | 1U;
}

} // namespace flm::fmu
