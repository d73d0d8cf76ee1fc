#include "flm/master/model_description.hpp"

#include <algorithm>
#include <charconv>
#include <set>
#include <sstream>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "xml_document.hpp"

namespace flm::master {

using detail::attribute;
using detail::children;
using detail::name_of;
using detail::xml_document;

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

const scalar_variable* model_description::find(const std::string& name) const {
    for (const auto& v : variables)
        if (v.name == name)
            return &v;
    return nullptr;
}

std::size_t model_description::index_of(const std::string& name) const {
    for (std::size_t i = 0; i < variables.size(); ++i)
        if (variables[i].name == name)
            return i + 1;
    return 0;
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

class parser {
public:
    parser(const std::filesystem::path& file, const std::string& display)
        : doc_(file, errc::bad_model_description, display) {}
    parser(std::string_view text, const std::string& display)
        : doc_(text, display, errc::bad_model_description, display) {}

    model_description run();

private:
    [[noreturn]] void fail(const xmlNode* n, const std::string& what) const { doc_.fail(n, what); }

    std::string required(const xmlNode* n, const char* attr) const {
        auto v = attribute(n, attr);
        if (!v)
            fail(n, "<" + name_of(n) + "> lacks the required attribute '" + attr + "'");
        return *v;
    }
    std::string optional_text(const xmlNode* n, const char* attr) const {
        return attribute(n, attr).value_or("");
    }

    std::optional<double> real_attr(const xmlNode* n, const char* attr) const {
        auto v = attribute(n, attr);
        if (!v)
            return std::nullopt;
        auto x = parse_real(*v);
        if (!x)
            fail(n, std::string("attribute '") + attr + "' is not a real number: '" + *v + "'");
        return x;
    }
    std::optional<int> int_attr(const xmlNode* n, const char* attr) const {
        auto v = attribute(n, attr);
        if (!v)
            return std::nullopt;
        auto x = parse_int(*v);
        if (!x)
            fail(n, std::string("attribute '") + attr + "' is not an integer: '" + *v + "'");
        return x;
    }
    bool bool_attr(const xmlNode* n, const char* attr, bool fallback) const {
        auto v = attribute(n, attr);
        if (!v)
            return fallback;
        auto x = parse_bool(*v);
        if (!x)
            fail(n, std::string("attribute '") + attr + "' is not a boolean: '" + *v + "'");
        return *x;
    }

    void read_units(const xmlNode* n, model_description& md);
    void read_types(const xmlNode* n, model_description& md);
    void read_variables(const xmlNode* n, model_description& md);
    scalar_variable read_variable(const xmlNode* n, const model_description& md);
    std::vector<unknown> read_unknowns(const xmlNode* n, const model_description& md, bool outputs);
    void read_co_simulation(const xmlNode* n, model_description& md);

    xml_document doc_;
};

model_description parser::run() {
    const xmlNode* root = doc_.root();
    if (name_of(root) != "fmiModelDescription")
        fail(root, "root element is <" + name_of(root) + ">, expected <fmiModelDescription>");
    model_description md;
    md.file = doc_.file();
    md.display_name = doc_.display();
    md.fmi_version = required(root, "fmiVersion");
    if (md.fmi_version != "2.0")
        fail(root, "fmiVersion is '" + md.fmi_version + "'; only FMI 2.0 is supported");
    md.model_name = required(root, "modelName");
    md.guid = required(root, "guid");
    md.description = optional_text(root, "description");
    md.author = optional_text(root, "author");
    md.version = optional_text(root, "version");
    md.generation_tool = optional_text(root, "generationTool");
    md.generation_date_and_time = optional_text(root, "generationDateAndTime");
    md.variable_naming_convention = attribute(root, "variableNamingConvention").value_or("flat");
    if (md.variable_naming_convention != "flat" && md.variable_naming_convention != "structured")
        fail(root, "variableNamingConvention must be 'flat' or 'structured', not '" +
                       md.variable_naming_convention + "'");
    if (auto n = int_attr(root, "numberOfEventIndicators")) {
        if (*n < 0)
            fail(root, "numberOfEventIndicators is negative");
        md.number_of_event_indicators = static_cast<std::uint32_t>(*n);
    }

    const xmlNode* co_sim = nullptr;
    const xmlNode* variables = nullptr;
    const xmlNode* structure = nullptr;
    std::set<std::string> seen;
    for (const xmlNode* c : children(root)) {
        const std::string name = name_of(c);
        static const std::set<std::string> once = {"UnitDefinitions",   "TypeDefinitions",   "LogCategories",
                                                   "DefaultExperiment", "VendorAnnotations", "ModelVariables",
                                                   "ModelStructure",    "CoSimulation",      "ModelExchange"};
        if (once.count(name) != 0 && !seen.insert(name).second)
            fail(c, "<" + name + "> appears more than once");
        if (name == "UnitDefinitions")
            read_units(c, md);
        else if (name == "TypeDefinitions")
            read_types(c, md);
        else if (name == "ModelVariables")
            variables = c;
        else if (name == "ModelStructure")
            structure = c;
        else if (name == "CoSimulation")
            co_sim = c;
        else if (name == "DefaultExperiment") {
            md.experiment.start_time = real_attr(c, "startTime");
            md.experiment.stop_time = real_attr(c, "stopTime");
            md.experiment.tolerance = real_attr(c, "tolerance");
            md.experiment.step_size = real_attr(c, "stepSize");
            if (md.experiment.step_size && !(*md.experiment.step_size > 0))
                fail(c, "DefaultExperiment stepSize must be positive");
        }
    }
    if (co_sim == nullptr)
        fail(root, "no <CoSimulation> element: this is not a co-simulation FMU");
    read_co_simulation(co_sim, md);
    if (variables == nullptr)
        fail(root, "no <ModelVariables> element");
    read_variables(variables, md);
    if (structure == nullptr)
        fail(root, "no <ModelStructure> element");
    for (const xmlNode* c : children(structure)) {
        const std::string name = name_of(c);
        if (name == "Outputs")
            md.outputs = read_unknowns(c, md, true);
        else if (name == "Derivatives")
            md.derivatives = read_unknowns(c, md, false);
        else if (name == "InitialUnknowns")
            md.initial_unknowns = read_unknowns(c, md, false);
        else
            fail(c, "unexpected <" + name + "> in <ModelStructure>");
    }
    return md;
}

void parser::read_co_simulation(const xmlNode* n, model_description& md) {
    auto& cs = md.co_simulation;
    cs.model_identifier = required(n, "modelIdentifier");
    const auto& id = cs.model_identifier;
    if (id.empty() || id.find('/') != std::string::npos || id.find('\\') != std::string::npos || id == "." ||
        id == ".." || id.find('\0') != std::string::npos)
        fail(n, "modelIdentifier '" + id + "' is not a valid file name");
    cs.needs_execution_tool = bool_attr(n, "needsExecutionTool", false);
    cs.can_handle_variable_communication_step_size =
        bool_attr(n, "canHandleVariableCommunicationStepSize", false);
    cs.can_interpolate_inputs = bool_attr(n, "canInterpolateInputs", false);
    cs.max_output_derivative_order = int_attr(n, "maxOutputDerivativeOrder").value_or(0);
    cs.can_run_asynchronuously = bool_attr(n, "canRunAsynchronuously", false);
    cs.can_be_instantiated_only_once_per_process = bool_attr(n, "canBeInstantiatedOnlyOncePerProcess", false);
    cs.can_not_use_memory_management_functions = bool_attr(n, "canNotUseMemoryManagementFunctions", false);
    cs.can_get_and_set_fmu_state = bool_attr(n, "canGetAndSetFMUstate", false);
    cs.can_serialize_fmu_state = bool_attr(n, "canSerializeFMUstate", false);
    cs.provides_directional_derivative = bool_attr(n, "providesDirectionalDerivative", false);
}

void parser::read_units(const xmlNode* n, model_description& md) {
    for (const xmlNode* u : children(n)) {
        if (name_of(u) != "Unit")
            fail(u, "unexpected <" + name_of(u) + "> in <UnitDefinitions>");
        unit_definition def;
        def.name = required(u, "name");
        for (const xmlNode* b : children(u)) {
            if (name_of(b) != "BaseUnit")
                continue; // DisplayUnit: not needed by the master
            for (const char* key : {"kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor", "offset"})
                if (auto x = real_attr(b, key))
                    def.base_unit[key] = *x;
        }
        md.units.push_back(std::move(def));
    }
}

void parser::read_types(const xmlNode* n, model_description& md) {
    std::set<std::string> names;
    for (const xmlNode* s : children(n)) {
        if (name_of(s) != "SimpleType")
            fail(s, "unexpected <" + name_of(s) + "> in <TypeDefinitions>");
        type_definition t;
        t.name = required(s, "name");
        if (!names.insert(t.name).second)
            fail(s, "duplicate SimpleType name '" + t.name + "'");
        auto kids = children(s);
        if (kids.size() != 1 || !var_type_from_element(name_of(kids.front())))
            fail(s, "SimpleType '" + t.name +
                        "' must contain exactly one of Real, Integer, Boolean, String, Enumeration");
        const xmlNode* e = kids.front();
        t.type = *var_type_from_element(name_of(e));
        t.quantity = optional_text(e, "quantity");
        t.unit = optional_text(e, "unit");
        t.display_unit = optional_text(e, "displayUnit");
        if (t.type == var_type::real) {
            t.min = real_attr(e, "min");
            t.max = real_attr(e, "max");
        } else if (t.type == var_type::integer || t.type == var_type::enumeration) {
            if (auto x = int_attr(e, "min"))
                t.min = *x;
            if (auto x = int_attr(e, "max"))
                t.max = *x;
        }
        if (t.type == var_type::enumeration) {
            std::set<std::string> item_names;
            for (const xmlNode* item : children(e)) {
                if (name_of(item) != "Item")
                    fail(item, "unexpected <" + name_of(item) + "> in Enumeration '" + t.name + "'");
                enumeration_item it;
                it.name = required(item, "name");
                auto v = int_attr(item, "value");
                if (!v)
                    fail(item, "<Item> lacks the required attribute 'value'");
                it.value = *v;
                it.description = optional_text(item, "description");
                if (!item_names.insert(it.name).second)
                    fail(item, "duplicate Item name '" + it.name + "' in Enumeration '" + t.name + "'");
                t.items.push_back(std::move(it));
            }
            if (t.items.empty())
                fail(e, "Enumeration '" + t.name + "' has no Item");
        }
        if (!t.unit.empty() && !md.units.empty() &&
            std::none_of(md.units.begin(), md.units.end(),
                         [&](const unit_definition& u) { return u.name == t.unit; }))
            fail(e, "unit '" + t.unit + "' is not in <UnitDefinitions>");
        md.types.push_back(std::move(t));
    }
}

scalar_variable parser::read_variable(const xmlNode* n, const model_description& md) {
    scalar_variable v;
    v.line = xmlGetLineNo(n);
    v.name = required(n, "name");
    if (v.name.empty())
        fail(n, "ScalarVariable with an empty name");
    const std::string vr_text = required(n, "valueReference");
    {
        auto t = trim(vr_text);
        std::uint32_t vr = 0;
        auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), vr);
        if (t.empty() || ec != std::errc{} || end != t.data() + t.size())
            fail(n, "variable '" + v.name + "': valueReference '" + vr_text +
                        "' is not an unsigned 32-bit integer");
        v.vr = vr;
    }
    v.description = optional_text(n, "description");
    if (auto c = attribute(n, "causality")) {
        auto parsed = causality_from_string(*c);
        if (!parsed)
            fail(n, "variable '" + v.name + "': unknown causality '" + *c + "'");
        v.causality_ = *parsed;
    }
    const xmlNode* type_node = nullptr;
    for (const xmlNode* c : children(n)) {
        if (name_of(c) == "Annotations")
            continue;
        if (type_node != nullptr || !var_type_from_element(name_of(c)))
            fail(c, "variable '" + v.name +
                        "': expected exactly one of Real, Integer, Boolean, String, Enumeration");
        type_node = c;
    }
    if (type_node == nullptr)
        fail(n, "variable '" + v.name + "': no type element (Real, Integer, Boolean, String, Enumeration)");
    v.type = *var_type_from_element(name_of(type_node));

