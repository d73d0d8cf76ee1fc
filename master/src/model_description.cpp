#include "flm/master/model_description.hpp"

// The model-description structs: names of the enums, lookups, and the master's use of the reader
// (model_description_reader.cpp).

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <functional>
#include <tuple>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"

namespace flm::master {

const char* to_string(var_type t) noexcept {
    switch (t) {
    case var_type::real:
        return "Real";
    case var_type::integer:
        return "Integer";
    case var_type::boolean:
        return "Boolean";
    case var_type::string:
        return "String";
    case var_type::enumeration:
        return "Enumeration";
    case var_type::binary:
        return "Binary";
    }
    return "?";
}

const char* to_string(causality c) noexcept {
    switch (c) {
    case causality::parameter:
        return "parameter";
    case causality::calculated_parameter:
        return "calculatedParameter";
    case causality::input:
        return "input";
    case causality::output:
        return "output";
    case causality::local:
        return "local";
    case causality::independent:
        return "independent";
    }
    return "?";
}

const char* to_string(variability v) noexcept {
    switch (v) {
    case variability::constant:
        return "constant";
    case variability::fixed:
        return "fixed";
    case variability::tunable:
        return "tunable";
    case variability::discrete:
        return "discrete";
    case variability::continuous:
        return "continuous";
    }
    return "?";
}

const char* to_string(initial_kind i) noexcept {
    switch (i) {
    case initial_kind::none:
        return "";
    case initial_kind::exact:
        return "exact";
    case initial_kind::approx:
        return "approx";
    case initial_kind::calculated:
        return "calculated";
    }
    return "?";
}

std::string to_string(const value& v) {
    struct visitor {
        std::string operator()(double x) const { return format_real(x); }
        std::string operator()(int x) const { return std::to_string(x); }
        std::string operator()(bool x) const { return x ? "true" : "false"; }
        std::string operator()(const std::string& s) const { return s; }
        std::string operator()(float x) const { return format_float32(x); }
        std::string operator()(std::int64_t x) const { return std::to_string(x); }
        std::string operator()(std::uint64_t x) const { return std::to_string(x); }
        std::string operator()(const binary_value& b) const { return to_hex(b); }
    };
    return std::visit(visitor{}, v);
}

const char* fmi3_type_name(var_type t, number_type n) noexcept {
    switch (n) {
    case number_type::native:
        break;
    case number_type::float32:
        return "Float32";
    case number_type::int8:
        return "Int8";
    case number_type::uint8:
        return "UInt8";
    case number_type::int16:
        return "Int16";
    case number_type::uint16:
        return "UInt16";
    case number_type::uint32:
        return "UInt32";
    case number_type::int64:
        return "Int64";
    case number_type::uint64:
        return "UInt64";
    }
    // The native widths; the other types have FMI 2.0's names (Binary has no FMI 2.0 twin).
    return t == var_type::real ? "Float64" : t == var_type::integer ? "Int32" : to_string(t);
}

std::string to_hex(const binary_value& bytes) {
    std::string out(2 * bytes.size(), '0');
    format_hex_to(out.data(), bytes);
    return out;
}

std::optional<binary_value> parse_hex(std::string_view text) {
    text = trim(text);
    if (text.size() % 2 != 0)
        return std::nullopt;
    auto digit = [](char c) -> int {
        return c >= '0' && c <= '9'   ? c - '0'
               : c >= 'a' && c <= 'f' ? c - 'a' + 10
               : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                      : -1;
    };
    binary_value out(text.size() / 2);
    for (std::size_t k = 0; k < out.size(); ++k) {
        const int hi = digit(text[2 * k]), lo = digit(text[2 * k + 1]);
        if (hi < 0 || lo < 0)
            return std::nullopt;
        out[k] = static_cast<std::uint8_t>(hi * 16 + lo);
    }
    return out;
}

namespace {

/// The range of integer type `n`: lowest (signed) and highest (unsigned), so every width fits.
struct integer_bounds {
    std::int64_t lo;
    std::uint64_t hi;
};

integer_bounds bounds_of(number_type n) noexcept {
    switch (n) {
    case number_type::int8:
        return {INT8_MIN, INT8_MAX};
    case number_type::uint8:
        return {0, UINT8_MAX};
    case number_type::int16:
        return {INT16_MIN, INT16_MAX};
    case number_type::uint16:
        return {0, UINT16_MAX};
    case number_type::uint32:
        return {0, UINT32_MAX};
    case number_type::int64:
        return {INT64_MIN, INT64_MAX};
    case number_type::uint64:
        return {0, UINT64_MAX};
    case number_type::native:
    case number_type::float32:
        break;
    }
    return {INT32_MIN, INT32_MAX};
}

value canonical(number_type n, std::int64_t x) noexcept {
    if (n == number_type::uint32 || n == number_type::int64)
        return x;
    if (n == number_type::uint64)
        return static_cast<std::uint64_t>(x);
    return static_cast<int>(x);
}

} // namespace

std::optional<value> integer_as(const value& x, number_type n) noexcept {
    const integer_bounds b = bounds_of(n);
    std::int64_t i = 0;
    if (const auto* a = std::get_if<int>(&x)) {
        i = *a;
    } else if (const auto* s = std::get_if<std::int64_t>(&x)) {
        i = *s;
    } else if (const auto* u = std::get_if<std::uint64_t>(&x)) {
        if (*u > b.hi)
            return std::nullopt;
        if (n == number_type::uint64)
            return *u;
        i = static_cast<std::int64_t>(*u); // below hi <= INT64_MAX
        return canonical(n, i);
    } else {
        return std::nullopt;
    }
    if (i < b.lo || (i > 0 && static_cast<std::uint64_t>(i) > b.hi))
        return std::nullopt;
    return canonical(n, i);
}

std::optional<float> float32_of(const value& x) noexcept {
    double d = 0;
    if (const auto* f = std::get_if<float>(&x))
        return *f;
    if (const auto* r = std::get_if<double>(&x))
        d = *r;
    else if (const auto* a = std::get_if<int>(&x))
        d = *a;
    else if (const auto* s = std::get_if<std::int64_t>(&x))
        d = static_cast<double>(*s);
    else if (const auto* u = std::get_if<std::uint64_t>(&x))
        d = static_cast<double>(*u);
    else
        return std::nullopt;
    if (std::isfinite(d) && std::fabs(d) > static_cast<double>(FLT_MAX))
        return std::nullopt; // beyond the float range (the conversion would be undefined)
    return static_cast<float>(d);
}

std::string integer_range(number_type n) {
    const integer_bounds b = bounds_of(n);
    std::string out = "[";
    out.append(std::to_string(b.lo)).append(", ").append(std::to_string(b.hi)).append("]");
    return out;
}

std::optional<value> parse_integer(std::string_view text, number_type n, std::string& why) {
    std::optional<value> x;
    if (auto s = parse_int64(text))
        x = *s;
    else if (auto u = parse_uint64(text))
        x = *u;
    if (!x) {
        why = "is not an integer";
        return std::nullopt;
    }
    auto in = integer_as(*x, n);
    if (!in) { // appended: GCC 12 warns falsely on "literal" + std::string&& at -O3
        why = "is outside the range of ";
        why.append(fmi3_type_name(var_type::integer, n)).append(" ").append(integer_range(n));
    }
    return in;
}

std::optional<value> parse_float32(std::string_view text, std::string& why) {
    if (auto f = parse_float(text))
        return *f;
    why = parse_real(text) ? "is outside the range of Float32 (+-3.40282347e+38)" : "is not a real number";
    return std::nullopt;
}

namespace {
std::uint64_t name_hash(std::string_view name) {
    return std::hash<std::string_view>{}(name);
}
} // namespace

void model_description::build_index() {
    // Sorting (key, index) pairs: ties go by document order, and no comparison looks through an index.
    const std::size_t n = variables.size();
    std::vector<std::pair<std::uint64_t, std::size_t>> references(n);
    by_name_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        by_name_[i] = {name_hash(variables[i].name), i};
        references[i] = {(std::uint64_t{static_cast<std::uint8_t>(value_class(variables[i].type))} << 32) |
                             variables[i].vr,
                         i};
    }
    std::sort(by_name_.begin(), by_name_.end());
    std::sort(references.begin(), references.end());
    by_reference_.resize(n);
    for (std::size_t k = 0; k < n; ++k)
        by_reference_[k] = references[k].second;
}

