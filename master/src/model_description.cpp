#include "flm/master/model_description.hpp"

// The model-description structs: names of the enums, lookups, and the master's use of the reader
// (model_description_reader.cpp).

#include <algorithm>
#include <cstdint>
#include <functional>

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
    };
    return std::visit(visitor{}, v);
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
    auto key = [&](std::size_t i) {
        return std::pair(value_class(variables[i].type), variables[i].vr);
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
