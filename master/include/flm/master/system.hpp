#pragma once
// System layer: named instances, parameter values and connections, each checked as it is added.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "flm/master/model_description.hpp"

namespace flm::master {

/// `<instance>.<variable>`; the instance name has no '.', the variable name may.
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
    /// Adds an instance. Throws error(invalid_connection) for an empty, duplicate or dotted name,
    /// or a second instance of an FMU that can be instantiated only once per process.
    void add_instance(const std::string& name, std::shared_ptr<const model_description> md);

    /// Records a start/parameter value, applied before initialisation. The variable must exist
    /// and be a parameter (fixed or tunable) or an input, and `v` must fit its type (an int is
    /// accepted for a Real). A later value for the same variable replaces the earlier one.
    void set_parameter(const variable_id& var, const value& v);

    /// Adds a connection. Checks: both instances and variables exist, the source is an output
    /// (or calculatedParameter), the target is an input, the types are equal, and the input has
    /// no other source. Throws error(invalid_connection) with the reason.
    void connect(const variable_id& source, const variable_id& target);

    const std::vector<instance_entry>& instances() const noexcept { return instances_; }
    const std::vector<connection_entry>& connections() const noexcept { return connections_; }
    const std::vector<parameter_entry>& parameters() const noexcept { return parameters_; }

    /// Resolves "inst.var". Throws error(invalid_connection) naming what is missing.
    variable_ref resolve(const variable_id& id) const;
    std::size_t instance_index(const std::string& name) const; ///< throws if unknown
    std::string name_of(const variable_ref& r) const;          ///< "inst.var"
    const scalar_variable& variable(const variable_ref& r) const;

    /// Gauss-Seidel transfer order: every connected output is read after all the inputs it
    /// depends on directly (ModelStructure) were set, and every input is set after its source
    /// was read. Throws error(algebraic_loop) naming the cycle if there is none.
    std::vector<transfer_op> gauss_seidel_order() const;
    /// Jacobi order: all connected outputs read first, then all inputs set (a one-step delay on
    /// every direct-feedthrough path; algebraic loops are thereby broken).
    std::vector<transfer_op> jacobi_order() const;

private:
    std::vector<instance_entry> instances_;
    std::vector<connection_entry> connections_;
    std::vector<parameter_entry> parameters_;
};

} // namespace flm::master
