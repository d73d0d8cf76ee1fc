#pragma once
/// @file
/// Units as FMI 2.0 (`<UnitDefinitions>`) and SSP 1.0 (`ssc:Unit`) define them, and the conversion
/// between two units of the same base unit.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "flm/master/model_description.hpp"

namespace flm::master {

/// y = factor * x + offset.
struct affine_map {
    double factor = 1.0;
    double offset = 0.0;
    double operator()(double x) const noexcept { return factor * x + offset; }
    /// This map, then `next`: x -> next(this(x)).
    affine_map then(const affine_map& next) const noexcept {
        return {next.factor * factor, next.factor * offset + next.offset};
    }
    bool is_identity() const noexcept { return factor == 1.0 && offset == 0.0; }
};

/// A unit: exponents of kg, m, s, A, K, mol, cd and rad, and the value in those base units
/// = factor * value + offset (FMI 2.0 section 2.2.2, SSP 1.0 ssc:BaseUnit).
struct unit {
    std::string name;
    std::array<int, 8> exponents{};
    double factor = 1.0;
    double offset = 0.0;
    bool has_base_unit = true; ///< false for an FMI unit without <BaseUnit> (not convertible)
};

/// The names of the exponents, in the order of unit::exponents.
extern const std::array<const char*, 8> base_unit_names;

/// "kg.m2.s-3.A-1", or "1" for a dimensionless unit (for messages).
std::string base_unit_text(const unit& u);

/// The unit of a model description's <Unit> element.
unit unit_from(const unit_definition& def);

/// The unit named `name`: the first of `tables` that defines it wins; nullopt if none does.
std::optional<unit> find_unit(const std::string& name, const std::vector<const std::vector<unit>*>& tables);

/// The map from a value in `from` to the same quantity in `to`: x_to = (f_from x + o_from - o_to) / f_to.
/// Throws error(invalid_connection) naming both units when their base units differ or one has none.
affine_map unit_conversion(const unit& from, const unit& to);

} // namespace flm::master