const scalar_variable* model_description::find(std::string_view name) const {
    const std::size_t i = index_of(name);
    return i == 0 ? nullptr : &variables[i - 1];
}

std::size_t model_description::index_of(std::string_view name) const {
    if (by_name_.size() == variables.size()) {
        const std::uint64_t h = name_hash(name);
        for (auto it = std::lower_bound(by_name_.begin(), by_name_.end(), std::pair(h, std::size_t{0}));
             it != by_name_.end() && it->first == h; ++it)
            if (variables[it->second].name == name)
                return it->second + 1;
        return 0;
    }
    for (std::size_t i = 0; i < variables.size(); ++i)
        if (variables[i].name == name)
            return i + 1;
    return 0;
}

std::vector<std::size_t> model_description::aliases(std::size_t index) const {
    std::vector<std::size_t> out;
    if (index < 1 || index > variables.size())
        return out;
    auto key = [&](std::size_t i) { // an FMI 3.0 array's elements share its vr, but are no aliases
        return std::tuple(value_class(variables[i].type), variables[i].vr, variables[i].element);
    };
    const auto wanted = key(index - 1);
    if (by_reference_.size() != variables.size()) {
        for (std::size_t i = 0; i < variables.size(); ++i)
            if (key(i) == wanted)
                out.push_back(i + 1);
        return out;
    }
    auto it = std::lower_bound(by_reference_.begin(), by_reference_.end(), wanted,
                               [&](std::size_t i, const auto& k) { return key(i) < k; });
    for (; it != by_reference_.end() && key(*it) == wanted; ++it)
        out.push_back(*it + 1);
    return out;
}

