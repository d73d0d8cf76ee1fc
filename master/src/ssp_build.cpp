// build_system: a read system file -> system_structure. Nested systems are flattened, chains of
// connections through system connectors become one connection each, parameters are applied in
// SSP 1.0's order of precedence.

#include <algorithm>
#include <map>
#include <unordered_map>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/ssp_reader.hpp"

namespace flm::master {

namespace {

std::string qualify(const std::string& system, const std::string& name) {
    return system.empty() ? name : system + "." + name;
}

const ssp_connector* find_connector(const std::vector<ssp_connector>& list, const std::string& name) {
    for (const auto& c : list)
        if (c.name == name)
            return &c;
    return nullptr;
}

class builder {
public:
    builder(const system_file& sf, std::vector<std::string>* notices) : sf_(sf), notices_(notices) {}

    system_structure
    run(const std::function<std::shared_ptr<const model_description>(const std::filesystem::path&)>&
            describe);

private:
    [[noreturn]] void fail(const std::string& file, long line, const error& e) const {
        throw error(e.code(), sf_.with_display_names(file + ":" + std::to_string(line) + ": " + e.what()));
    }
    void notice(const std::string& file, long line, const std::string& text) {
        if (notices_ != nullptr)
            notices_->push_back(file + ":" + std::to_string(line) + ": notice: " + text);
    }
    const std::vector<unit>& fmu_units(std::size_t instance);
    unit lookup_unit(const std::string& name, std::size_t instance, const std::vector<unit>* extra,
                     const std::string& where_defined);

    void add_components(
        const std::function<std::shared_ptr<const model_description>(const std::filesystem::path&)>&
            describe);
    void apply_binding(const ssp_binding& b, const std::string& scope, bool component_scope);
    void apply_parameter(const ssp_binding& b, const ssp_parameter& p, const variable_ref& target);
    void add_connections();