    if (auto s = attribute(n, "variability")) {
        auto parsed = variability_from_string(*s);
        if (!parsed)
            fail(n, "variable '" + v.name + "': unknown variability '" + *s + "'");
        v.variability_ = *parsed;
    } else if (v.type != var_type::real) {
        v.variability_ = variability::discrete; // 'continuous' is only legal for Real
    }
    if (v.variability_ == variability::continuous && v.type != var_type::real)
        fail(n, "variable '" + v.name + "': only Real variables can be continuous");

    // Declared type: must exist and have the same base type; unit and bounds are inherited.
    const type_definition* declared = nullptr;
    if (auto dt = attribute(type_node, "declaredType")) {
        v.declared_type = *dt;
        for (const auto& t : md.types)
            if (t.name == *dt)
                declared = &t;
        if (declared == nullptr)
            fail(type_node,
                 "variable '" + v.name + "': declaredType '" + *dt + "' is not in <TypeDefinitions>");
        if (declared->type != v.type)
            fail(type_node, "variable '" + v.name + "': declaredType '" + *dt + "' is " +
                                to_string(declared->type) + ", the variable is " + to_string(v.type));
        v.unit = declared->unit;
        v.min = declared->min;
        v.max = declared->max;
    } else if (v.type == var_type::enumeration) {
        fail(type_node, "variable '" + v.name + "': an Enumeration needs a declaredType");
    }
    if (auto u = attribute(type_node, "unit"))
        v.unit = *u;
    if (v.type == var_type::real) {
        if (auto x = real_attr(type_node, "min"))
            v.min = x;
        if (auto x = real_attr(type_node, "max"))
            v.max = x;
    } else if (v.type == var_type::integer || v.type == var_type::enumeration) {
        if (auto x = int_attr(type_node, "min"))
            v.min = *x;
        if (auto x = int_attr(type_node, "max"))
            v.max = *x;
    }
    if (!v.unit.empty() && !md.units.empty() &&
        std::none_of(md.units.begin(), md.units.end(),
                     [&](const unit_definition& u) { return u.name == v.unit; }))
        fail(type_node, "variable '" + v.name + "': unit '" + v.unit + "' is not in <UnitDefinitions>");