bool model_description::output_depends_on(std::size_t output_index, std::size_t input_index) const {
    for (const auto& u : outputs) {
        if (u.index != output_index)
            continue;
        if (!u.dependencies)
            return true; // FMI 2.0: no dependencies attribute means dependent on all knowns
        return std::find(u.dependencies->begin(), u.dependencies->end(), input_index) !=
               u.dependencies->end();
    }
    return true; // not listed (non-conformant FMU): assume the worst
}

std::optional<var_type> var_type_from_element(const std::string& name) {
    if (name == "Real")
        return var_type::real;
    if (name == "Integer")
        return var_type::integer;
    if (name == "Boolean")
        return var_type::boolean;
    if (name == "String")
        return var_type::string;
    if (name == "Enumeration")
        return var_type::enumeration;
    return std::nullopt;
}

std::optional<causality> causality_from_string(const std::string& s) {
    if (s == "parameter")
        return causality::parameter;
    if (s == "calculatedParameter")
        return causality::calculated_parameter;
    if (s == "input")
        return causality::input;
    if (s == "output")
        return causality::output;
    if (s == "local")
        return causality::local;
    if (s == "independent")
        return causality::independent;
    return std::nullopt;
}

std::optional<variability> variability_from_string(const std::string& s) {
    if (s == "constant")
        return variability::constant;
    if (s == "fixed")
        return variability::fixed;
    if (s == "tunable")
        return variability::tunable;
    if (s == "discrete")
        return variability::discrete;
    if (s == "continuous")
        return variability::continuous;
    return std::nullopt;
}

std::optional<initial_kind> initial_from_string(const std::string& s) {
    if (s == "exact")
        return initial_kind::exact;
    if (s == "approx")
        return initial_kind::approx;
    if (s == "calculated")
        return initial_kind::calculated;
    return std::nullopt;
}

namespace {

/// The master's use of the reader: the first fatal finding is an error, the rest is ignored.
class first_fatal_finding final : public diagnostics_sink {
public:
    explicit first_fatal_finding(std::string display) : display_(std::move(display)) {}
    void report(const diagnostic& d) override {
        if (d.fatal)
            throw error(errc::bad_model_description,
                        display_ + (d.line > 0 ? ":" + std::to_string(d.line) : std::string()) + ": " +
                            d.message);
    }

private:
    std::string display_;
};

} // namespace

model_description parse_model_description(const std::filesystem::path& file, const std::string& display) {
    first_fatal_finding sink(display.empty() ? file.string() : display);
    return read_model_description(file, display, sink);
}

model_description parse_model_description_text(std::string_view xml, const std::string& display) {
    first_fatal_finding sink(display);
    return read_model_description_text(xml, display, sink);
}

} // namespace flm::master
