#pragma once
// The single source of an FMU's interface: each variable declared once, bound to one member.
// modelDescription.xml, the value-reference lookup, fmi2Get/Set dispatch, start values and the
// GUID all come from this table.

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <variant>
#include <vector>

#include "flm/fmu/variable.hpp"

namespace flm::fmu {

using binding = std::variant<double*, int*, bool*, std::string*>;

struct variable {
    variable_spec spec;
    binding ref;
};

class variable_table;

/// Fluent builder returned by the declaration calls; it edits the entry it was made for.
class variable_builder {
public:
    variable_builder(variable_table& table, std::size_t index) : table_(&table), index_(index) {}
    variable_builder& unit(std::string u);
    variable_builder& display_unit(std::string u);
    variable_builder& describe(std::string text);
    variable_builder& min(double v);
    variable_builder& max(double v);
    variable_builder& initial(initial_kind i);
    variable_builder& variability(enum variability v);
    /// Outputs: the inputs this output depends on directly (direct feedthrough).
    variable_builder& depends_on(std::initializer_list<std::string_view> inputs);

private:
    variable_spec& spec();
    variable_table* table_;
    std::size_t index_;
};

class variable_table {
public:
    /// Declares a variable; value references are given in declaration order, starting at 0.
    /// @throws declaration_error for an empty or duplicate name.
    variable_builder add(std::string name, binding ref, enum causality c, enum variability v);

    /// Checks every declaration (FMI 2.0 rules, units, dependencies naming inputs).
    /// @throws declaration_error naming the variable and the rule.
    void validate() const;

    [[nodiscard]] const std::vector<variable>& entries() const { return entries_; }
    [[nodiscard]] std::vector<variable>& entries() { return entries_; }
    /// Index in entries() (0-based; the XML's ModelVariables position is index + 1), or npos.
    [[nodiscard]] std::size_t find(unsigned value_reference) const;
    [[nodiscard]] std::size_t find(std::string_view name) const;
    static constexpr std::size_t npos = static_cast<std::size_t>(-1);

private:
    friend class variable_builder;
    std::vector<variable> entries_;
    std::unordered_map<unsigned, std::size_t> by_vr_;
};

/// FMI 3.0 requires exactly one independent variable (section 2.4.7.4). When the table declares
/// none, the framework adds "time" (seconds, value reference = number of table entries) to the
/// FMI 3.0 interface; FMI 2.0 keeps the table as declared.
/// @throws declaration_error when another variable is already called "time".
[[nodiscard]] std::optional<variable_spec> implicit_time(const variable_table& table);

/// The type a binding stores.
[[nodiscard]] var_type type_of(const binding& b);

/// The bound value as modelDescription.xml writes a start value (round-trip doubles, true/false).
[[nodiscard]] std::string value_text(const binding& b);

} // namespace flm::fmu
