#pragma once
/// @file
/// What a connection does to a value on its way from the source to the target: the SSP 1.0
/// transformations (ssc:LinearTransformation, ssc:BooleanMappingTransformation,
/// ssc:IntegerMappingTransformation) and unit conversions, composed into one.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flm/master/model_description.hpp"
#include "flm/master/units.hpp"

namespace flm::master {

class value_transform {
public:
    enum class kind { identity, affine, integer_map, boolean_map };

    value_transform() = default;
    /// y = m(x) for Reals.
    static value_transform linear(const affine_map& m);
    /// Integer (and Enumeration) values: each (source, target) pair maps source to target; a value
    /// without an entry passes unchanged. Throws error(invalid_connection) for a source given twice.
    static value_transform integers(std::vector<std::pair<int, int>> entries);
    /// Booleans: the same for the two values.
    static value_transform booleans(const std::vector<std::pair<bool, bool>>& entries);

    kind type() const noexcept { return kind_; }
    bool is_identity() const noexcept { return kind_ == kind::identity; }
    /// This transform, then `next` (of the same value type). An identity on either side is dropped;
    /// two linear maps become one.
    value_transform then(const value_transform& next) const;

    /// The transformed value; `v` must be of the type the transform is for (a Real for affine, an
    /// int for integer_map, a bool for boolean_map); other values pass unchanged.
    value apply(const value& v) const;
    double apply(double x) const noexcept { return map_(x); }

    /// For messages and --trace: "y = 0.0174533*x + 0", "{1->2, 2->1}", "{true->false}".
    std::string describe() const;

private:
    kind kind_ = kind::identity;
    affine_map map_;
    std::vector<std::pair<int, int>> integers_; ///< sorted by source
    std::optional<bool> if_true_;
    std::optional<bool> if_false_;
};

} // namespace flm::master