    if (auto s = attribute(type_node, "start")) {
        switch (v.type) {
        case var_type::real:
            v.start = *real_attr(type_node, "start");
            break;
        case var_type::integer:
        case var_type::enumeration:
            v.start = *int_attr(type_node, "start");
            break;
        case var_type::boolean:
            v.start = bool_attr(type_node, "start", false);
            break;
        case var_type::string:
            v.start = *s;
            break;
        }
    }

    // FMI 2.0 Table of causality x variability (section 2.2.7) and the defaults of 'initial'.
    const auto c = v.causality_;
    const auto var = v.variability_;
    auto bad = [&](const char* why) {
        fail(n, "variable '" + v.name + "': causality '" + to_string(c) + "' with variability '" +
                    to_string(var) + "' is not allowed (" + why + ")");
    };
    if (var == variability::constant && c != causality::output && c != causality::local)
        bad("constants are outputs or locals");
    if ((c == causality::parameter || c == causality::calculated_parameter) && var != variability::fixed &&
        var != variability::tunable)
        bad("parameters are fixed or tunable");
    if ((c == causality::input || c == causality::output) &&
        (var == variability::fixed || var == variability::tunable))
        bad("inputs and outputs are discrete or continuous");
    if (c == causality::independent && (var != variability::continuous || v.type != var_type::real))
        bad("the independent variable is a continuous Real");

