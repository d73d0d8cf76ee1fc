#include "flm/master/system.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"

namespace flm::master {

variable_id variable_id::parse(std::string_view text) {
    const auto dot = text.find('.');
    if (dot == std::string_view::npos || dot == 0 || dot + 1 == text.size())
        throw error(errc::usage, "'" + std::string(text) + "' is not of the form <instance>.<variable>");
    return {std::string(text.substr(0, dot)), std::string(text.substr(dot + 1))};
}

value parse_value(const scalar_variable& v, const model_description& md, std::string_view text,
                  const std::string& what) {
    auto bad = [&](const char* expected) -> value {
        throw error(errc::usage, what + ": '" + std::string(text) + "' is not " + expected);
    };
    if (v.number != number_type::native) { // FMI 3.0 Float32, Int8..UInt64: in the type's range
        std::string why;
        auto x =
            v.number == number_type::float32 ? parse_float32(text, why) : parse_integer(text, v.number, why);
        if (!x)
            throw error(errc::usage, what + ": '" + std::string(text) + "' " + why);
        return *std::move(x);
    }
    switch (v.type) {
    case var_type::real:
        if (auto x = parse_real(text))
            return *x;
        return bad("a real number");
    case var_type::integer:
        if (auto x = parse_int(text))
            return *x;
        return bad("an integer");
    case var_type::boolean:
        if (auto x = parse_bool(text))
            return *x;
        return bad("a boolean (true, false, 1, 0)");
    case var_type::string:
        return std::string(text);
    case var_type::binary:
        if (auto x = parse_hex(text))
            return *std::move(x);
        return bad("hexadecimal bytes (pairs of 0-9, a-f)");
    case var_type::enumeration: {
        if (auto x = parse_int(text))
            return *x;
        for (const auto& t : md.types)
            if (t.name == v.declared_type)
                for (const auto& item : t.items)
                    if (item.name == trim(text))
                        return item.value;
        return bad(("an item of Enumeration '" + v.declared_type + "'").c_str());
    }
    }
    return bad("valid");
}

void system_structure::add_instance(const std::string& name, std::shared_ptr<const model_description> md) {
    FLM_INPUT_CHECK(md != nullptr);
    if (name.empty())
        throw error(errc::invalid_connection, "an instance needs a non-empty name");
    if (name.front() == '.' || name.back() == '.' || name.find("..") != std::string::npos)
        throw error(errc::invalid_connection,
                    "instance name '" + name + "' has an empty part between its '.' separators");
    if (by_name_.count(name) != 0)
        throw error(errc::invalid_connection, "duplicate instance name '" + name + "'");
    // No name may be a '.'-prefix of another: "a" and "a.b" would make "a.b.x" ambiguous.
    if (name_prefixes_.count(name) != 0)
        throw error(errc::invalid_connection, "instance name '" + name +
                                                  "' is the start of another instance's name followed by "
                                                  "'.', so '" +
                                                  name + ".<variable>' would be ambiguous");
    for (std::size_t dot = name.find('.'); dot != std::string::npos; dot = name.find('.', dot + 1))
        if (by_name_.count(name.substr(0, dot)) != 0)
            throw error(errc::invalid_connection, "instance name '" + name + "' begins with the instance '" +
                                                      name.substr(0, dot) + "' and a '.', so '" + name +
                                                      ".<variable>' would be ambiguous");
    if (md->co_simulation.can_be_instantiated_only_once_per_process) {
        if (auto it = once_per_process_.find(md->guid); it != once_per_process_.end())
            throw error(errc::invalid_connection,
                        "instances '" + it->second + "' and '" + name + "' are both of FMU '" +
                            md->model_name + "', which declares canBeInstantiatedOnlyOncePerProcess");
    }
    once_per_process_.emplace(md->guid, name);
    for (std::size_t dot = name.find('.'); dot != std::string::npos; dot = name.find('.', dot + 1))
        name_prefixes_.insert(name.substr(0, dot));
    by_name_.emplace(name, instances_.size());
    instances_.push_back({name, std::move(md)});
}

std::size_t system_structure::instance_index(const std::string& name) const {
    const auto it = by_name_.find(name);
    if (it == by_name_.end())
        throw error(errc::invalid_connection, "no instance named '" + name + "'");
    return it->second;
}

std::optional<std::size_t> system_structure::instance_prefix_of(std::string_view text) const {
    for (std::size_t dot = text.find('.'); dot != std::string_view::npos; dot = text.find('.', dot + 1))
        if (auto it = by_name_.find(std::string(text.substr(0, dot))); it != by_name_.end())
            return it->second;
    return std::nullopt;
}

variable_ref system_structure::resolve(const variable_id& id) const {
    std::size_t i = 0;
    std::string variable = id.variable;
    if (auto it = by_name_.find(id.instance); it != by_name_.end()) {
        i = it->second;
    } else {
        const std::string text = id.str();
        const auto found = instance_prefix_of(text);
        if (!found)
            throw error(errc::invalid_connection, "no instance named '" + id.instance + "'");
        i = *found;
        variable = text.substr(instances_[i].name.size() + 1);
    }
    const std::size_t v = instances_[i].description->index_of(variable);
    if (v == 0)
        throw error(errc::invalid_connection, "instance '" + instances_[i].name + "' (model '" +
                                                  instances_[i].description->model_name +
                                                  "') has no variable '" + variable + "'");
    return {i, v - 1};
}

const scalar_variable& system_structure::variable(const variable_ref& r) const {
    return instances_.at(r.instance).description->variables.at(r.variable);
}

std::string system_structure::name_of(const variable_ref& r) const {
    return instances_.at(r.instance).name + "." + variable(r).name;
}

void system_structure::set_parameter(const variable_id& id, const value& v) {
    const variable_ref r = resolve(id);
    const scalar_variable& sv = variable(r);
    const std::string what = id.str();
    const bool settable =
        (sv.causality_ == causality::parameter &&
         (sv.variability_ == variability::fixed || sv.variability_ == variability::tunable)) ||
        sv.causality_ == causality::input;
    if (!settable)
        throw error(errc::invalid_connection,
                    what + " cannot be set: it is " + std::string(to_string(sv.causality_)) + " and " +
                        to_string(sv.variability_) +
                        " (only fixed or tunable parameters and inputs can be set)");
    bool fits = false;
    switch (sv.type) {
    case var_type::real: // the slave converts to its width (Float32: the nearest float)
        fits = std::holds_alternative<double>(v) || std::holds_alternative<int>(v) ||
               std::holds_alternative<float>(v);
        break;
    case var_type::integer: // FMI 3.0 widths: in range, checked here before the run
        fits = integer_as(v, sv.number).has_value();
        break;
    case var_type::enumeration:
        fits = std::holds_alternative<int>(v);
        break;
    case var_type::boolean:
        fits = std::holds_alternative<bool>(v);
        break;
    case var_type::string:
        fits = std::holds_alternative<std::string>(v);
        break;
    case var_type::binary:
        fits = std::holds_alternative<binary_value>(v);
        break;
    }
    if (!fits)
        throw error(
            errc::invalid_connection,
            what + ": value '" + to_string(v) + "' does not fit its type " +
                (sv.number == number_type::native || sv.type != var_type::integer
                     ? std::string(to_string(sv.type))
                     : std::string(fmi3_type_name(sv.type, sv.number)) + " " + integer_range(sv.number)));
    value stored = v;
    if (sv.type == var_type::real && std::holds_alternative<int>(v))
        stored = static_cast<double>(std::get<int>(v));
    if (sv.type == var_type::integer)
        stored = *integer_as(v, sv.number);
    if (auto it = parameter_of_.find(key(r)); it != parameter_of_.end()) {
        parameters_[it->second].v = std::move(stored);
        return;
    }
    parameter_of_.emplace(key(r), parameters_.size());
    parameters_.push_back({r, std::move(stored)});
}

void system_structure::connect(const variable_id& source, const variable_id& target,
                               const value_transform& transform) {
    const std::string what = "connection " + source.str() + " -> " + target.str();
    auto reason = [&](const std::string& why) {
        throw error(errc::invalid_connection, what + ": " + why);
    };
    variable_ref s;
    variable_ref t;
    try {
        s = resolve(source);
        t = resolve(target);
    } catch (const error& e) {
        reason(e.what());
    }
    const scalar_variable& sv = variable(s);
    const scalar_variable& tv = variable(t);
    if (sv.causality_ != causality::output && sv.causality_ != causality::calculated_parameter)
        reason("the source is " + std::string(to_string(sv.causality_)) + ", not an output");
    if (tv.causality_ != causality::input)
        reason("the target is " + std::string(to_string(tv.causality_)) + ", not an input");
    if (sv.type != tv.type)
        reason(std::string("types differ (") + to_string(sv.type) + " -> " + to_string(tv.type) + ")");
    if (auto it = source_of_.find(key(t)); it != source_of_.end())
        reason("the input already has the source " + name_of(connections_[it->second].source) +
               " (one source per input)");
    const bool fits = [&] {
        switch (transform.type()) {
        case value_transform::kind::identity:
            return true;
        case value_transform::kind::affine:
            return sv.type == var_type::real;
        case value_transform::kind::integer_map:
            return sv.type == var_type::integer || sv.type == var_type::enumeration;
        case value_transform::kind::boolean_map:
            return sv.type == var_type::boolean;
        }
        return false;
    }();
    if (!fits)
        reason("the transformation " + transform.describe() + " does not apply to " + to_string(sv.type) +
               " values");
    source_of_.emplace(key(t), connections_.size());
    connections_.push_back({s, t, transform});
}

std::vector<transfer_op> system_structure::jacobi_order() const {
    std::vector<transfer_op> ops;
    std::unordered_set<std::size_t> read;
    for (const auto& c : connections_)
        if (read.insert(key(c.source)).second)
            ops.push_back({transfer_op::get, c.source, 0});
    for (std::size_t k = 0; k < connections_.size(); ++k)
        ops.push_back({transfer_op::set, connections_[k].target, k});
    return ops;
}

std::vector<transfer_op> system_structure::gauss_seidel_order() const {
    // Graph on operations: get(output) and set(input, connection).
    std::vector<transfer_op> nodes;
    std::unordered_map<std::size_t, std::size_t> get_node;            // key(output) -> node
    std::vector<std::vector<std::size_t>> gets_of(instances_.size()); // per instance: its get nodes
    for (const auto& c : connections_) {
        if (get_node.emplace(key(c.source), nodes.size()).second) {
            gets_of[c.source.instance].push_back(nodes.size());
            nodes.push_back({transfer_op::get, c.source, 0});
        }
    }
    std::vector<std::size_t> set_node(connections_.size());
    for (std::size_t k = 0; k < connections_.size(); ++k) {
        set_node[k] = nodes.size();
        nodes.push_back({transfer_op::set, connections_[k].target, k});
    }
    std::vector<std::vector<std::size_t>> succ(nodes.size());
    std::vector<std::size_t> indegree(nodes.size(), 0);
    auto edge = [&](std::size_t from, std::size_t to) {
        succ[from].push_back(to);
        ++indegree[to];
    };
    for (std::size_t k = 0; k < connections_.size(); ++k) {
        const auto& c = connections_[k];
        edge(get_node.at(key(c.source)), set_node[k]);
        // Direct feedthrough inside the target's instance: its outputs that depend on this input.
        const auto& md = *instances_[c.target.instance].description;
        for (std::size_t node : gets_of[c.target.instance])
            if (md.output_depends_on(nodes[node].var.variable + 1, c.target.variable + 1))
                edge(set_node[k], node);
    }
    // Kahn's algorithm; ties broken by node index, so the order is deterministic.
    std::set<std::size_t> ready;
    for (std::size_t n = 0; n < nodes.size(); ++n)
        if (indegree[n] == 0)
            ready.insert(n);
    std::vector<transfer_op> order;
    while (!ready.empty()) {
        const std::size_t n = *ready.begin();
        ready.erase(ready.begin());
        order.push_back(nodes[n]);
        for (std::size_t m : succ[n])
            if (--indegree[m] == 0)
                ready.insert(m);
    }
    if (order.size() == nodes.size())
        return order;

    // A cycle remains. Every node left has a predecessor left (its indegree counts only those),
    // so walking predecessors must revisit a node: that stretch is the loop.
    std::vector<std::vector<std::size_t>> pred(nodes.size());
    for (std::size_t a = 0; a < nodes.size(); ++a)
        for (std::size_t b : succ[a])
            pred[b].push_back(a);
    std::size_t start = 0;
    while (indegree[start] == 0)
        ++start;
    std::vector<std::size_t> path;
    std::map<std::size_t, std::size_t> pos;
    std::size_t n = start;
    while (pos.count(n) == 0) {
        pos[n] = path.size();
        path.push_back(n);
        for (std::size_t m : pred[n])
            if (indegree[m] > 0) {
                n = m;
                break;
            }
    }
    std::vector<std::size_t> loop(path.begin() + static_cast<std::ptrdiff_t>(pos[n]), path.end());
    std::reverse(loop.begin(), loop.end());
    std::string cycle;
    for (std::size_t k : loop)
        cycle += name_of(nodes[k].var) + " -> ";
    cycle += name_of(nodes[loop.front()].var);
    throw error(errc::algebraic_loop, "algebraic loop (a cycle of direct feedthrough): " + cycle +
                                          "; break it with --jacobi (a one-step delay) or change the model");
}

} // namespace flm::master