    const system_file& sf_;
    std::vector<std::string>* notices_;
    system_structure sys_;
    std::unordered_map<std::string, std::size_t> component_of_; // flattened name -> index
    std::unordered_map<std::string, std::size_t> system_of_;    // flattened name -> index
    std::map<const model_description*, std::vector<unit>> fmu_units_;
};

const std::vector<unit>& builder::fmu_units(std::size_t instance) {
    const model_description* md = sys_.instances()[instance].description.get();
    auto it = fmu_units_.find(md);
    if (it == fmu_units_.end()) {
        std::vector<unit> units;
        for (const auto& def : md->units)
            units.push_back(unit_from(def));
        it = fmu_units_.emplace(md, std::move(units)).first;
    }
    return it->second;
}

unit builder::lookup_unit(const std::string& name, std::size_t instance, const std::vector<unit>* extra,
                          const std::string& where_defined) {
    if (auto u = find_unit(name, {extra, &sf_.units, &fmu_units(instance)}))
        return *u;
    throw error(errc::invalid_connection, "unit '" + name + "' is defined neither in " + where_defined +
                                              " nor in the FMU's UnitDefinitions, so it cannot be converted");
}

void builder::add_components(
    const std::function<std::shared_ptr<const model_description>(const std::filesystem::path&)>& describe) {
    for (const auto& c : sf_.components) {
        std::shared_ptr<const model_description> md;
        try {
            md = describe(c.path);
        } catch (const error& e) {
            fail(sf_.display, c.line, error(e.code(), "component '" + c.name + "': " + e.what()));
        }
        try {
            sys_.add_instance(c.name, md);
            for (const auto& k : c.connectors) {
                const scalar_variable* v = md->find(k.name);
                if (v == nullptr)
                    throw error(errc::invalid_connection, "component '" + c.name +
                                                              "' declares the connector '" + k.name +
                                                              "', which its FMU does not have");
                if (!k.type.empty() && k.type != to_string(v->type))
                    throw error(errc::invalid_connection,
                                "connector '" + c.name + "." + k.name + "' is declared ssc:" + k.type +
                                    ", but the FMU's variable is " + to_string(v->type));
            }
        } catch (const error& e) {
            fail(sf_.display, c.line, e);
        }
        component_of_.emplace(c.name, component_of_.size());
    }
    for (std::size_t k = 0; k < sf_.systems.size(); ++k)
        system_of_.emplace(sf_.systems[k].name, k);
}

void builder::apply_parameter(const ssp_binding& b, const ssp_parameter& p, const variable_ref& target) {
    const std::string name = sys_.name_of(target);
    try {
        const scalar_variable& v = sys_.variable(target);
        const auto& md = *sys_.instances()[target.instance].description;
        if (p.type != to_string(v.type) && !(p.type == "Integer" && v.type == var_type::real))
            throw error(errc::invalid_connection,
                        name + " is " + std::string(to_string(v.type)) + ", the binding gives ssv:" + p.type);
        value x = parse_value(v, md, p.text, name);
        if (!p.unit.empty() && !v.unit.empty() && p.unit != v.unit && !p.suppress_unit_conversion) {
            const unit from = lookup_unit(p.unit, target.instance, &b.units, "the parameter set, ssd:Units");
            const unit to = lookup_unit(v.unit, target.instance, nullptr, "ssd:Units");
            x = unit_conversion(from, to)(std::get<double>(x));
        }
        sys_.set_parameter({sys_.instances()[target.instance].name, v.name}, x);
    } catch (const error& e) {
        fail(p.file, p.line, error(errc::invalid_connection, e.what()));
    }
}

void builder::apply_binding(const ssp_binding& b, const std::string& scope, bool component_scope) {
    std::vector<std::string> ignored;
    for (const auto& p : b.parameters) {
        // A component's binding names its variables; a system's names hierarchical ones ("comp.var").
        std::optional<std::size_t> instance;
        std::string variable = p.variable;
        if (component_scope) {
            instance = component_of_.at(scope);
        } else if (auto found = sys_.instance_prefix_of(qualify(scope, p.variable))) {
            instance = found;
            variable = qualify(scope, p.variable).substr(sys_.instances()[*found].name.size() + 1);
        }
        const std::size_t index =
            instance ? sys_.instances()[*instance].description->index_of(variable) : std::size_t{0};
        if (index == 0) {
            ignored.push_back(p.variable);
            continue;
        }
        apply_parameter(b, p, {*instance, index - 1});
    }
    if (ignored.empty())
        return;
    std::string list;
    for (std::size_t k = 0; k < ignored.size() && k < 5; ++k)
        list += (k == 0 ? "" : ", ") + ignored[k];
    if (ignored.size() > 5)
        list += ", ...";
    const std::string target = component_scope ? "component '" + scope + "'"
                                               : (scope.empty() ? "the system" : "system '" + scope + "'");
    notice(b.file, b.line,
           std::to_string(ignored.size()) + " parameter" + (ignored.size() == 1 ? "" : "s") +
               " of this binding" + (b.source.empty() ? "" : " ('" + b.source + "')") + " match" +
               (ignored.size() == 1 ? "es" : "") + " no variable of " + target + " and " +
               (ignored.size() == 1 ? "is" : "are") + " ignored, as SSP 1.0 says: " + list);
}

// One node per connector: of a component (an FMU variable) or of a system (a relay). A chain from
// an FMU output through system connectors to FMU inputs becomes one connection per input, whose
// transform is, hop by hop, the unit conversion to the next connector's unit (unless the hop
// suppresses it), then the hop's own transformation (SSP 1.0: conversions come first).
void builder::add_connections() {
    struct node {
        bool component = false;
        std::size_t index = 0; ///< component or system
        std::string connector;
        variable_ref var; ///< component
        std::string unit; ///< declared (or, for a component, the FMU's); empty: none
        std::vector<std::size_t> connections;
    };
    std::vector<node> nodes;
    std::unordered_map<std::string, std::size_t> node_of;
    std::vector<std::pair<std::size_t, std::size_t>> ends(sf_.connections.size());
    auto intern = [&](const ssp_endpoint& e) {
        const std::string key = e.element + '\x1f' + e.connector;
        if (auto it = node_of.find(key); it != node_of.end())
            return it->second;
        node n;
        n.connector = e.connector;
        if (auto comp = component_of_.find(e.element); comp != component_of_.end()) {
            n.component = true;
            n.index = comp->second;
            n.var = sys_.resolve({e.element, e.connector});
            const ssp_connector* declared = find_connector(sf_.components[n.index].connectors, e.connector);
            n.unit =
                declared != nullptr && !declared->unit.empty() ? declared->unit : sys_.variable(n.var).unit;
        } else {
            n.index = system_of_.at(e.element);
            const ssp_connector* declared = find_connector(sf_.systems[n.index].connectors, e.connector);
            if (declared == nullptr)
                throw error(errc::invalid_connection,
                            (e.element.empty() ? "the top-level system" : "system '" + e.element + "'") +
                                " has no connector '" + e.connector + "' (declare it in its ssd:Connectors)");
            n.unit = declared->unit;
        }
        node_of.emplace(key, nodes.size());
        nodes.push_back(std::move(n));
        return nodes.size() - 1;
    };
    for (std::size_t k = 0; k < sf_.connections.size(); ++k) {
        const auto& c = sf_.connections[k];
        try {
            ends[k] = {intern(c.start), intern(c.end)};
        } catch (const error& e) {
            fail(sf_.display, c.line,
                 error(errc::invalid_connection,
                       "connection " + c.start.str() + " -> " + c.end.str() + ": " + e.what()));
        }
        nodes[ends[k].first].connections.push_back(k);
        nodes[ends[k].second].connections.push_back(k);
    }
    auto is_source = [&](const node& n) {
        if (!n.component)
            return false;
        const auto c = sys_.variable(n.var).causality_;
        return c == causality::output || c == causality::calculated_parameter;
    };
    struct flat_connection {
        std::size_t last; ///< the connection that reaches the target (file order of the result)
        variable_ref source;
        variable_ref target;
        value_transform transform;
    };
    std::vector<flat_connection> flat;
    std::vector<bool> used(sf_.connections.size(), false);
    std::vector<bool> expanded(nodes.size(), false);
    constexpr std::size_t unseen = static_cast<std::size_t>(-1);
    std::vector<std::size_t> seen_from(nodes.size(), unseen); // the source whose search reached a relay
    struct state {
        std::size_t node;
        value_transform transform;
        std::string unit;
    };
    for (std::size_t k = 0; k < sf_.connections.size(); ++k) {
        for (std::size_t start : {ends[k].first, ends[k].second}) {
            if (expanded[start] || !is_source(nodes[start]))
                continue;
            expanded[start] = true;
            const variable_ref source = nodes[start].var;
            const var_type type = sys_.variable(source).type;
            std::vector<state> todo{{start, {}, nodes[start].unit}};
            while (!todo.empty()) {
                const state at = todo.back();
                todo.pop_back();
                for (std::size_t ci : nodes[at.node].connections) {
                    const auto& c = sf_.connections[ci];
                    const std::size_t next = ends[ci].first == at.node ? ends[ci].second : ends[ci].first;
                    if (next == start || (!nodes[next].component && seen_from[next] == start))
                        continue;
                    used[ci] = true;
                    value_transform t = at.transform;
                    std::string unit_now = at.unit;
                    try {
                        const std::string& to = nodes[next].unit;
                        if (type == var_type::real && !unit_now.empty() && !to.empty() && unit_now != to &&
                            !c.suppress_unit_conversion) {
                            const std::size_t fmu =
                                nodes[next].component ? nodes[next].var.instance : source.instance;
                            const unit a = lookup_unit(unit_now, source.instance, nullptr, "ssd:Units");
                            const unit b = lookup_unit(to, fmu, nullptr, "ssd:Units");
                            t = t.then(value_transform::linear(unit_conversion(a, b)));
                        }
                        if (!to.empty())
                            unit_now = to;
                        const auto& x = c.transformation;
                        const char* needs = nullptr;
                        switch (x.type) {
                        case ssp_transformation::kind::none:
                            break;
                        case ssp_transformation::kind::linear:
                            if (type != var_type::real)
                                needs = "ssc:LinearTransformation applies to Real connectors";
                            else
                                t = t.then(value_transform::linear({x.factor, x.offset}));
                            break;
                        case ssp_transformation::kind::boolean_map:
                            if (type != var_type::boolean)
                                needs = "ssc:BooleanMappingTransformation applies to Boolean connectors";
                            else
                                t = t.then(value_transform::booleans(x.booleans));
                            break;
                        case ssp_transformation::kind::integer_map:
                            if (type != var_type::integer && type != var_type::enumeration)
                                needs = "ssc:IntegerMappingTransformation applies to Integer and Enumeration "
                                        "connectors";
                            else
                                t = t.then(value_transform::integers(x.integers));
                            break;
                        }
                        if (needs != nullptr)
                            throw error(errc::invalid_connection, std::string(needs) + "; " +
                                                                      sys_.name_of(source) + " is " +
                                                                      to_string(type));
                    } catch (const error& e) {
                        fail(sf_.display, c.line,
                             error(errc::invalid_connection,
                                   "connection " + c.start.str() + " -> " + c.end.str() + ": " + e.what()));
                    }
                    if (nodes[next].component) {
                        flat.push_back({ci, source, nodes[next].var, std::move(t)});
                    } else {
                        seen_from[next] = start;
                        todo.push_back({next, std::move(t), std::move(unit_now)});
                    }
                }
            }
        }
    }
    std::stable_sort(flat.begin(), flat.end(),
                     [](const flat_connection& a, const flat_connection& b) { return a.last < b.last; });
    for (const auto& f : flat) {
        try {
            sys_.connect({sys_.instances()[f.source.instance].name, sys_.variable(f.source).name},
                         {sys_.instances()[f.target.instance].name, sys_.variable(f.target).name},
                         f.transform);
        } catch (const error& e) {
            fail(sf_.display, sf_.connections[f.last].line, e);
        }
    }
    // Connections that no FMU output reaches: between two component connectors, the usual checks say
    // why; through system connectors, nothing feeds them.
    for (std::size_t k = 0; k < sf_.connections.size(); ++k) {
        if (used[k])
            continue;
        const auto& c = sf_.connections[k];
        const node& a = nodes[ends[k].first];
        const node& b = nodes[ends[k].second];
        if (a.component && b.component) {
            try {
                sys_.connect({c.start.element, c.start.connector}, {c.end.element, c.end.connector});
            } catch (const error& e) {
                fail(sf_.display, c.line, e);
            }
            continue;
        }
        notice(sf_.display, c.line,
               "connection " + c.start.str() + " -> " + c.end.str() +
                   " is reached from no FMU output (nothing outside feeds the connectors of the top-level "
                   "system): ignored");
    }
}

system_structure builder::run(
    const std::function<std::shared_ptr<const model_description>(const std::filesystem::path&)>& describe) {
    add_components(describe);
    // Precedence (SSP 1.0): later bindings at one level over earlier ones, a system's bindings over
    // those of the elements inside it. So: components' bindings, then systems' from the deepest up.
    for (const auto& c : sf_.components)
        for (const auto& b : c.bindings)
            apply_binding(b, c.name, true);
    std::vector<const ssp_system*> systems;
    for (const auto& s : sf_.systems)
        systems.push_back(&s);
    std::stable_sort(systems.begin(), systems.end(),
                     [](const ssp_system* a, const ssp_system* b) { return a->depth > b->depth; });
    for (const auto* s : systems)
        for (const auto& b : s->bindings)
            apply_binding(b, s->name, false);
    add_connections();
    return std::move(sys_);
}

} // namespace

system_structure build_system(
    const system_file& sf,
    const std::function<std::shared_ptr<const model_description>(const std::filesystem::path&)>& describe,
    std::vector<std::string>* notices) {
    return builder(sf, notices).run(describe);
}

} // namespace flm::master