    initial_kind def = initial_kind::calculated;
    if (var == variability::constant || c == causality::parameter)
        def = initial_kind::exact;
    if (c == causality::input || c == causality::independent)
        def = initial_kind::none;
    v.initial = def;
    if (auto i = attribute(n, "initial")) {
        const auto parsed = initial_from_string(*i);
        if (!parsed)
            fail(n, "variable '" + v.name + "': unknown initial '" + *i + "'");
        v.initial = *parsed;
        if (c == causality::input || c == causality::independent)
            fail(n, "variable '" + v.name + "': inputs and the independent variable have no 'initial'");
        if (c == causality::parameter && v.initial != initial_kind::exact)
            fail(n, "variable '" + v.name + "': a parameter must have initial='exact'");
    }
    if (!v.start &&
        (v.initial == initial_kind::exact || v.initial == initial_kind::approx || c == causality::input))
        fail(type_node, "variable '" + v.name + "': a start value is required (causality '" + to_string(c) +
                            "', initial '" + to_string(v.initial) + "')");
    return v;
}

void parser::read_variables(const xmlNode* n, model_description& md) {
    std::set<std::string> names;
    for (const xmlNode* c : children(n)) {
        if (name_of(c) != "ScalarVariable")
            fail(c, "unexpected <" + name_of(c) + "> in <ModelVariables>");
        scalar_variable v = read_variable(c, md);
        if (!names.insert(v.name).second)
            fail(c, "duplicate variable name '" + v.name + "'");
        // Aliases: same value reference and the same fmi2 value class.
        v.alias_of = md.variables.size() + 1;
        for (std::size_t k = 0; k < md.variables.size(); ++k) {
            const auto& other = md.variables[k];
            if (other.vr != v.vr || !same_api_type(other.type, v.type))
                continue;
            if (other.type != v.type)
                fail(c, "variable '" + v.name + "' shares valueReference " + std::to_string(v.vr) +
                            " with '" + other.name + "' but is " + to_string(v.type) + ", not " +
                            to_string(other.type));
            if (v.variability_ == variability::constant && other.variability_ != variability::constant)
                fail(c, "variable '" + v.name + "' is a constant alias of the non-constant '" + other.name +
                            "'");
            v.alias_of = other.alias_of;
            break;
        }
        md.variables.push_back(std::move(v));
    }
}

