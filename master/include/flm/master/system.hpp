#pragma once
// System layer: named instances, parameter values and connections, each checked as it is added.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "flm/master/model_description.hpp"
#include "flm/master/value_transform.hpp"

namespace flm::master {

/// `<instance>.<variable>`. Both names may contain '.' (a flattened sub-system's instance is
/// "sub.comp"); system_structure::resolve finds the split, since no instance name is a '.'-prefix of
/// another.
struct variable_id {
    std::string instance;
    std::string variable;
    std::string str() const { return instance + "." + variable; }
    /// Splits "inst.var" at the first '.'. Throws error(usage) without one.
    static variable_id parse(std::string_view text);
};

/// A resolved reference: instance index and 0-based variable index.
struct variable_ref {
    std::size_t instance = 0;
    std::size_t variable = 0;
    bool operator==(const variable_ref&) const = default;
};

struct instance_entry {
    std::string name;
    std::shared_ptr<const model_description> description;
};

struct connection_entry {
    variable_ref source;
    variable_ref target;
    value_transform transform; ///< applied to the source's value before it is set (identity: none)
};

struct parameter_entry {
    variable_ref target;
    value v;
};

/// One value transfer at a communication point: read an output, or write a connected input
/// from the value last read from its source.
struct transfer_op {
    enum kind_t { get, set } kind = get;
    variable_ref var;
    std::size_t connection = 0; ///< for `set`: index into connections()
};

/// Converts text to a value of `v`'s type ("1.5"; "3"; "true"/"false"/"1"/"0"; an Enumeration
/// item name or number; any text for String). Throws error(usage) naming `what` otherwise.
value parse_value(const scalar_variable& v, const model_description& md, std::string_view text,
                  const std::string& what);

class system_structure {
public:
    /// Adds an instance. Throws error(invalid_connection) for an empty or duplicate name, a name that
    /// is a '.'-prefix of another instance's name or has one as its prefix ("a" and "a.b": "a.b.x"
    /// would be ambiguous), or a second instance of an FMU that can be instantiated only once per
    /// process. Constant time in the number of instances.
    void add_instance(const std::string& name, std::shared_ptr<const model_description> md);

    /// Records a start/parameter value, applied before initialisation. The variable must exist
    /// and be a parameter (fixed or tunable) or an input, and `v` must fit its type (an int is
    /// accepted for a Real). A later value for the same variable replaces the earlier one.
    void set_parameter(const variable_id& var, const value& v);

    /// Adds a connection. Checks: both instances and variables exist, the source is an output
    /// (or calculatedParameter), the target is an input, the types are equal, the input has no
    /// other source, and `transform` fits the type (linear: Real; integer map: Integer or
    /// Enumeration; boolean map: Boolean). Throws error(invalid_connection) with the reason.
    void connect(const variable_id& source, const variable_id& target, const value_transform& transform = {});

    const std::vector<instance_entry>& instances() const noexcept { return instances_; }
    const std::vector<connection_entry>& connections() const noexcept { return connections_; }
    const std::vector<parameter_entry>& parameters() const noexcept { return parameters_; }

    /// Resolves "inst.var". When `id.instance` is no instance, the text `id.str()` is split after
    /// the instance whose name is a '.'-prefix of it ("sub.comp" of "sub.comp.x"), so a split at
    /// the first '.' (variable_id::parse) also finds instances of flattened sub-systems.
    /// Throws error(invalid_connection) naming what is missing.
    variable_ref resolve(const variable_id& id) const;
    /// The instance named `name`; throws error(invalid_connection) if unknown.
    std::size_t instance_index(const std::string& name) const;
    /// The instance whose name followed by '.' begins `text`, if any.
    std::optional<std::size_t> instance_prefix_of(std::string_view text) const;
    std::string name_of(const variable_ref& r) const; ///< "inst.var"
    const scalar_variable& variable(const variable_ref& r) const;

    /// Gauss-Seidel transfer order: every connected output is read after all the inputs it
    /// depends on directly (ModelStructure) were set, and every input is set after its source
    /// was read. Throws error(algebraic_loop) naming the cycle if there is none.
    std::vector<transfer_op> gauss_seidel_order() const;
    /// Jacobi order: all connected outputs read first, then all inputs set (a one-step delay on
    /// every direct-feedthrough path; algebraic loops are thereby broken).
    std::vector<transfer_op> jacobi_order() const;

private:
    static std::size_t key(const variable_ref& r) noexcept { return (r.instance << 32) ^ r.variable; }

    std::vector<instance_entry> instances_;
    std::vector<connection_entry> connections_;
    std::vector<parameter_entry> parameters_;
    // Indices, so that building a system of n instances costs O(n), not O(n^2).
    std::unordered_map<std::string, std::size_t> by_name_;
    std::unordered_set<std::string> name_prefixes_;                 ///< every proper '.'-prefix of a name
    std::unordered_map<std::string, std::string> once_per_process_; ///< guid -> first instance
    std::unordered_map<std::size_t, std::size_t> parameter_of_;     ///< key(target) -> index in parameters_
    std::unordered_map<std::size_t, std::size_t> source_of_;        ///< key(input) -> index in connections_
};

} // namespace flm::master
