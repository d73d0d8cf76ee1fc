#include "flm/master/value_transform.hpp"

#include <algorithm>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"

namespace flm::master {

value_transform value_transform::linear(const affine_map& m) {
    value_transform t;
    if (m.is_identity())
        return t;
    t.kind_ = kind::affine;
    t.map_ = m;
    return t;
}

value_transform value_transform::integers(std::vector<std::pair<int, int>> entries) {
    std::sort(entries.begin(), entries.end());
    for (std::size_t k = 1; k < entries.size(); ++k)
        if (entries[k].first == entries[k - 1].first)
            throw error(errc::invalid_connection,
                        "the mapping gives the source value " + std::to_string(entries[k].first) + " twice");
    value_transform t;
    t.kind_ = kind::integer_map;
    t.integers_ = std::move(entries);
    return t;
}

value_transform value_transform::booleans(const std::vector<std::pair<bool, bool>>& entries) {
    value_transform t;
    t.kind_ = kind::boolean_map;
    for (const auto& [from, to] : entries) {
        auto& slot = from ? t.if_true_ : t.if_false_;
        if (slot)
            throw error(errc::invalid_connection, std::string("the mapping gives the source value ") +
                                                      (from ? "true" : "false") + " twice");
        slot = to;
    }
    return t;
}

value_transform value_transform::then(const value_transform& next) const {
    if (next.is_identity())
        return *this;
    if (is_identity())
        return next;
    FLM_INPUT_CHECK(kind_ == next.kind_);
    value_transform out = *this;
    switch (kind_) {
    case kind::affine:
        out.map_ = map_.then(next.map_);
        return out.map_.is_identity() ? value_transform{} : out;
    case kind::integer_map: {
        // x -> next(this(x)): every source of either table, through both.
        std::vector<std::pair<int, int>> composed;
        auto through = [&](int x) {
            return std::get<int>(next.apply(apply(value{x})));
        };
        for (const auto& [from, to] : integers_)
            composed.emplace_back(from, through(from));
        for (const auto& [from, to] : next.integers_)
            if (!std::binary_search(integers_.begin(), integers_.end(), std::make_pair(from, to),
                                    [](const auto& a, const auto& b) { return a.first < b.first; }))
                composed.emplace_back(from, through(from));
        return integers(std::move(composed));
    }
    case kind::boolean_map: {
        auto through = [&](bool x) {
            return std::get<bool>(next.apply(apply(value{x})));
        };
        return booleans({{true, through(true)}, {false, through(false)}});
    }
    case kind::identity:
        break;
    }
    return out;
}

value value_transform::apply(const value& v) const {
    switch (kind_) {
    case kind::identity:
        return v;
    case kind::affine:
        if (const auto* x = std::get_if<double>(&v))
            return map_(*x);
        if (const auto* f = std::get_if<float>(&v)) // an FMI 3.0 Float32, mapped as a double
            return map_(static_cast<double>(*f));
        return v;
    case kind::integer_map:
        if (!std::holds_alternative<int>(v)) { // an FMI 3.0 64-bit integer: mapped if it is an int
            const auto as_int = integer_as(v, number_type::native);
            return as_int ? apply(*as_int) : v;
        }
        if (const auto* x = std::get_if<int>(&v)) {
            const auto it = std::lower_bound(integers_.begin(), integers_.end(), *x,
                                             [](const auto& e, int key) { return e.first < key; });
            return it != integers_.end() && it->first == *x ? it->second : *x;
        }
        return v;
    case kind::boolean_map:
        if (const auto* b = std::get_if<bool>(&v)) {
            const auto& slot = *b ? if_true_ : if_false_;
            return slot ? *slot : *b;
        }
        return v;
    }
    return v;
}

std::string value_transform::describe() const {
    switch (kind_) {
    case kind::identity:
        return "y = x";
    case kind::affine:
        return "y = " + format_real(map_.factor) + "*x + " + format_real(map_.offset);
    case kind::integer_map: {
        std::string out = "{";
        for (const auto& [from, to] : integers_)
            out += (out.size() > 1 ? ", " : "") + std::to_string(from) + "->" + std::to_string(to);
        return out + "}";
    }
    case kind::boolean_map: {
        std::string out = "{";
        if (if_true_)
            out += std::string("true->") + (*if_true_ ? "true" : "false");
        if (if_false_)
            out += std::string(if_true_ ? ", " : "") + "false->" + (*if_false_ ? "true" : "false");
        return out + "}";
    }
    }
    return {};
}

} // namespace flm::master