std::vector<unknown> parser::read_unknowns(const xmlNode* n, const model_description& md, bool outputs) {
    std::vector<unknown> out;
    const std::size_t count = md.variables.size();
    for (const xmlNode* u : children(n)) {
        if (name_of(u) != "Unknown")
            fail(u, "unexpected <" + name_of(u) + "> in <" + name_of(n) + ">");
        unknown item;
        auto idx = int_attr(u, "index");
        if (!idx)
            fail(u, "<Unknown> lacks the required attribute 'index'");
        if (*idx < 1 || static_cast<std::size_t>(*idx) > count)
            fail(u, "index " + std::to_string(*idx) + " is outside 1.." + std::to_string(count) +
                        " (ModelStructure indices are 1-based)");
        item.index = static_cast<std::size_t>(*idx);
        if (outputs && md.variables[item.index - 1].causality_ != causality::output)
            fail(u, "<Outputs> lists '" + md.variables[item.index - 1].name + "', which is not an output");
        if (auto deps = attribute(u, "dependencies")) {
            std::vector<std::size_t> list;
            std::istringstream in(*deps);
            std::string tok;
            while (in >> tok) {
                auto d = parse_int(tok);
                if (!d || *d < 1 || static_cast<std::size_t>(*d) > count)
                    fail(u, "dependency '" + tok + "' is not an index in 1.." + std::to_string(count));
                list.push_back(static_cast<std::size_t>(*d));
            }
            item.dependencies = std::move(list);
        }
        out.push_back(std::move(item));
    }
    return out;
}

} // namespace

model_description parse_model_description(const std::filesystem::path& file, const std::string& display) {
    return parser(file, display).run();
}

model_description parse_model_description_text(std::string_view xml, const std::string& display) {
    return parser(xml, display).run();
}

} // namespace flm::master
