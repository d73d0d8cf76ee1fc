// Model-description and model-structure rules (MD-, MS-, XS-, CS-001). The file is read safely by
// the master's XML layer (no DTD, no network); then every element is walked and every violation
// reported, instead of the master parser's first-error-stops.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <libxml/xmlschemas.h>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "internal.hpp"
#include "xml_document.hpp"

namespace flm::check::detail {

namespace {

using master::causality;
using master::initial_kind;
using master::var_type;
using master::variability;
using master::detail::attribute;
using master::detail::children;
using master::detail::name_of;
using master::detail::xml_document;

std::optional<std::uint32_t> parse_u32(const std::string& text) {
    const auto t = master::trim(text);
    std::uint32_t v = 0;
    auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc{} || end != t.data() + t.size())
        return std::nullopt;
    return v;
}

bool c_identifier(const std::string& s) {
    if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_'))
        return false;
    return std::all_of(s.begin(), s.end(),
                       [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

struct simple_type {
    var_type type = var_type::real;
    std::string unit;
    std::optional<double> min, max;
    std::set<long long> item_values;
};

struct variable {
    const xmlNode* node = nullptr;
    const xmlNode* type_node = nullptr;
    std::string name;
    std::optional<std::uint32_t> vr;
    std::optional<var_type> type;
    std::optional<causality> causality_;
    std::optional<variability> variability_;
    std::optional<initial_kind> initial; ///< effective (default applied) when the combination is legal
    bool has_start = false;
    std::optional<double> start_number;
    std::string declared_type;
    std::optional<std::size_t> derivative; ///< 1-based
};

class walker {
public:
    walker(const xml_document& doc, sink& out, description_result& result)
        : doc_(doc), out_(out), res_(result) {}

    void run();

private:
    void add(const char* id, const xmlNode* n, const std::string& msg) { out_.add(id, doc_.where(n), msg); }

    std::optional<std::string> required(const xmlNode* n, const char* attr, const std::string& what) {
        auto v = attribute(n, attr);
        if (!v)
            add("MD-004", n, what + " lacks the required attribute '" + attr + "'");
        return v;
    }
    std::optional<double> real_attr(const xmlNode* n, const char* attr, const std::string& what) {
        auto v = attribute(n, attr);
        if (!v)
            return std::nullopt;
        auto x = master::parse_real(*v);
        if (!x)
            add("MD-005", n, what + ": " + attr + "='" + *v + "' is not a real number");
        return x;
    }
    std::optional<double> int_attr(const xmlNode* n, const char* attr, const std::string& what) {
        auto v = attribute(n, attr);
        if (!v)
            return std::nullopt;
        auto x = master::parse_int(*v);
        if (!x)
            add("MD-005", n, what + ": " + attr + "='" + *v + "' is not an integer");
        return x ? std::optional<double>(*x) : std::nullopt;
    }
    std::optional<std::uint32_t> u32_attr(const xmlNode* n, const char* attr, const std::string& what) {
        auto v = attribute(n, attr);
        if (!v)
            return std::nullopt;
        auto x = parse_u32(*v);
        if (!x)
            add("MD-005", n, what + ": " + attr + "='" + *v + "' is not an unsigned 32-bit integer");
        return x;
    }
    bool bool_attr(const xmlNode* n, const char* attr, const std::string& what) {
        auto v = attribute(n, attr);
        if (!v)
            return false;
        auto x = master::parse_bool(*v);
        if (!x)
            add("MD-005", n, what + ": " + attr + "='" + *v + "' is not a boolean");
        return x.value_or(false);
    }
    std::optional<double> bound_attr(const xmlNode* n, var_type t, const char* attr,
                                     const std::string& what) {
        if (t == var_type::real)
            return real_attr(n, attr, what);
        if (t == var_type::integer || t == var_type::enumeration)
            return int_attr(n, attr, what);
        return std::nullopt;
    }

    void root_attributes(const xmlNode* root);
    void co_simulation(const xmlNode* n);
    void units(const xmlNode* n);
    void types(const xmlNode* n);
    void log_categories(const xmlNode* n);
    void default_experiment(const xmlNode* n);
    void variables(const xmlNode* n);
    void read_variable(const xmlNode* n);
    void check_unit(const xmlNode* n, const std::string& who);
    void aliases();
    void structure(const xmlNode* n);
    std::vector<std::size_t> unknowns(const xmlNode* list, const std::string& list_name,
                                      const std::set<std::size_t>& knowns, bool initial);
    bool is_output(std::size_t index) const { return vars_[index - 1].causality_ == causality::output; }

    const xml_document& doc_;
    sink& out_;
    description_result& res_;
    std::map<std::string, std::set<std::string>> units_; ///< unit -> display units
    std::map<std::string, simple_type> types_;
    std::vector<variable> vars_;
};

void walker::run() {
    const xmlNode* root = doc_.root();
    if (name_of(root) != "fmiModelDescription") {
        add("MD-002", root, "the root element is <" + name_of(root) + ">, not <fmiModelDescription>");
        return;
    }
    root_attributes(root);

    static const std::vector<std::string> sections = {
        "UnitDefinitions", "TypeDefinitions", "LogCategories", "DefaultExperiment", "VendorAnnotations",
        "ModelVariables",  "ModelStructure",  "CoSimulation",  "ModelExchange"};
    std::map<std::string, const xmlNode*> first;
    for (const xmlNode* c : children(root)) {
        const std::string name = name_of(c);
        if (std::find(sections.begin(), sections.end(), name) == sections.end()) {
            add("MD-007", c, "unexpected element <" + name + "> in <fmiModelDescription>");
            continue;
        }
        if (first.count(name) != 0) {
            add("MD-007", c, "<" + name + "> appears more than once");
            continue;
        }
        first[name] = c;
    }
    auto get = [&](const char* name) -> const xmlNode* {
        auto it = first.find(name);
        return it == first.end() ? nullptr : it->second;
    };
    if (const xmlNode* cs = get("CoSimulation"))
        co_simulation(cs);
    else
        add("MD-006", root, "no <CoSimulation> element: not a co-simulation FMU");
    if (const xmlNode* u = get("UnitDefinitions"))
        units(u);
    if (const xmlNode* t = get("TypeDefinitions"))
        types(t);
    if (const xmlNode* l = get("LogCategories"))
        log_categories(l);
    if (const xmlNode* d = get("DefaultExperiment"))
        default_experiment(d);
    if (const xmlNode* v = get("ModelVariables"))
        variables(v);
    else
        add("MD-007", root, "no <ModelVariables> element");
    if (const xmlNode* s = get("ModelStructure"))
        structure(s);
    else
        add("MD-007", root, "no <ModelStructure> element");
}

void walker::root_attributes(const xmlNode* root) {
    auto& md = res_.md;
    if (auto v = required(root, "fmiVersion", "<fmiModelDescription>")) {
        md.fmi_version = *v;
        if (*v != "2.0")
            add("MD-002", root, "fmiVersion is '" + *v + "', not '2.0'");
    }
    if (auto v = required(root, "modelName", "<fmiModelDescription>"))
        md.model_name = *v;
    auto guid = attribute(root, "guid");
    if (!guid)
        add("MD-003", root, "<fmiModelDescription> has no guid attribute");
    else if (master::trim(*guid).empty())
        add("MD-003", root, "guid is empty");
    else
        md.guid = *guid;
    if (auto v = attribute(root, "variableNamingConvention"); v && *v != "flat" && *v != "structured")
        add("MD-005", root, "variableNamingConvention='" + *v + "' is neither 'flat' nor 'structured'");
    u32_attr(root, "numberOfEventIndicators", "<fmiModelDescription>");
}

void walker::co_simulation(const xmlNode* n) {
    auto& cs = res_.md.co_simulation;
    const std::string what = "<CoSimulation>";
    if (auto id = required(n, "modelIdentifier", what)) {
        if (!c_identifier(*id)) {
            add("MD-008", n, "modelIdentifier '" + *id + "' is not a valid C identifier");
        } else {
            cs.model_identifier = *id;
            res_.usable = true;
        }
    }
    cs.needs_execution_tool = bool_attr(n, "needsExecutionTool", what);
    cs.can_handle_variable_communication_step_size =
        bool_attr(n, "canHandleVariableCommunicationStepSize", what);
    cs.can_interpolate_inputs = bool_attr(n, "canInterpolateInputs", what);
    cs.max_output_derivative_order = static_cast<int>(
        std::min<std::uint32_t>(u32_attr(n, "maxOutputDerivativeOrder", what).value_or(0), 1000));
    cs.can_run_asynchronuously = bool_attr(n, "canRunAsynchronuously", what);
    cs.can_be_instantiated_only_once_per_process = bool_attr(n, "canBeInstantiatedOnlyOncePerProcess", what);
    cs.can_not_use_memory_management_functions = bool_attr(n, "canNotUseMemoryManagementFunctions", what);
    cs.can_get_and_set_fmu_state = bool_attr(n, "canGetAndSetFMUstate", what);
    cs.can_serialize_fmu_state = bool_attr(n, "canSerializeFMUstate", what);
    cs.provides_directional_derivative = bool_attr(n, "providesDirectionalDerivative", what);
    if (cs.can_serialize_fmu_state && !cs.can_get_and_set_fmu_state)
        add("CS-001", n, "canSerializeFMUstate is true but canGetAndSetFMUstate is false");
}

void walker::units(const xmlNode* n) {
    for (const xmlNode* u : children(n)) {
        if (name_of(u) != "Unit") {
            add("MD-007", u, "unexpected <" + name_of(u) + "> in <UnitDefinitions>");
            continue;
        }
        auto name = required(u, "name", "<Unit>");
        if (!name)
            continue;
        if (units_.count(*name) != 0)
            add("MD-010", u, "duplicate Unit name '" + *name + "'");
        auto& displays = units_[*name];
        for (const xmlNode* b : children(u)) {
            const std::string what = "Unit '" + *name + "' <" + name_of(b) + ">";
            if (name_of(b) == "BaseUnit") {
                for (const char* key : {"kg", "m", "s", "A", "K", "mol", "cd", "rad"})
                    int_attr(b, key, what);
                real_attr(b, "factor", what);
                real_attr(b, "offset", what);
            } else if (name_of(b) == "DisplayUnit") {
                if (auto d = required(b, "name", what)) {
                    if (!displays.insert(*d).second)
                        add("MD-010", b, "duplicate DisplayUnit '" + *d + "' in Unit '" + *name + "'");
                }
                real_attr(b, "factor", what);
                real_attr(b, "offset", what);
            } else {
                add("MD-007", b, "unexpected <" + name_of(b) + "> in Unit '" + *name + "'");
            }
        }
    }
}

void walker::check_unit(const xmlNode* n, const std::string& who) {
    auto unit = attribute(n, "unit");
    if (unit && units_.count(*unit) == 0)
        add("MD-019", n, who + ": unit '" + *unit + "' is not defined in <UnitDefinitions>");
    if (auto d = attribute(n, "displayUnit")) {
        if (!unit)
            return; // a displayUnit of the declared type's unit: checked there
        auto it = units_.find(*unit);
        if (it != units_.end() && it->second.count(*d) == 0)
            add("MD-019", n, who + ": displayUnit '" + *d + "' is not a DisplayUnit of unit '" + *unit + "'");
    }
}

void walker::types(const xmlNode* n) {
    for (const xmlNode* s : children(n)) {
        if (name_of(s) != "SimpleType") {
            add("MD-007", s, "unexpected <" + name_of(s) + "> in <TypeDefinitions>");
            continue;
        }
        auto name = required(s, "name", "<SimpleType>");
        if (!name)
            continue;
        const std::string who = "SimpleType '" + *name + "'";
        if (types_.count(*name) != 0) {
            add("MD-010", s, "duplicate SimpleType name '" + *name + "'");
            continue;
        }
        auto kids = children(s);
        if (kids.size() != 1 || !master::var_type_from_element(name_of(kids.front()))) {
            add("MD-007", s,
                who + " must contain exactly one of Real, Integer, Boolean, String, Enumeration");
            continue;
        }
        const xmlNode* e = kids.front();
        simple_type t;
        t.type = *master::var_type_from_element(name_of(e));
        t.unit = attribute(e, "unit").value_or("");
        check_unit(e, who);
        t.min = bound_attr(e, t.type, "min", who);
        t.max = bound_attr(e, t.type, "max", who);
        if (t.min && t.max && *t.min > *t.max)
            add("MD-020", e,
                who + ": min " + master::format_real(*t.min) + " > max " + master::format_real(*t.max));
        if (t.type == var_type::enumeration) {
            std::set<std::string> item_names;
            for (const xmlNode* item : children(e)) {
                if (name_of(item) != "Item") {
                    add("MD-007", item, "unexpected <" + name_of(item) + "> in Enumeration " + who);
                    continue;
                }
                auto iname = required(item, "name", "<Item> of " + who);
                auto ivalue = attribute(item, "value");
                if (!ivalue) {
                    add("MD-004", item, "<Item> of " + who + " lacks the required attribute 'value'");
                    continue;
                }
                auto v = master::parse_int(*ivalue);
                if (!v) {
                    add("MD-005", item, who + ": Item value='" + *ivalue + "' is not an integer");
                    continue;
                }
                if (iname && !item_names.insert(*iname).second)
                    add("MD-022", item, who + ": duplicate Item name '" + *iname + "'");
                if (!t.item_values.insert(*v).second)
                    add("MD-022", item, who + ": duplicate Item value " + std::to_string(*v));
            }
            if (item_names.empty() && t.item_values.empty())
                add("MD-022", e, "Enumeration " + who + " has no Item");
        }
        types_[*name] = std::move(t);
    }
}

void walker::log_categories(const xmlNode* n) {
    std::set<std::string> names;
    for (const xmlNode* c : children(n)) {
        if (name_of(c) != "Category") {
            add("MD-007", c, "unexpected <" + name_of(c) + "> in <LogCategories>");
            continue;
        }
        if (auto name = required(c, "name", "<Category>"); name && !names.insert(*name).second)
            add("MD-010", c, "duplicate log Category '" + *name + "'");
    }
}

void walker::default_experiment(const xmlNode* n) {
    auto& e = res_.md.experiment;
    const std::string what = "<DefaultExperiment>";
    e.start_time = real_attr(n, "startTime", what);
    e.stop_time = real_attr(n, "stopTime", what);
    e.tolerance = real_attr(n, "tolerance", what);
    e.step_size = real_attr(n, "stepSize", what);
    if (e.start_time && e.stop_time && !(*e.start_time < *e.stop_time))
        add("MD-023", n,
            "startTime " + master::format_real(*e.start_time) + " is not before stopTime " +
                master::format_real(*e.stop_time));
    if (e.step_size && !(*e.step_size > 0 && std::isfinite(*e.step_size)))
        add("MD-023", n, "stepSize " + master::format_real(*e.step_size) + " is not positive");
    if (e.tolerance && !(*e.tolerance > 0))
        add("MD-023", n, "tolerance " + master::format_real(*e.tolerance) + " is not positive");
}

void walker::variables(const xmlNode* n) {
    std::set<std::string> names;
    for (const xmlNode* c : children(n)) {
        if (name_of(c) != "ScalarVariable") {
            add("MD-007", c, "unexpected <" + name_of(c) + "> in <ModelVariables>");
            continue;
        }
        read_variable(c);
        const auto& v = vars_.back();
        if (!v.name.empty() && !names.insert(v.name).second)
            add("MD-009", c, "duplicate variable name '" + v.name + "'");
    }
    if (vars_.empty())
        add("MD-007", n, "<ModelVariables> has no ScalarVariable");
    // derivative="i": a Real variable's index (needs the whole list).
    for (auto& v : vars_) {
        if (!v.type_node || v.type != var_type::real)
            continue;
        auto text = attribute(v.type_node, "derivative");
        if (!text)
            continue;
        auto d = parse_u32(*text);
        if (!d) {
            add("MD-005", v.type_node,
                "variable '" + v.name + "': derivative='" + *text + "' is not an index");
            continue;
        }
        if (*d < 1 || *d > vars_.size() || vars_[*d - 1].type != var_type::real) {
            add("MD-024", v.type_node,
                "variable '" + v.name + "': derivative=\"" + *text +
                    "\" is not the index of a Real variable (1.." + std::to_string(vars_.size()) + ")");
            continue;
        }
        v.derivative = *d;
    }
    aliases();
    // The lenient model description for the binary and run stages.
    for (const auto& v : vars_) {
        master::scalar_variable s;
        s.name = v.name;
        s.vr = v.vr.value_or(0);
        s.type = v.type.value_or(var_type::real);
        s.causality_ = v.causality_.value_or(causality::local);
        s.variability_ = v.variability_.value_or(variability::continuous);
        s.initial = v.initial.value_or(initial_kind::none);
        s.line = xmlGetLineNo(v.node);
        res_.md.variables.push_back(std::move(s));
    }
}

void walker::read_variable(const xmlNode* n) {
    vars_.emplace_back();
    variable& v = vars_.back();
    v.node = n;
    const std::string index = std::to_string(vars_.size());
    if (auto name = required(n, "name", "ScalarVariable #" + index)) {
        v.name = *name;
        if (name->empty())
            add("MD-004", n, "ScalarVariable #" + index + " has an empty name");
    }
    const std::string who = "variable '" + (v.name.empty() ? "#" + index : v.name) + "'";
    if (required(n, "valueReference", who))
        v.vr = u32_attr(n, "valueReference", who);

    bool enums_ok = true;
    if (auto c = attribute(n, "causality")) {
        v.causality_ = master::causality_from_string(*c);
        if (!v.causality_) {
            add("MD-005", n, who + ": unknown causality '" + *c + "'");
            enums_ok = false;
        }
    } else {
        v.causality_ = causality::local;
    }
    for (const xmlNode* c : children(n)) {
        if (name_of(c) == "Annotations")
            continue;
        if (!master::var_type_from_element(name_of(c))) {
            add("MD-007", c, who + ": unexpected element <" + name_of(c) + ">");
            continue;
        }
        if (v.type_node != nullptr) {
            add("MD-007", c, who + ": more than one type element");
            continue;
        }
        v.type_node = c;
        v.type = master::var_type_from_element(name_of(c));
    }
    if (v.type_node == nullptr) {
        add("MD-007", n, who + ": no type element (Real, Integer, Boolean, String, Enumeration)");
        return;
    }
    const var_type type = *v.type;
    const xmlNode* t = v.type_node;

    if (auto s = attribute(n, "variability")) {
        v.variability_ = master::variability_from_string(*s);
        if (!v.variability_) {
            add("MD-005", n, who + ": unknown variability '" + *s + "'");
            enums_ok = false;
        }
    } else {
        // FMI 2.0's default is continuous, which only a Real can be; like the master, a missing
        // variability of another type is read as discrete.
        v.variability_ = type == var_type::real ? variability::continuous : variability::discrete;
    }
    std::optional<initial_kind> explicit_initial;
    if (auto i = attribute(n, "initial")) {
        explicit_initial = master::initial_from_string(*i);
        if (!explicit_initial) {
            add("MD-005", n, who + ": unknown initial '" + *i + "'");
            enums_ok = false;
        }
    }

    // Declared type and units.
    const simple_type* declared = nullptr;
    if (auto dt = attribute(t, "declaredType")) {
        v.declared_type = *dt;
        auto it = types_.find(*dt);
        if (it == types_.end())
            add("MD-018", t, who + ": declaredType '" + *dt + "' is not in <TypeDefinitions>");
        else if (it->second.type != type)
            add("MD-018", t,
                who + ": declaredType '" + *dt + "' is " + master::to_string(it->second.type) +
                    ", the variable is " + master::to_string(type));
        else
            declared = &it->second;
    } else if (type == var_type::enumeration) {
        add("MD-018", t, who + ": an Enumeration variable needs a declaredType");
    }
    if (type == var_type::real)
        check_unit(t, who);
    else if (attribute(t, "unit") || attribute(t, "displayUnit"))
        add("MD-005", t, who + ": unit and displayUnit are attributes of Real only");

    // Bounds and start.
    std::optional<double> min = bound_attr(t, type, "min", who);
    std::optional<double> max = bound_attr(t, type, "max", who);
    if (min && max && *min > *max)
        add("MD-020", t, who + ": min " + master::format_real(*min) + " > max " + master::format_real(*max));
    if (declared != nullptr) {
        min = min ? min : declared->min;
        max = max ? max : declared->max;
    }
    if (auto s = attribute(t, "start")) {
        v.has_start = true;
        switch (type) {
        case var_type::real:
            v.start_number = real_attr(t, "start", who);
            break;
        case var_type::integer:
        case var_type::enumeration:
            v.start_number = int_attr(t, "start", who);
            break;
        case var_type::boolean:
            bool_attr(t, "start", who);
            break;
        case var_type::string:
            break;
        }
        if (v.start_number && ((min && *v.start_number < *min) || (max && *v.start_number > *max)))
            add("MD-021", t,
                who + ": start " + master::format_real(*v.start_number) + " is outside [" +
                    (min ? master::format_real(*min) : "-inf") + ", " +
                    (max ? master::format_real(*max) : "inf") + "]");
        if (type == var_type::enumeration && v.start_number && declared != nullptr &&
            declared->item_values.count(static_cast<long long>(*v.start_number)) == 0)
            add("MD-022", t,
                who + ": start " + master::format_real(*v.start_number) + " is not an item of '" +
                    v.declared_type + "'");
    }
    if (type == var_type::real)
        bool_attr(t, "reinit", who);

    if (!enums_ok)
        return;

    // Causality x variability (FMI 2.0 §2.2.7, the five illegal kinds of cells).
    const causality c = *v.causality_;
    const variability var = *v.variability_;
    const std::string combo =
        who + ": causality '" + master::to_string(c) + "' with variability '" + master::to_string(var) + "'";
    const char* why = nullptr;
    if (var == variability::continuous && type != var_type::real)
        why = "only Real variables can be continuous";
    else if (var == variability::constant && c != causality::output && c != causality::local)
        why = "constants are outputs or locals";
    else if ((c == causality::parameter || c == causality::calculated_parameter) &&
             var != variability::fixed && var != variability::tunable)
        why = "parameters are fixed or tunable";
    else if ((c == causality::input || c == causality::output) &&
             (var == variability::fixed || var == variability::tunable))
        why = "inputs and outputs are discrete or continuous";
    else if (c == causality::independent && var != variability::continuous)
        why = "the independent variable is continuous";
    else if (c == causality::independent && type != var_type::real)
        why = "the independent variable is a Real";
    if (why != nullptr) {
        add("MD-014", n, combo + " is not allowed (" + why + ")");
        return;
    }

    // Initial: allowed values and the default, from the table of §2.2.7.
    std::set<initial_kind> allowed;
    initial_kind def = initial_kind::calculated;
    if (c == causality::input || c == causality::independent) {
        def = initial_kind::none;
    } else if (var == variability::constant || c == causality::parameter) {
        allowed = {initial_kind::exact};
        def = initial_kind::exact;
    } else if (c == causality::calculated_parameter ||
               (c == causality::local && (var == variability::fixed || var == variability::tunable))) {
        allowed = {initial_kind::approx, initial_kind::calculated};
    } else {
        allowed = {initial_kind::exact, initial_kind::approx, initial_kind::calculated};
    }
    v.initial = def;
    if (explicit_initial) {
        if (allowed.count(*explicit_initial) == 0) {
            add("MD-015", n,
                combo + ": initial='" + master::to_string(*explicit_initial) + "' is not allowed" +
                    (allowed.empty() ? " (no initial attribute for this causality)" : ""));
            return;
        }
        v.initial = *explicit_initial;
    }
    const bool needs_start = v.initial == initial_kind::exact || v.initial == initial_kind::approx ||
                             c == causality::input || var == variability::constant;
    if (needs_start && !v.has_start)
        add("MD-016", t,
            who + ": a start value is required (causality '" + master::to_string(c) + "', initial '" +
                master::to_string(*v.initial) + "')");
    if (v.has_start && (v.initial == initial_kind::calculated || c == causality::independent))
        add("MD-017", t,
            who + ": a start value is not allowed (" +
                (c == causality::independent ? std::string("independent variable")
                                             : std::string("initial 'calculated'")) +
                ")");
}

void walker::aliases() {
    // Alias sets: same value reference and the same fmi2 value class.
    std::map<std::pair<int, std::uint32_t>, std::vector<std::size_t>> sets;
    for (std::size_t i = 0; i < vars_.size(); ++i) {
        const auto& v = vars_[i];
        if (!v.vr || !v.type)
            continue;
        const var_type api = *v.type == var_type::enumeration ? var_type::integer : *v.type;
        sets[{static_cast<int>(api), *v.vr}].push_back(i);
    }
    for (const auto& [key, members] : sets) {
        if (members.size() < 2)
            continue;
        const auto& first = vars_[members.front()];
        const std::string vr = std::to_string(key.second);
        bool types_ok = true;
        for (std::size_t k = 1; k < members.size(); ++k) {
            const auto& v = vars_[members[k]];
            if (v.type != first.type ||
                (v.type == var_type::enumeration && v.declared_type != first.declared_type)) {
                add("MD-011", v.node,
                    "variable '" + v.name + "' (" + master::to_string(*v.type) +
                        (v.declared_type.empty() ? "" : " " + v.declared_type) + ") shares valueReference " +
                        vr + " with '" + first.name + "' (" + master::to_string(*first.type) +
                        (first.declared_type.empty() ? "" : " " + first.declared_type) + ")");
                types_ok = false;
            }
        }
        if (!types_ok)
            continue;
        std::size_t constants = 0;
        std::vector<std::string> with_start;
        for (std::size_t m : members) {
            const auto& v = vars_[m];
            if (v.variability_ == variability::constant)
                ++constants;
            else if (v.has_start)
                with_start.push_back(v.name);
        }
        if (constants != 0 && constants != members.size())
            add("MD-013", vars_[members.back()].node,
                "the alias set of valueReference " + vr + " (" + master::to_string(*first.type) +
                    ") mixes constant and non-constant variables");
        if (with_start.size() > 1) {
            std::string list;
            for (std::size_t k = 0; k < with_start.size() && k < 10; ++k)
                list += (list.empty() ? "'" : ", '") + with_start[k] + "'";
            if (with_start.size() > 10)
                list += ", ...";
            add("MD-012", vars_[members.back()].node,
                "the alias set of valueReference " + vr + " has " + std::to_string(with_start.size()) +
                    " non-constant variables with a start value: " + list);
        }
    }
}

std::vector<std::size_t> walker::unknowns(const xmlNode* list, const std::string& list_name,
                                          const std::set<std::size_t>& knowns, bool initial) {
    std::vector<std::size_t> out;
    std::set<std::size_t> seen;
    const std::size_t count = vars_.size();
    std::size_t previous = 0;
    for (const xmlNode* u : children(list)) {
        if (name_of(u) != "Unknown") {
            add("MD-007", u, "unexpected <" + name_of(u) + "> in <" + list_name + ">");
            continue;
        }
        auto text = required(u, "index", "<Unknown> in <" + list_name + ">");
        if (!text)
            continue;
        auto idx = parse_u32(*text);
        if (!idx) {
            add("MD-005", u, "<" + list_name + "> index='" + *text + "' is not an unsigned integer");
            continue;
        }
        if (*idx < 1 || *idx > count) {
            add("MS-003", u,
                "<" + list_name + "> index " + *text + " is outside 1.." + std::to_string(count) +
                    " (ScalarVariable indices are 1-based)");
            continue;
        }
        const std::size_t index = *idx;
        const std::string who = "<" + list_name + "> '" + vars_[index - 1].name + "' (index " + *text + ")";
        if (index <= previous)
            add("MS-008", u,
                who + (seen.count(index) != 0 ? " is listed twice" : " is out of ascending index order"));
        previous = std::max(previous, index);
        seen.insert(index);
        out.push_back(index);
        std::size_t n_deps = 0;
        auto deps = attribute(u, "dependencies");
        if (deps) {
            std::istringstream in(*deps);
            std::string tok;
            while (in >> tok) {
                ++n_deps;
                auto d = parse_u32(tok);
                if (!d) {
                    add("MD-005", u, who + ": dependency '" + tok + "' is not an unsigned integer");
                    continue;
                }
                if (*d < 1 || *d > count) {
                    add("MS-003", u, who + ": dependency " + tok + " is outside 1.." + std::to_string(count));
                    continue;
                }
                if (knowns.count(*d) == 0)
                    add("MS-004", u,
                        who + ": dependency " + tok + " ('" + vars_[*d - 1].name + "') is not a known (" +
                            (initial ? "an input, the independent variable or initial='exact'"
                                     : "an input, a continuous state or the independent variable") +
                            ")");
            }
        }
        if (auto kinds = attribute(u, "dependenciesKind")) {
            static const std::set<std::string> valid = {"dependent", "constant", "fixed", "tunable",
                                                        "discrete"};
            std::istringstream in(*kinds);
            std::string tok;
            std::size_t n_kinds = 0;
            while (in >> tok) {
                ++n_kinds;
                if (valid.count(tok) == 0)
                    add("MS-005", u, who + ": dependenciesKind '" + tok + "' is not a valid kind");
            }
            if (!deps)
                add("MS-005", u, who + ": dependenciesKind without dependencies");
            else if (n_kinds != n_deps)
                add("MS-005", u,
                    who + ": " + std::to_string(n_kinds) + " dependenciesKind for " + std::to_string(n_deps) +
                        " dependencies");
        }
    }
    return out;
}

void walker::structure(const xmlNode* n) {
    const xmlNode* outputs = nullptr;
    const xmlNode* derivatives = nullptr;
    const xmlNode* initial = nullptr;
    for (const xmlNode* c : children(n)) {
        const std::string name = name_of(c);
        const xmlNode** slot = name == "Outputs"           ? &outputs
                               : name == "Derivatives"     ? &derivatives
                               : name == "InitialUnknowns" ? &initial
                                                           : nullptr;
        if (slot == nullptr)
            add("MD-007", c, "unexpected <" + name + "> in <ModelStructure>");
        else if (*slot != nullptr)
            add("MD-007", c, "<" + name + "> appears more than once");
        else
            *slot = c;
    }
    // Continuous states: the variables some derivative attribute points at.
    std::set<std::size_t> states;
    for (const auto& v : vars_)
        if (v.derivative)
            states.insert(*v.derivative);
    std::set<std::size_t> knowns = states;
    std::set<std::size_t> initial_knowns;
    for (std::size_t i = 0; i < vars_.size(); ++i) {
        const auto& v = vars_[i];
        if (v.causality_ == causality::input || v.causality_ == causality::independent) {
            knowns.insert(i + 1);
            initial_knowns.insert(i + 1);
        }
        if (v.initial == initial_kind::exact)
            initial_knowns.insert(i + 1);
    }
    std::vector<std::size_t> listed_outputs;
    if (outputs != nullptr) {
        listed_outputs = unknowns(outputs, "Outputs", knowns, false);
        for (std::size_t idx : listed_outputs)
            if (!is_output(idx))
                add("MS-002", outputs,
                    "<Outputs> lists '" + vars_[idx - 1].name + "' (index " + std::to_string(idx) +
                        "), whose causality is not output");
    }
    const std::set<std::size_t> output_set(listed_outputs.begin(), listed_outputs.end());
    for (std::size_t i = 0; i < vars_.size(); ++i)
        if (vars_[i].causality_ == causality::output && output_set.count(i + 1) == 0)
            add("MS-001", outputs != nullptr ? outputs : n,
                "output '" + vars_[i].name + "' (index " + std::to_string(i + 1) +
                    ") is not listed in <Outputs>");
    std::vector<std::size_t> listed_derivatives;
    if (derivatives != nullptr) {
        listed_derivatives = unknowns(derivatives, "Derivatives", knowns, false);
        for (std::size_t idx : listed_derivatives)
            if (vars_[idx - 1].type != var_type::real || !vars_[idx - 1].derivative)
                add("MS-006", derivatives,
                    "<Derivatives> lists '" + vars_[idx - 1].name + "' (index " + std::to_string(idx) +
                        "), which is not a Real with a derivative attribute");
    }
    // Required initial unknowns.
    const std::set<std::size_t> derivative_set(listed_derivatives.begin(), listed_derivatives.end());
    std::set<std::size_t> required_set;
    for (std::size_t i = 0; i < vars_.size(); ++i) {
        const auto& v = vars_[i];
        const bool unknown_initial =
            v.initial == initial_kind::approx || v.initial == initial_kind::calculated;
        const bool state_or_derivative = states.count(i + 1) != 0 || derivative_set.count(i + 1) != 0;
        if ((v.causality_ == causality::output && unknown_initial) ||
            v.causality_ == causality::calculated_parameter || (state_or_derivative && unknown_initial))
            required_set.insert(i + 1);
    }
    if (initial == nullptr) {
        if (!required_set.empty()) {
            std::string list;
            std::size_t shown = 0;
            for (std::size_t idx : required_set) {
                if (++shown > 10) {
                    list += ", ...";
                    break;
                }
                list += (list.empty() ? "'" : ", '") + vars_[idx - 1].name + "'";
            }
            add("MS-009", n, "no <InitialUnknowns>, although " + list + " must be listed there");
        }
    } else {
        const auto listed = unknowns(initial, "InitialUnknowns", initial_knowns, true);
        const std::set<std::size_t> listed_set(listed.begin(), listed.end());
        for (std::size_t idx : required_set)
            if (listed_set.count(idx) == 0)
                add("MS-007", initial,
                    "'" + vars_[idx - 1].name + "' (index " + std::to_string(idx) + ", causality '" +
                        master::to_string(vars_[idx - 1].causality_.value_or(causality::local)) +
                        "') is missing from <InitialUnknowns>");
        for (std::size_t idx : listed_set)
            // A variable whose initial is unknown (already an MD finding) is not judged again.
            if (required_set.count(idx) == 0 &&
                (vars_[idx - 1].initial || vars_[idx - 1].causality_ == causality::calculated_parameter))
                add("MS-007", initial,
                    "<InitialUnknowns> lists '" + vars_[idx - 1].name + "' (index " + std::to_string(idx) +
                        "), which is not an initial unknown");
    }
    for (std::size_t idx : listed_outputs)
        res_.md.outputs.push_back({idx, std::nullopt});
}

// --- XSD (libxml2 xmlSchema) ---

struct schema_errors {
    sink* out;
    std::string display;
};

void on_schema_error(void* ctx, xmlErrorPtr e) {
    auto* s = static_cast<schema_errors*>(ctx);
    if (s == nullptr || e == nullptr)
        return;
    std::string msg = e->message != nullptr ? e->message : "schema violation";
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' '))
        msg.pop_back();
    s->out->add("XS-001", s->display + ":" + std::to_string(e->line), msg);
}

void on_schema_parse_error(void* ctx, xmlErrorPtr e) {
    auto* text = static_cast<std::string*>(ctx);
    if (text != nullptr && e != nullptr && e->message != nullptr && text->empty())
        *text = e->message;
}

void validate_schema(const xml_document& doc, const std::filesystem::path& dir, sink& out) {
    const std::string xsd = (dir / "fmi2ModelDescription.xsd").string();
    std::unique_ptr<xmlSchemaParserCtxt, decltype(&xmlSchemaFreeParserCtxt)> pctxt(
        xmlSchemaNewParserCtxt(xsd.c_str()), &xmlSchemaFreeParserCtxt);
    if (!pctxt)
        throw master::error(master::errc::usage, "--schema: cannot read " + xsd);
    std::string parse_error;
    xmlSchemaSetParserStructuredErrors(pctxt.get(), &on_schema_parse_error, &parse_error);
    std::unique_ptr<xmlSchema, decltype(&xmlSchemaFree)> schema(xmlSchemaParse(pctxt.get()), &xmlSchemaFree);
    if (!schema)
        throw master::error(master::errc::usage,
                            "--schema: " + xsd + " is not a usable XML schema: " + parse_error);
    std::unique_ptr<xmlSchemaValidCtxt, decltype(&xmlSchemaFreeValidCtxt)> vctxt(
        xmlSchemaNewValidCtxt(schema.get()), &xmlSchemaFreeValidCtxt);
    if (!vctxt)
        throw master::error(master::errc::io_error, "out of memory creating the schema validator");
    schema_errors ctx{&out, doc.display()};
    xmlSchemaSetValidStructuredErrors(vctxt.get(), &on_schema_error, &ctx);
    const int rc = xmlSchemaValidateDoc(vctxt.get(), doc.root()->doc);
    if (rc != 0 && out.count("XS-001") == 0)
        out.add("XS-001", doc.display(), "does not validate against " + xsd);
}

} // namespace

description_result check_model_description(const std::filesystem::path& xml, const std::string& display,
                                           const options& opts, sink& out) {
    description_result result;
    std::unique_ptr<xml_document> doc;
    try {
        doc = std::make_unique<xml_document>(xml, master::errc::bad_model_description, display);
    } catch (const master::error& e) {
        out.add("MD-001", "", e.what());
        return result;
    }
    result.parsed = true;
    if (opts.schema_dir)
        validate_schema(*doc, *opts.schema_dir, out);
    walker(*doc, out, result).run();
    return result;
}

} // namespace flm::check::detail
