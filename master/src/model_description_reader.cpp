// The model-description reader: modelDescription.xml (FMI 2.0, or the FMI 3.0 co-simulation subset
// that flm-cosim imports) → model_description, every violation of model_description_rules() reported
// to a sink. The XML is read safely into a compact tree (xml_tree: no DTD, no network); then every
// element is walked. Each finding says whether it is fatal: whether the master, an importer that
// runs anyone's FMU, must refuse the description (a value it cannot read, a name it cannot resolve)
// or can live with it (an output missing from <Outputs>, a start value outside [min, max]), which
// only `check` reports.
//
// An FMI 3.0 document goes through the same walk; its branches (variables named by their type
// element, value references in <ModelStructure>, <Start> children of Strings) are marked "FMI 3.0",
// and what the master cannot import is a fatal MD-002 finding naming the feature.
//
// Every step is O(n log n) or better in the number of variables and dependencies.

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <concepts>
#include <map>
#include <memory>
#include <set>
#include <tuple>
#include <type_traits>

#include <libxml/xmlschemas.h>

#include "flm/master/errors.hpp"
#include "flm/master/model_description.hpp"
#include "flm/master/number_format.hpp"
#include "xml_document.hpp"

namespace flm::master {

/// The reader finds duplicate names and alias sets in the lookup tables build_index() sorted.
struct detail::model_description_access {
    static const std::vector<std::pair<std::uint64_t, std::size_t>>& by_name(const model_description& md) {
        return md.by_name_;
    }
    static const std::vector<std::size_t>& by_reference(const model_description& md) {
        return md.by_reference_;
    }
};

namespace {

using detail::model_description_access;
using detail::xml_element;

const rule& rule_by_id(std::string_view id) {
    for (const auto& r : model_description_rules())
        if (id == r.id)
            return r;
    throw std::logic_error("model-description reader: no rule " + std::string(id));
}

std::optional<std::uint32_t> parse_u32(std::string_view text) {
    const auto t = trim(text);
    std::uint32_t v = 0;
    auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc{} || end != t.data() + t.size())
        return std::nullopt;
    return v;
}

bool c_identifier(std::string_view s) {
    if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_'))
        return false;
    return std::all_of(s.begin(), s.end(),
                       [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

/// What the master needs of a modelIdentifier: it names binaries/<platform>/<id>.so.
bool file_name(std::string_view s) {
    return !s.empty() && s != "." && s != ".." && s.find_first_of(std::string_view("/\\\0", 3)) == s.npos;
}

std::string text(std::string_view s) {
    return std::string(s);
}

// How a finding names its subject ("variable 'x'"): text, or a callable that makes it, so that the
// name is only built when there is a finding (a description of 10^5 valid variables makes none).
std::string str(const std::string& s) {
    return s;
}
std::string str(const char* s) {
    return s;
}
template <class F>
requires std::invocable<const F&> std::string str(const F& f) {
    return f();
}

/// Splits a blank-separated list without copying.
template <class F> void for_each_token(std::string_view list, F&& f) {
    std::size_t i = 0;
    while (i < list.size()) {
        while (i < list.size() && std::isspace(static_cast<unsigned char>(list[i])))
            ++i;
        std::size_t j = i;
        while (j < list.size() && !std::isspace(static_cast<unsigned char>(list[j])))
            ++j;
        if (j > i && !f(list.substr(i, j - i)))
            return;
        i = j;
    }
}

/// FMI 3.0 variable (or, with the suffix "Type", type definition) elements that the master imports,
/// and the master's type each maps to: Float64 and Float32 travel as Real, Int8..UInt64 as Integer.
std::optional<std::pair<var_type, number_type>> fmi3_type(std::string_view element,
                                                          std::string_view suffix = {}) {
    if (!suffix.empty()) {
        if (!element.ends_with(suffix))
            return std::nullopt;
        element.remove_suffix(suffix.size());
    }
    static constexpr std::array<std::pair<std::string_view, std::pair<var_type, number_type>>, 13> known = {{
        {"Float64", {var_type::real, number_type::native}},
        {"Float32", {var_type::real, number_type::float32}},
        {"Int8", {var_type::integer, number_type::int8}},
        {"UInt8", {var_type::integer, number_type::uint8}},
        {"Int16", {var_type::integer, number_type::int16}},
        {"UInt16", {var_type::integer, number_type::uint16}},
        {"Int32", {var_type::integer, number_type::native}},
        {"UInt32", {var_type::integer, number_type::uint32}},
        {"Int64", {var_type::integer, number_type::int64}},
        {"UInt64", {var_type::integer, number_type::uint64}},
        {"Boolean", {var_type::boolean, number_type::native}},
        {"String", {var_type::string, number_type::native}},
        {"Binary", {var_type::binary, number_type::native}},
    }};
    for (const auto& [name, type] : known)
        if (element == name)
            return type;
    return std::nullopt;
}

/// A number as a double (64-bit integers beyond 2^53 round): bounds and the start/min/max findings.
double number_as_double(const value& x) {
    return std::visit(
        [](const auto& y) -> double {
            if constexpr (std::is_arithmetic_v<std::decay_t<decltype(y)>>)
                return static_cast<double>(y);
            else
                return 0.0;
        },
        x);
}

/// FMI 3.0 types that the master does not import (yet), refused by name.
bool fmi3_unsupported_type(std::string_view element, std::string_view suffix = {}) {
    if (!suffix.empty()) {
        if (!element.ends_with(suffix))
            return false;
        element.remove_suffix(suffix.size());
    }
    static constexpr std::array<std::string_view, 2> others = {"Clock", "Enumeration"};
    return std::find(others.begin(), others.end(), element) != others.end();
}

struct simple_type_facts {
    var_type type = var_type::real;
    number_type number = number_type::native;
    std::optional<double> min, max;
    std::set<long long> item_values;
    std::size_t index = 0; ///< into model_description::types
};

/// What the walker learns about a variable beyond scalar_variable: where it is, and which of its
/// values were read (a value that was not keeps its default and is not judged again).
struct variable_facts {
    xml_element node, type_node;
    bool vr_ok = false;
    bool type_ok = false;
    bool has_start = false;
    std::optional<double> start_number;
    /// Effective initial (default applied) once causality, variability and initial are legal.
    std::optional<initial_kind> initial;
};

class description_reader {
public:
    description_reader(const detail::xml_tree& tree, model_description& md, diagnostics_sink& sink,
                       const reader_options& options)
        : tree_(tree), md_(md), sink_(sink), limits_(options.limits), accept_fmi3_(options.fmi3) {}

    void run();

private:
    void add(const char* id, xml_element at, std::string message, bool fatal, bool not_imported = false) {
        diagnostic d;
        d.violated = &rule_by_id(id);
        d.line = at ? at.line() : 0;
        d.message = std::move(message);
        d.fatal = fatal;
        d.not_imported = not_imported;
        sink_.report(d);
    }

    // Attribute readers: a missing required attribute is MD-004, a value of the wrong type MD-005.
    template <class W>
    std::optional<std::string_view> required(xml_element n, const char* attr, const W& what,
                                             bool fatal = true) {
        auto v = n.attribute(attr);
        if (!v)
            add("MD-004", n, str(what) + " lacks the required attribute '" + attr + "'", fatal);
        return v;
    }
    template <class W>
    std::optional<double> real_attr(xml_element n, const char* attr, const W& what, bool fatal) {
        auto v = n.attribute(attr);
        if (!v)
            return std::nullopt;
        auto x = parse_real(*v);
        if (!x)
            add("MD-005", n, str(what) + ": " + attr + "='" + text(*v) + "' is not a real number", fatal);
        return x;
    }
    template <class W>
    std::optional<int> int_attr(xml_element n, const char* attr, const W& what, bool fatal) {
        auto v = n.attribute(attr);
        if (!v)
            return std::nullopt;
        auto x = parse_int(*v);
        if (!x)
            add("MD-005", n, str(what) + ": " + attr + "='" + text(*v) + "' is not an integer", fatal);
        return x;
    }
    template <class W>
    std::optional<std::uint32_t> u32_attr(xml_element n, const char* attr, const W& what, bool fatal) {
        auto v = n.attribute(attr);
        if (!v)
            return std::nullopt;
        auto x = parse_u32(*v);
        if (!x)
            add("MD-005", n,
                str(what) + ": " + attr + "='" + text(*v) + "' is not an unsigned 32-bit integer", fatal);
        return x;
    }
    template <class W> bool bool_attr(xml_element n, const char* attr, const W& what, bool fatal) {
        auto v = n.attribute(attr);
        if (!v)
            return false;
        auto x = parse_bool(*v);
        if (!x)
            add("MD-005", n, str(what) + ": " + attr + "='" + text(*v) + "' is not a boolean", fatal);
        return x.value_or(false);
    }
    /// FMI 3.0 Float32 and Int8..UInt64: attribute `attr` as a value of that type, in its range
    /// (exactly, for 64-bit integers); a fatal MD-005 finding otherwise.
    template <class W>
    std::optional<value> number_attr(xml_element n, var_type t, number_type num, const char* attr,
                                     const W& what) {
        auto v = n.attribute(attr);
        if (!v)
            return std::nullopt;
        std::string why;
        auto x = t == var_type::real ? parse_float32(*v, why) : parse_integer(*v, num, why);
        if (!x)
            add("MD-005", n, str(what) + ": " + attr + "='" + text(*v) + "' " + why, true);
        return x;
    }
    /// min, max of a Real (a real number) or an Integer/Enumeration (an integer); of an FMI 3.0
    /// Float32 or Int8..UInt64, in its type's range (held as a double: 64-bit bounds beyond 2^53 round).
    template <class W>
    std::optional<double> bound_attr(xml_element n, var_type t, const char* attr, const W& what,
                                     number_type num = number_type::native) {
        if (num != number_type::native) {
            auto x = number_attr(n, t, num, attr, what);
            if (!x)
                return std::nullopt;
            return number_as_double(*x);
        }
        if (t == var_type::real)
            return real_attr(n, attr, what, true);
        if (t == var_type::integer || t == var_type::enumeration)
            if (auto x = int_attr(n, attr, what, true))
                return *x;
        return std::nullopt;
    }
    std::string optional_text(xml_element n, const char* attr) const {
        return text(n.attribute(attr).value_or(""));
    }

    void root_attributes(xml_element root);
    void co_simulation(xml_element n);
    void units(xml_element n);
    void types(xml_element n);
    void log_categories(xml_element n);
    void default_experiment(xml_element n);
    void variables(xml_element n);
    void read_variable(xml_element n);
    void derivatives();
    template <class W> void check_unit(xml_element n, const W& who);
    void aliases();
    void structure(xml_element n);
    std::vector<unknown> unknowns(const std::vector<xml_element>& items, const std::string& list_name,
                                  const std::vector<char>& knowns, bool initial);
    /// Counts `more` dependency indices (an array's elements each count); true, after the one
    /// fatal MD-001 finding, once they are over the reader's limit.
    bool count_dependencies(xml_element at, std::uint64_t more) {
        if (over_dependency_limit_)
            return true;
        dependencies_ += more;
        if (dependencies_ <= limits_.max_dependencies)
            return false;
        add("MD-001", at,
            "more than " + std::to_string(limits_.max_dependencies) +
                " dependency indices in <ModelStructure> (the reader's limit" +
                (fmi3_ ? "; an array counts each element)" : ")"),
            true);
        over_dependency_limit_ = true;
        return true;
    }
    bool parameter_like(std::size_t index) const {
        const auto& v = md_.variables[index - 1];
        return v.causality_ == causality::parameter || v.causality_ == causality::calculated_parameter ||
               v.variability_ == variability::constant || v.variability_ == variability::fixed ||
               v.variability_ == variability::tunable;
    }

    const detail::xml_tree& tree_;
    model_description& md_;
    diagnostics_sink& sink_;
    const model_description_limits& limits_;
    std::map<std::string, std::set<std::string>, std::less<>> units_; ///< unit -> display units
    std::map<std::string, simple_type_facts, std::less<>> types_;
    std::vector<variable_facts> facts_; ///< parallel to md_.variables
    std::size_t dependencies_ = 0;      ///< indices read from all dependencies lists
    bool over_dependency_limit_ = false;
    bool accept_fmi3_ = true;
    bool fmi3_ = false; ///< fmiVersion 3.0: the FMI 3.0 branches below
    /// FMI 3.0: value reference -> 1-based index (value references are unique in FMI 3.0; an
    /// array's is that of its first element entry).
    std::map<value_reference, std::size_t> by_vr_;
    /// FMI 3.0: what a <Dimension valueReference> may name, read before the variables (a structural
    /// parameter may follow the arrays it sizes).
    struct sizing_variable {
        std::string name;
        std::string_view element; ///< "UInt64", ...
        bool structural = false;
        std::optional<std::string_view> start;
    };
    std::map<value_reference, sizing_variable> sizing_;
    /// FMI 3.0: the array read_variable just read (no dimensions: a scalar), expanded by expand_array.
    struct pending_array {
        std::vector<std::uint64_t> dimensions;
        bool has_start = false;
        std::vector<std::string_view> starts; ///< the start attribute's tokens, or the <Start> values
    };
    pending_array array_;
    std::uint64_t array_elements_ = 0; ///< element entries made so far (bounded by max_array_elements)
    void scan_sizing_variables(xml_element n);
    template <class W> std::optional<std::uint64_t> dimension(xml_element d, const W& who);
    void expand_array();

    /// FMI 3.0: a feature flm-cosim does not import (fatal). Filed under MD-002, the rule of the FMI
    /// version the master reads, and marked not_imported: `check` reports it as such, not as a
    /// violation.
    void unsupported(xml_element at, const std::string& feature) {
        add("MD-002", at, "FMI 3.0 " + feature + " not supported by flm-cosim yet", true, true);
    }
    /// FMI 3.0: the 1-based index of the variable with value reference `text`, or 0 after a finding.
    template <class W> std::size_t index_of_vr(xml_element at, std::string_view text, const W& who);
};

void description_reader::run() {
    const xml_element root = tree_.root();
    if (root.name() != "fmiModelDescription") {
        add("MD-002", root, "the root element is <" + text(root.name()) + ">, not <fmiModelDescription>",
            true);
        return;
    }
    if (auto v = root.attribute("fmiVersion"))
        fmi3_ = *v == "3.0" || v->starts_with("3.0.");
    if (fmi3_ && !accept_fmi3_) { // read as FMI 2.0, everything else would be noise
        md_.fmi_version = text(*root.attribute("fmiVersion"));
        add("MD-002", root, "fmiVersion is '" + md_.fmi_version + "', not '2.0'", true);
        return;
    }
    root_attributes(root);

    // FMI 3.0 names the vendor section Annotations and adds ScheduledExecution.
    static constexpr std::array<std::string_view, 10> sections = {
        "UnitDefinitions", "TypeDefinitions", "LogCategories", "DefaultExperiment", "VendorAnnotations",
        "ModelVariables",  "ModelStructure",  "CoSimulation",  "ModelExchange",     "ScheduledExecution"};
    std::array<xml_element, sections.size()> first{};
    for (const xml_element c : root.children()) {
        const std::string_view section = fmi3_ && c.name() == "Annotations"           ? "VendorAnnotations"
                                         : fmi3_ && c.name() == "VendorAnnotations"   ? "(FMI 2.0 only)"
                                         : !fmi3_ && c.name() == "ScheduledExecution" ? "(FMI 3.0 only)"
                                                                                      : c.name();
        const auto it = std::find(sections.begin(), sections.end(), section);
        if (it == sections.end()) {
            add("MD-007", c, "unexpected element <" + text(c.name()) + "> in <fmiModelDescription>", false);
            continue;
        }
        auto& slot = first[static_cast<std::size_t>(it - sections.begin())];
        if (slot) {
            add("MD-007", c, "<" + text(c.name()) + "> appears more than once", true);
            continue;
        }
        slot = c;
    }
    auto get = [&](std::string_view name) {
        return first[static_cast<std::size_t>(std::find(sections.begin(), sections.end(), name) -
                                              sections.begin())];
    };
    if (const xml_element cs = get("CoSimulation"))
        co_simulation(cs);
    else if (const xml_element other =
                 get("ModelExchange") ? get("ModelExchange") : get("ScheduledExecution");
             fmi3_ && other)
        // Pointed at the interface the FMU has; Scheduled Execution runs clock-activated model
        // partitions (no fmi3DoStep), which needs a scheduler the master does not have.
        add("MD-006", other,
            std::string("no <CoSimulation> element: an FMI 3.0 ") +
                (other.name() == "ModelExchange"
                     ? "Model Exchange FMU"
                     : "Scheduled Execution FMU (model partitions activated by clocks)") +
                "; flm-cosim imports FMI 3.0 Co-Simulation only",
            true, true);
    else
        add("MD-006", root, "no <CoSimulation> element: not a co-simulation FMU", true);
    if (const xml_element u = get("UnitDefinitions"))
        units(u);
    if (const xml_element t = get("TypeDefinitions"))
        types(t);
    if (const xml_element l = get("LogCategories"))
        log_categories(l);
    if (const xml_element d = get("DefaultExperiment"))
        default_experiment(d);
    if (const xml_element v = get("ModelVariables"))
        variables(v);
    else
        add("MD-007", root, "no <ModelVariables> element", true);
    if (const xml_element s = get("ModelStructure"))
        structure(s);
    else
        add("MD-007", root, "no <ModelStructure> element", true);
}

void description_reader::root_attributes(xml_element root) {
    const std::string what = "<fmiModelDescription>";
    if (auto v = required(root, "fmiVersion", what)) {
        md_.fmi_version = text(*v);
        if (*v != "2.0" && !fmi3_)
            add("MD-002", root,
                "fmiVersion is '" + text(*v) + "', not '2.0'" + (accept_fmi3_ ? " or '3.0'" : ""), true);
    }
    if (auto v = required(root, "modelName", what))
        md_.model_name = text(*v);
    const char* token = fmi3_ ? "instantiationToken" : "guid"; // FMI 3.0 renamed the guid
    if (auto guid = root.attribute(token)) {
        md_.guid = text(*guid);
        if (trim(*guid).empty())
            add("MD-003", root, std::string(token) + " is empty", false);
    } else {
        add("MD-003", root, what + " lacks the required attribute '" + token + "'", true);
    }
    md_.description = optional_text(root, "description");
    md_.author = optional_text(root, "author");
    md_.version = optional_text(root, "version");
    md_.generation_tool = optional_text(root, "generationTool");
    md_.generation_date_and_time = optional_text(root, "generationDateAndTime");
    if (auto v = root.attribute("variableNamingConvention")) {
        md_.variable_naming_convention = text(*v);
        if (*v != "flat" && *v != "structured")
            add("MD-005", root,
                "variableNamingConvention='" + text(*v) + "' is neither 'flat' nor 'structured'", true);
    }
    if (!fmi3_)
        md_.number_of_event_indicators = u32_attr(root, "numberOfEventIndicators", what, true);
}

void description_reader::co_simulation(xml_element n) {
    auto& cs = md_.co_simulation;
    const std::string what = "<CoSimulation>";
    if (auto id = required(n, "modelIdentifier", what)) {
        if (!file_name(*id))
            add("MD-008", n,
                "modelIdentifier '" + text(*id) + "' is not a valid file name, nor a C identifier", true);
        else if (!c_identifier(*id))
            add("MD-008", n, "modelIdentifier '" + text(*id) + "' is not a valid C identifier", false);
        if (file_name(*id))
            cs.model_identifier = text(*id);
    }
    cs.needs_execution_tool = bool_attr(n, "needsExecutionTool", what, true);
    cs.can_handle_variable_communication_step_size =
        bool_attr(n, "canHandleVariableCommunicationStepSize", what, true);
    cs.max_output_derivative_order = static_cast<int>(
        std::min<std::uint32_t>(u32_attr(n, "maxOutputDerivativeOrder", what, true).value_or(0), 1000));
    cs.can_be_instantiated_only_once_per_process =
        bool_attr(n, "canBeInstantiatedOnlyOncePerProcess", what, true);
    // FMI 3.0 spells FMUState with a capital S and pluralises Derivatives.
    const char* get_set = fmi3_ ? "canGetAndSetFMUState" : "canGetAndSetFMUstate";
    const char* serialize = fmi3_ ? "canSerializeFMUState" : "canSerializeFMUstate";
    cs.can_get_and_set_fmu_state = bool_attr(n, get_set, what, true);
    cs.can_serialize_fmu_state = bool_attr(n, serialize, what, true);
    cs.provides_directional_derivative =
        bool_attr(n, fmi3_ ? "providesDirectionalDerivatives" : "providesDirectionalDerivative", what, true);
    if (fmi3_) {
        // The master instantiates with eventModeUsed and earlyReturnAllowed false and without an
        // intermediate-update callback, which every FMI 3.0 co-simulation FMU must accept; the
        // flags are only checked for their type.
        for (const char* flag :
             {"providesAdjointDerivatives", "providesPerElementDependencies", "providesIntermediateUpdate",
              "mightReturnEarlyFromDoStep", "canReturnEarlyAfterIntermediateUpdate", "hasEventMode",
              "providesEvaluateDiscreteStates"})
            bool_attr(n, flag, what, true);
        real_attr(n, "fixedInternalStepSize", what, true);
        u32_attr(n, "recommendedIntermediateInputSmoothness", what, true);
    } else {
        cs.can_interpolate_inputs = bool_attr(n, "canInterpolateInputs", what, true);
        cs.can_run_asynchronuously = bool_attr(n, "canRunAsynchronuously", what, true);
        cs.can_not_use_memory_management_functions =
            bool_attr(n, "canNotUseMemoryManagementFunctions", what, true);
    }
    if (cs.can_serialize_fmu_state && !cs.can_get_and_set_fmu_state)
        add("CS-001", n, std::string(serialize) + " is true but " + get_set + " is false", false);
}

void description_reader::units(xml_element n) {
    for (const xml_element u : n.children()) {
        if (u.name() != "Unit") {
            add("MD-007", u, "unexpected <" + text(u.name()) + "> in <UnitDefinitions>", true);
            continue;
        }
        auto name = required(u, "name", "<Unit>");
        if (!name)
            continue;
        if (units_.count(*name) != 0)
            add("MD-010", u, "duplicate Unit name '" + text(*name) + "'", false);
        auto& displays = units_[text(*name)];
        unit_definition def;
        def.name = text(*name);
        for (const xml_element b : u.children()) {
            const std::string what = "Unit '" + def.name + "' <" + text(b.name()) + ">";
            if (b.name() == "BaseUnit") {
                // Exponents are integers; the master reads them as numbers and refuses only what
                // is not even a real number.
                for (const char* key : {"kg", "m", "s", "A", "K", "mol", "cd", "rad"}) {
                    auto v = b.attribute(key);
                    if (!v)
                        continue;
                    const auto x = parse_real(*v);
                    if (!parse_int(*v))
                        add("MD-005", b, what + ": " + key + "='" + text(*v) + "' is not an integer", !x);
                    if (x)
                        def.base_unit[key] = *x;
                }
                for (const char* key : {"factor", "offset"})
                    if (auto x = real_attr(b, key, what, true))
                        def.base_unit[key] = *x;
            } else if (b.name() == "DisplayUnit") {
                if (auto d = required(b, "name", what, false)) {
                    if (!displays.insert(text(*d)).second)
                        add("MD-010", b,
                            "duplicate DisplayUnit '" + text(*d) + "' in Unit '" + def.name + "'", false);
                }
                real_attr(b, "factor", what, false);
                real_attr(b, "offset", what, false);
            } else {
                add("MD-007", b, "unexpected <" + text(b.name()) + "> in Unit '" + def.name + "'", false);
            }
        }
        md_.units.push_back(std::move(def));
    }
}

template <class W> void description_reader::check_unit(xml_element n, const W& who) {
    auto unit = n.attribute("unit");
    // The master refuses an undefined unit only when the file defines units at all.
    if (unit && units_.count(*unit) == 0)
        add("MD-019", n, str(who) + ": unit '" + text(*unit) + "' is not defined in <UnitDefinitions>",
            !units_.empty());
    if (auto d = n.attribute("displayUnit")) {
        if (!unit)
            return; // a displayUnit of the declared type's unit: checked there
        auto it = units_.find(*unit);
        if (it != units_.end() && it->second.count(text(*d)) == 0)
            add("MD-019", n,
                str(who) + ": displayUnit '" + text(*d) + "' is not a DisplayUnit of unit '" + text(*unit) +
                    "'",
                false);
    }
}

void description_reader::types(xml_element n) {
    for (const xml_element s : n.children()) {
        if (fmi3_ && fmi3_unsupported_type(s.name(), "Type")) {
            unsupported(s, "<" + text(s.name()) + "> type definitions are");
            continue;
        }
        if (fmi3_ ? !fmi3_type(s.name(), "Type") : s.name() != "SimpleType") {
            add("MD-007", s, "unexpected <" + text(s.name()) + "> in <TypeDefinitions>", true);
            continue;
        }
        auto name = required(s, "name", "<" + text(s.name()) + ">");
        if (!name)
            continue;
        const std::string who = "SimpleType '" + text(*name) + "'";
        if (types_.count(*name) != 0) {
            add("MD-010", s, "duplicate SimpleType name '" + text(*name) + "'", true);
            continue;
        }
        // FMI 3.0: the definition is its own type element (<Float64Type name="..." unit="..."/>).
        const xml_element e = fmi3_ ? s : s.child_count() == 1 ? *s.children().begin() : xml_element();
        if (!fmi3_ && (!e || !var_type_from_element(text(e.name())))) {
            add("MD-007", s, who + " must contain exactly one of Real, Integer, Boolean, String, Enumeration",
                true);
            continue;
        }
        type_definition t;
        t.name = text(*name);
        t.type = fmi3_ ? fmi3_type(s.name(), "Type")->first : *var_type_from_element(text(e.name()));
        if (fmi3_)
            t.number = fmi3_type(s.name(), "Type")->second;
        t.quantity = optional_text(e, "quantity");
        t.unit = optional_text(e, "unit");
        t.display_unit = optional_text(e, "displayUnit");
        check_unit(e, who);
        simple_type_facts facts;
        facts.type = t.type;
        facts.index = md_.types.size();
        facts.number = t.number;
        t.min = facts.min = bound_attr(e, t.type, "min", who, t.number);
        t.max = facts.max = bound_attr(e, t.type, "max", who, t.number);
        if (t.min && t.max && *t.min > *t.max)
            add("MD-020", e, who + ": min " + format_real(*t.min) + " > max " + format_real(*t.max), false);
        if (t.type == var_type::enumeration) {
            std::set<std::string, std::less<>> item_names;
            for (const xml_element item : e.children()) {
                if (item.name() != "Item") {
                    add("MD-007", item, "unexpected <" + text(item.name()) + "> in Enumeration " + who, true);
                    continue;
                }
                auto iname = required(item, "name", "<Item> of " + who);
                auto ivalue = required(item, "value", "<Item> of " + who);
                if (!ivalue)
                    continue;
                auto v = parse_int(*ivalue);
                if (!v) {
                    add("MD-005", item, who + ": Item value='" + text(*ivalue) + "' is not an integer", true);
                    continue;
                }
                if (iname && !item_names.insert(text(*iname)).second)
                    add("MD-022", item, who + ": duplicate Item name '" + text(*iname) + "'", true);
                if (!facts.item_values.insert(*v).second)
                    add("MD-022", item, who + ": duplicate Item value " + std::to_string(*v), false);
                t.items.push_back({text(iname.value_or("")), *v, optional_text(item, "description")});
            }
            if (t.items.empty())
                add("MD-022", e, "Enumeration " + who + " has no Item", true);
        }
        types_[t.name] = std::move(facts);
        md_.types.push_back(std::move(t));
    }
}

void description_reader::log_categories(xml_element n) {
    std::set<std::string, std::less<>> names;
    for (const xml_element c : n.children()) {
        if (c.name() != "Category") {
            add("MD-007", c, "unexpected <" + text(c.name()) + "> in <LogCategories>", false);
            continue;
        }
        if (auto name = required(c, "name", "<Category>", false); name && !names.insert(text(*name)).second)
            add("MD-010", c, "duplicate log Category '" + text(*name) + "'", false);
    }
}

void description_reader::default_experiment(xml_element n) {
    auto& e = md_.experiment;
    const std::string what = "<DefaultExperiment>";
    e.start_time = real_attr(n, "startTime", what, true);
    e.stop_time = real_attr(n, "stopTime", what, true);
    e.tolerance = real_attr(n, "tolerance", what, true);
    e.step_size = real_attr(n, "stepSize", what, true);
    if (e.start_time && e.stop_time && !(*e.start_time < *e.stop_time))
        add("MD-023", n,
            "startTime " + format_real(*e.start_time) + " is not before stopTime " +
                format_real(*e.stop_time),
            false);
    if (e.step_size && !(*e.step_size > 0 && std::isfinite(*e.step_size)))
        add("MD-023", n, "stepSize " + format_real(*e.step_size) + " is not a positive finite number",
            !(*e.step_size > 0));
    if (e.tolerance && !(*e.tolerance > 0))
        add("MD-023", n, "tolerance " + format_real(*e.tolerance) + " is not positive", false);
}

void description_reader::variables(xml_element n) {
    md_.variables.reserve(n.child_count());
    facts_.reserve(n.child_count());
    if (fmi3_)
        scan_sizing_variables(n);
    for (const xml_element c : n.children()) {
        if (fmi3_ && fmi3_unsupported_type(c.name())) {
            // A clock ticks in Event Mode only, and FMI 3.0 makes eventModeUsed mandatory for an
            // FMU with clocks: the master, which instantiates without event mode, cannot run one.
            unsupported(c, text(c.name()) +
                               (c.name() == "Clock" ? " variables (event mode) are" : " variables are"));
            continue;
        }
        if (fmi3_ ? !fmi3_type(c.name()) : c.name() != "ScalarVariable") {
            add("MD-007", c, "unexpected <" + text(c.name()) + "> in <ModelVariables>", true);
            continue;
        }
        read_variable(c);
        if (fmi3_)
            expand_array();
    }
    if (md_.variables.empty())
        add("MD-007", n, "<ModelVariables> has no variable", false);
    if (fmi3_) // FMI 3.0: one variable per value reference (aliases are <Alias> children)
        for (std::size_t i = 0; i < md_.variables.size(); ++i) {
            if (!facts_[i].vr_ok || md_.variables[i].element != 0) // an array's elements share its vr
                continue;
            const auto [it, fresh] = by_vr_.emplace(md_.variables[i].vr, i + 1);
            if (!fresh)
                add("MD-011", facts_[i].node,
                    "variable '" + md_.variables[i].name + "' has the valueReference " +
                        std::to_string(md_.variables[i].vr) + " of '" + md_.variables[it->second - 1].name +
                        "' (FMI 3.0 value references are unique)",
                    true);
        }
    derivatives();
    md_.build_index();
    // Duplicate names: among the variables of one name hash (sorted by name there, so a hostile
    // set of colliding names costs n log n too); reported in document order.
    const auto& by_name = model_description_access::by_name(md_);
    std::vector<std::size_t> duplicates, run;
    for (std::size_t begin = 0, end = 0; begin < by_name.size(); begin = end) {
        end = begin + 1;
        while (end < by_name.size() && by_name[end].first == by_name[begin].first)
            ++end;
        if (end - begin < 2)
            continue;
        run.clear();
        for (std::size_t k = begin; k < end; ++k)
            run.push_back(by_name[k].second);
        std::sort(run.begin(), run.end(), [&](std::size_t a, std::size_t b) {
            return std::tie(md_.variables[a].name, a) < std::tie(md_.variables[b].name, b);
        });
        for (std::size_t k = 1; k < run.size(); ++k)
            if (!md_.variables[run[k]].name.empty() &&
                md_.variables[run[k]].name == md_.variables[run[k - 1]].name)
                duplicates.push_back(run[k]);
    }
    std::sort(duplicates.begin(), duplicates.end());
    for (std::size_t i : duplicates)
        add("MD-009", facts_[i].node, "duplicate variable name '" + md_.variables[i].name + "'", true);
    if (!fmi3_)
        aliases();
}

void description_reader::read_variable(xml_element n) {
    md_.variables.emplace_back();
    facts_.emplace_back();
    scalar_variable& v = md_.variables.back();
    variable_facts& f = facts_.back();
    const std::size_t index = md_.variables.size();
    v.alias_of = index;
    v.line = n.line();
    f.node = n;
    auto number = [index] { // appended: GCC 12 warns falsely on "literal" + std::string&& at -O3
        std::string out(1, '#');
        out += std::to_string(index);
        return out;
    };
    if (auto name = required(n, "name", [&] { return "ScalarVariable " + number(); })) {
        v.name = text(*name);
        if (name->empty())
            add("MD-004", n, "ScalarVariable " + number() + " has an empty name", true);
    }
    auto who = [&] {
        return "variable '" + (v.name.empty() ? number() : v.name) + "'";
    };
    if (required(n, "valueReference", who))
        if (auto vr = u32_attr(n, "valueReference", who, true)) {
            v.vr = *vr;
            f.vr_ok = true;
        }
    v.description = optional_text(n, "description");

    bool enums_ok = true;
    array_ = pending_array{};
    if (auto c = n.attribute("causality"); fmi3_ && c == "structuralParameter") {
        // A parameter that may size arrays (<Dimension valueReference>): read as one, flagged.
        v.causality_ = causality::parameter;
        v.structural = true;
    } else if (c) {
        if (auto parsed = causality_from_string(text(*c))) {
            v.causality_ = *parsed;
        } else {
            add("MD-005", n, who() + ": unknown causality '" + text(*c) + "'", true);
            enums_ok = false;
        }
    }
    // FMI 3.0: the element is the type; its children are <Start> (String, Binary), <Dimension>, <Alias>.
    std::optional<std::string_view> start_text;
    if (fmi3_) {
        f.type_node = n;
        if (n.attribute("clocks"))
            unsupported(n, who() + ": clocked variables (event mode) are");
        for (const xml_element c : n.children()) {
            if (c.name() == "Annotations")
                continue;
            if (c.name() == "Dimension") {
                if (auto size = dimension(c, who))
                    array_.dimensions.push_back(*size);
                else
                    array_.dimensions.push_back(1); // after a fatal finding: read on as if 1
            } else if (c.name() == "Alias")
                unsupported(c, who() + ": <Alias> elements are");
            else if (c.name() == "Start" && (n.name() == "String" || n.name() == "Binary")) {
                array_.starts.push_back(c.attribute("value").value_or(""));
                if (!start_text)
                    start_text = array_.starts.back();
            } else
                add("MD-007", c, who() + ": unexpected element <" + text(c.name()) + ">", true);
        }
    }
    for (const xml_element c : n.children()) {
        if (fmi3_) // read above
            break;
        if (c.name() == "Annotations")
            continue;
        if (!var_type_from_element(text(c.name()))) {
            add("MD-007", c, who() + ": unexpected element <" + text(c.name()) + ">", true);
            continue;
        }
        if (f.type_node) {
            add("MD-007", c, who() + ": more than one type element", true);
            continue;
        }
        f.type_node = c;
    }
    if (!f.type_node) {
        add("MD-007", n, who() + ": no type element (Real, Integer, Boolean, String, Enumeration)", true);
        return;
    }
    const xml_element t = f.type_node;
    const var_type type = fmi3_ ? fmi3_type(t.name())->first : *var_type_from_element(text(t.name()));
    const number_type num = fmi3_ ? fmi3_type(t.name())->second : number_type::native;
    v.number = num;
    if (!fmi3_ || (type != var_type::string && type != var_type::binary))
        start_text = t.attribute("start");
    v.type = type;
    f.type_ok = true;
    if (!array_.dimensions.empty()) {
        // An array's start values are read per element by expand_array.
        if (v.causality_ == causality::independent)
            add("MD-005", n, who() + ": the independent variable cannot be an array", true);
        if (v.structural)
            add("MD-005", n, who() + ": a structural parameter cannot be an array", true);
        array_.has_start = start_text.has_value();
        if (array_.has_start && type != var_type::string && type != var_type::binary) {
            array_.starts.clear();
            for_each_token(*start_text, [&](std::string_view tok) {
                array_.starts.push_back(tok);
                return true;
            });
        }
        f.has_start = array_.has_start;
        start_text.reset();
    }

    if (auto s = n.attribute("variability")) {
        if (auto parsed = variability_from_string(text(*s))) {
            v.variability_ = *parsed;
        } else {
            add("MD-005", n, who() + ": unknown variability '" + text(*s) + "'", true);
            enums_ok = false;
        }
    } else {
        // FMI 2.0's default is continuous, which only a Real can be: a missing variability of
        // another type is read as discrete.
        v.variability_ = type == var_type::real ? variability::continuous : variability::discrete;
    }
    std::optional<initial_kind> explicit_initial;
    if (auto i = n.attribute("initial")) {
        explicit_initial = initial_from_string(text(*i));
        if (!explicit_initial) {
            add("MD-005", n, who() + ": unknown initial '" + text(*i) + "'", true);
            enums_ok = false;
        }
    }

    // Declared type: it must exist and have the same base type; unit and bounds are inherited.
    const simple_type_facts* declared = nullptr;
    if (auto dt = t.attribute("declaredType")) {
        v.declared_type = text(*dt);
        auto it = types_.find(*dt);
        if (it == types_.end())
            add("MD-018", t, who() + ": declaredType '" + v.declared_type + "' is not in <TypeDefinitions>",
                true);
        else if (it->second.type != type || it->second.number != num)
            add("MD-018", t,
                who() + ": declaredType '" + v.declared_type + "' is " +
                    (fmi3_ ? fmi3_type_name(it->second.type, it->second.number)
                           : to_string(it->second.type)) +
                    ", the variable is " + (fmi3_ ? fmi3_type_name(type, num) : to_string(type)),
                true);
        else
            declared = &it->second;
    } else if (type == var_type::enumeration) {
        add("MD-018", t, who() + ": an Enumeration variable needs a declaredType", true);
    }
    if (declared != nullptr) {
        v.unit = md_.types[declared->index].unit;
        v.min = declared->min;
        v.max = declared->max;
    }
    if (type == var_type::real)
        check_unit(t, who);
    else if (t.attribute("unit") || t.attribute("displayUnit"))
        add("MD-005", t, who() + ": unit and displayUnit are attributes of Real only", false);
    if (auto u = t.attribute("unit"))
        v.unit = text(*u);

    // Bounds and start.
    const std::optional<double> min = bound_attr(t, type, "min", who, num);
    const std::optional<double> max = bound_attr(t, type, "max", who, num);
    if (min && max && *min > *max)
        add("MD-020", t, who() + ": min " + format_real(*min) + " > max " + format_real(*max), false);
    if (min)
        v.min = min;
    if (max)
        v.max = max;
    if (auto s = start_text) {
        f.has_start = true;
        if (num != number_type::native) { // FMI 3.0 Float32, Int8..UInt64: in range, exactly
            if (auto x = number_attr(t, type, num, "start", who)) {
                v.start = *x;
                f.start_number = number_as_double(*x);
            }
        } else
            switch (type) {
            case var_type::real:
                if (auto x = real_attr(t, "start", who, true)) {
                    v.start = *x;
                    f.start_number = *x;
                }
                break;
            case var_type::integer:
            case var_type::enumeration:
                if (auto x = int_attr(t, "start", who, true)) {
                    v.start = *x;
                    f.start_number = *x;
                }
                break;
            case var_type::boolean:
                if (auto b = parse_bool(*s))
                    v.start = *b;
                else
                    add("MD-005", t, who() + ": start='" + text(*s) + "' is not a boolean", true);
                break;
            case var_type::string:
                v.start = text(*s);
                break;
            case var_type::binary: // FMI 3.0: <Start value="..."/>, hexadecimal
                if (auto b = parse_hex(*s))
                    v.start = std::move(*b);
                else
                    add("MD-005", t, who() + ": start='" + text(*s) + "' is not hexadecimal bytes", true);
                break;
            }
        if (f.start_number && ((v.min && *f.start_number < *v.min) || (v.max && *f.start_number > *v.max)))
            add("MD-021", t,
                who() + ": start " + format_real(*f.start_number) + " is outside [" +
                    (v.min ? format_real(*v.min) : "-inf") + ", " + (v.max ? format_real(*v.max) : "inf") +
                    "]",
                false);
        if (type == var_type::enumeration && f.start_number && declared != nullptr &&
            declared->item_values.count(static_cast<long long>(*f.start_number)) == 0)
            add("MD-022", t,
                who() + ": start " + format_real(*f.start_number) + " is not an item of '" + v.declared_type +
                    "'",
                false);
    }
    if (type == var_type::real)
        bool_attr(t, "reinit", who, false);

    if (!enums_ok)
        return;

    // Causality x variability (FMI 2.0 §2.2.7, the five illegal kinds of cells).
    const causality c = v.causality_;
    const variability var = v.variability_;
    auto combo = [&] {
        return who() + ": causality '" + to_string(c) + "' with variability '" + to_string(var) + "'";
    };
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
        add("MD-014", n, combo() + " is not allowed (" + why + ")", true);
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
    v.initial = explicit_initial.value_or(def);
    if (explicit_initial && allowed.count(*explicit_initial) == 0) {
        // Fatal where the master always refused: an initial for an input or the independent
        // variable, a parameter not exact, and an exact/approx initial without a start value.
        const bool fatal = c == causality::input || c == causality::independent ||
                           (c == causality::parameter && *explicit_initial != initial_kind::exact) ||
                           (!f.has_start && *explicit_initial != initial_kind::calculated);
        add("MD-015", n,
            combo() + ": initial='" + to_string(*explicit_initial) + "' is not allowed" +
                (allowed.empty() ? " (no initial attribute for this causality)" : ""),
            fatal);
        return;
    }
    f.initial = v.initial;
    const bool needs_start = v.initial == initial_kind::exact || v.initial == initial_kind::approx ||
                             c == causality::input || var == variability::constant;
    if (needs_start && !f.has_start)
        add("MD-016", t,
            who() + ": a start value is required (causality '" + to_string(c) + "', initial '" +
                to_string(v.initial) + "')",
            true);
    if (f.has_start && (v.initial == initial_kind::calculated || c == causality::independent))
        add("MD-017", t,
            who() + ": a start value is not allowed (" +
                (c == causality::independent ? std::string("independent variable")
                                             : std::string("initial 'calculated'")) +
                ")",
            false);
}

void description_reader::scan_sizing_variables(xml_element n) {
    for (const xml_element c : n.children()) {
        const auto vr = c.attribute("valueReference");
        const auto parsed = vr ? parse_u32(*vr) : std::nullopt;
        if (!parsed || !fmi3_type(c.name()))
            continue; // findings of read_variable
        sizing_variable s;
        s.name = text(c.attribute("name").value_or(""));
        s.element = c.name();
        s.structural = c.attribute("causality") == "structuralParameter";
        s.start = c.attribute("start");
        sizing_.emplace(*parsed, std::move(s)); // a second one with the vr: MD-011 later
    }
}

/// One <Dimension>: `start` (a fixed size) or `valueReference` (the start value of a UInt64
/// structural parameter, FMI 3.0's only variables that may size an array); nullopt after a fatal
/// finding.
template <class W> std::optional<std::uint64_t> description_reader::dimension(xml_element d, const W& who) {
    const auto start = d.attribute("start");
    const auto vr = d.attribute("valueReference");
    if (start.has_value() == vr.has_value()) {
        add("MD-005", d, str(who) + ": a <Dimension> needs either start or valueReference", true);
        return std::nullopt;
    }
    std::string why;
    std::optional<value> size;
    if (start) {
        size = parse_integer(*start, number_type::uint64, why);
        if (!size) {
            add("MD-005", d, str(who) + ": <Dimension start='" + text(*start) + "'> " + why, true);
            return std::nullopt;
        }
    } else {
        const auto ref = parse_u32(*vr);
        const auto it = ref ? sizing_.find(*ref) : sizing_.end();
        const std::string dim = "<Dimension valueReference='" + text(*vr) + "'>";
        if (it == sizing_.end()) {
            add("MD-005", d, str(who) + ": " + dim + " is no variable's value reference", true);
            return std::nullopt;
        }
        const sizing_variable& p = it->second;
        if (!p.structural || p.element != "UInt64") {
            add("MD-005", d,
                str(who) + ": " + dim + " names '" + p.name + "', a " + text(p.element) +
                    (p.structural ? " structural parameter"
                                  : " variable that is not a structural parameter") +
                    "; a dimension is the value of a UInt64 structural parameter",
                true);
            return std::nullopt;
        }
        if (!p.start) {
            add("MD-005", d, str(who) + ": " + dim + " names '" + p.name + "', which has no start value",
                true);
            return std::nullopt;
        }
        size = parse_integer(*p.start, number_type::uint64, why);
        if (!size)
            return std::nullopt; // the parameter's own finding
    }
    const std::uint64_t n = std::get<std::uint64_t>(*size);
    if (n == 0) {
        unsupported(d, str(who) + ": arrays without elements (a dimension of size 0) are");
        return std::nullopt;
    }
    return n;
}

void description_reader::expand_array() {
    if (array_.dimensions.empty() || md_.variables.empty())
        return;
    const std::size_t first = md_.variables.size() - 1;
    const xml_element at = facts_[first].type_node ? facts_[first].type_node : facts_[first].node;
    const std::string who = "variable '" + md_.variables[first].name + "'";
    // The element count, bounded (an entry per element, from a few bytes of XML).
    std::uint64_t total = 1;
    for (const std::uint64_t d : array_.dimensions) {
        if (total > limits_.max_array_elements / d) {
            total = limits_.max_array_elements + std::uint64_t{1};
            break;
        }
        total *= d;
    }
    if (total >
        limits_.max_array_elements - std::min<std::uint64_t>(array_elements_, limits_.max_array_elements)) {
        add("MD-001", at,
            who + ": more than " + std::to_string(limits_.max_array_elements) +
                " array elements in all (the reader's limit)",
            true);
        return;
    }
    array_elements_ += total;
    scalar_variable& v = md_.variables[first];
    // Start values: one per element (row-major), or one for all.
    std::vector<value> starts;
    if (array_.has_start && facts_[first].type_ok) {
        if (array_.starts.size() != 1 && array_.starts.size() != total) {
            add("MD-005", at,
                who + ": " + std::to_string(array_.starts.size()) + " start values for " +
                    std::to_string(total) +
                    " array elements (give one per element, row-major, or one for all)",
                true);
            return;
        }
        for (const std::string_view tok : array_.starts) {
            std::string why;
            std::optional<value> x;
            if (v.number != number_type::native)
                x = v.type == var_type::real ? parse_float32(tok, why) : parse_integer(tok, v.number, why);
            else
                switch (v.type) {
                case var_type::real:
                    if (auto r = parse_real(tok))
                        x = *r;
                    why = "is not a real number";
                    break;
                case var_type::integer:
                case var_type::enumeration:
                    if (auto i = parse_int(tok))
                        x = *i;
                    why = "is not an integer";
                    break;
                case var_type::boolean:
                    if (auto b = parse_bool(tok))
                        x = *b;
                    why = "is not a boolean";
                    break;
                case var_type::string:
                    x = text(tok);
                    break;
                case var_type::binary:
                    if (auto b = parse_hex(tok))
                        x = std::move(*b);
                    why = "is not hexadecimal bytes";
                    break;
                }
            if (!x) {
                add("MD-005", at,
                    who + ": start value " + std::to_string(starts.size() + 1) + " '" + text(tok) + "' " +
                        why,
                    true);
                return;
            }
            starts.push_back(std::move(*x));
        }
    }
    v.dimensions = array_.dimensions;
    const scalar_variable model = v;
    const variable_facts facts = facts_[first];
    md_.variables.pop_back();
    facts_.pop_back();
    std::vector<std::uint64_t> index(model.dimensions.size());
    for (std::uint64_t k = 0; k < total; ++k) {
        // Row-major: the last index runs fastest; names are 1-based as in Modelica and in the
        // scalar names (A_k[1,2]) of FMI 2.0 FMUs.
        std::uint64_t rest = k;
        for (std::size_t d = model.dimensions.size(); d-- > 0;) {
            index[d] = rest % model.dimensions[d];
            rest /= model.dimensions[d];
        }
        scalar_variable& e = md_.variables.emplace_back(model);
        e.name.push_back('[');
        for (std::size_t d = 0; d < index.size(); ++d) {
            if (d > 0)
                e.name.push_back(',');
            e.name.append(std::to_string(index[d] + 1));
        }
        e.name.push_back(']');
        e.element = k;
        e.alias_of = md_.variables.size();
        variable_facts& f = facts_.emplace_back(facts);
        if (!starts.empty()) {
            e.start = starts[starts.size() == 1 ? 0 : k];
            if (e.type == var_type::real || e.type == var_type::integer)
                f.start_number = number_as_double(*e.start);
        }
    }
}

// derivative="i": a Real variable's index (needs the whole list).
void description_reader::derivatives() {
    const std::size_t count = md_.variables.size();
    for (std::size_t i = 0; i < count; ++i) {
        auto& v = md_.variables[i];
        const auto& f = facts_[i];
        if (!f.type_ok || v.type != var_type::real)
            continue;
        auto attr = f.type_node.attribute("derivative");
        if (!attr)
            continue;
        auto d = parse_u32(*attr);
        if (d && fmi3_) { // FMI 3.0: the value reference of the state
            const auto it = by_vr_.find(*d);
            d = it != by_vr_.end() ? static_cast<std::uint32_t>(it->second) : 0;
            // An array of derivatives: element k is the derivative of the state's element k.
            if (*d != 0 && v.element < md_.variables[*d - 1].array_size())
                *d += static_cast<std::uint32_t>(v.element);
        }
        if (!d) {
            add("MD-005", f.type_node,
                "variable '" + v.name + "': derivative='" + text(*attr) + "' is not an index", false);
            continue;
        }
        if (*d < 1 || *d > count || !facts_[*d - 1].type_ok || md_.variables[*d - 1].type != var_type::real) {
            add("MD-024", f.type_node,
                "variable '" + v.name + "': derivative=\"" + text(*attr) +
                    "\" is not the index of a Real variable (1.." + std::to_string(count) + ")",
                false);
            continue;
        }
        v.derivative_of = *d;
    }
}

void description_reader::aliases() {
    // Alias sets: same value reference and the same fmi2 value class. Sorted by (class, vr,
    // index) in build_index(), each set is a run whose first member is the first in document
    // order. Variables whose value reference or type could not be read are in no set.
    const auto& order = model_description_access::by_reference(md_);
    auto set_of = [&](std::size_t i) {
        return std::pair(value_class(md_.variables[i].type), md_.variables[i].vr);
    };
    std::vector<std::size_t> members;
    for (std::size_t begin = 0, end = 0; begin < order.size(); begin = end) {
        end = begin + 1;
        while (end < order.size() && set_of(order[end]) == set_of(order[begin]))
            ++end;
        if (end - begin < 2)
            continue;
        members.clear();
        for (std::size_t k = begin; k < end; ++k)
            if (facts_[order[k]].vr_ok && facts_[order[k]].type_ok)
                members.push_back(order[k] + 1);
        if (members.size() < 2)
            continue;
        const std::size_t i = members.front() - 1;
        for (std::size_t m : members)
            md_.variables[m - 1].alias_of = i + 1;
        const auto& first = md_.variables[i];
        const std::string vr = std::to_string(first.vr);
        auto type_name = [](const scalar_variable& v) {
            return std::string(to_string(v.type)) + (v.declared_type.empty() ? "" : " " + v.declared_type);
        };
        bool types_ok = true;
        for (std::size_t k = 1; k < members.size(); ++k) {
            const auto& v = md_.variables[members[k] - 1];
            const bool other_base = v.type != first.type;
            if (other_base || (v.type == var_type::enumeration && v.declared_type != first.declared_type)) {
                add("MD-011", facts_[members[k] - 1].node,
                    "variable '" + v.name + "' (" + type_name(v) + ") shares valueReference " + vr +
                        " with '" + first.name + "' (" + type_name(first) + ")",
                    other_base);
                types_ok = false;
            }
        }
        if (!types_ok)
            continue;
        std::size_t constants = 0;
        std::vector<std::string> with_start;
        for (std::size_t m : members) {
            const auto& v = md_.variables[m - 1];
            if (v.variability_ == variability::constant)
                ++constants;
            else if (facts_[m - 1].has_start)
                with_start.push_back(v.name);
        }
        const xml_element last = facts_[members.back() - 1].node;
        if (constants != 0 && constants != members.size())
            add("MD-013", last,
                "the alias set of valueReference " + vr + " (" + to_string(first.type) +
                    ") mixes constant and non-constant variables",
                true);
        if (with_start.size() > 1) {
            std::string list;
            for (std::size_t k = 0; k < with_start.size() && k < 10; ++k)
                list += (list.empty() ? "'" : ", '") + with_start[k] + "'";
            if (with_start.size() > 10)
                list += ", ...";
            add("MD-012", last,
                "the alias set of valueReference " + vr + " has " + std::to_string(with_start.size()) +
                    " non-constant variables with a start value: " + list,
                false);
        }
    }
}

template <class W>
std::size_t description_reader::index_of_vr(xml_element at, std::string_view vr_text, const W& who) {
    const auto vr = parse_u32(vr_text);
    if (!vr) {
        add("MD-005", at, str(who) + ": '" + text(vr_text) + "' is not a value reference", true);
        return 0;
    }
    const auto it = by_vr_.find(*vr);
    if (it == by_vr_.end()) {
        add("MS-003", at, str(who) + ": valueReference " + text(vr_text) + " is not a variable's", true);
        return 0;
    }
    return it->second;
}

/// The entries of one <ModelStructure> list: FMI 2.0 <Unknown index=.. dependencies=(indices)>,
/// FMI 3.0 <Output valueReference=.. dependencies=(value references)> etc.; both as 1-based indices.
std::vector<unknown> description_reader::unknowns(const std::vector<xml_element>& items,
                                                  const std::string& list_name,
                                                  const std::vector<char>& knowns, bool initial) {
    std::vector<unknown> out;
    const std::size_t count = md_.variables.size();
    std::vector<char> seen(count + 1, 0);
    std::size_t previous = 0;
    const std::string where = "<" + list_name + ">";
    for (const xml_element u : items) {
        if (!fmi3_ && u.name() != "Unknown") {
            add("MD-007", u, "unexpected <" + text(u.name()) + "> in " + where, true);
            continue;
        }
        std::size_t index = 0;
        if (fmi3_) {
            auto vr_text = required(u, "valueReference", where);
            if (!vr_text || (index = index_of_vr(u, *vr_text, where)) == 0)
                continue;
        } else {
            auto index_text = required(u, "index", "<Unknown> in " + where);
            if (!index_text)
                continue;
            auto idx = parse_u32(*index_text);
            if (!idx) {
                add("MD-005", u, where + " index='" + text(*index_text) + "' is not an unsigned integer",
                    true);
                continue;
            }
            if (*idx < 1 || *idx > count) {
                add("MS-003", u,
                    where + " index " + text(*index_text) + " is outside 1.." + std::to_string(count) +
                        " (ScalarVariable indices are 1-based)",
                    true);
                continue;
            }
            index = *idx;
        }
        auto who = [&] {
            return where + " '" + md_.variables[index - 1].name + "' (index " + std::to_string(index) + ")";
        };
        if (index <= previous)
            add("MS-008", u,
                who() + (seen[index] != 0 ? " is listed twice" : " is out of ascending index order"), false);
        // FMI 3.0 arrays: the entry stands for each element (the entries index .. last).
        const std::size_t last = index + static_cast<std::size_t>(md_.variables[index - 1].array_size()) - 1;
        previous = std::max(previous, last);
        seen[index] = 1;
        unknown item;
        item.index = index;
        std::size_t n_deps = 0;
        auto deps = u.attribute("dependencies");
        if (deps && !over_dependency_limit_) {
            std::vector<std::size_t> listed;
            for_each_token(*deps, [&](std::string_view tok) {
                ++n_deps;
                if (count_dependencies(u, 1))
                    return false;
                std::optional<std::uint32_t> d;
                if (fmi3_) { // FMI 3.0: dependencies are value references
                    if (const std::size_t i = index_of_vr(u, tok, [&] { return who() + ": dependency"; }))
                        d = static_cast<std::uint32_t>(i);
                    else
                        return true;
                } else {
                    d = parse_u32(tok);
                }
                if (!d) {
                    add("MD-005", u, who() + ": dependency '" + text(tok) + "' is not an unsigned integer",
                        true);
                    return true;
                }
                if (*d < 1 || *d > count) {
                    add("MS-003", u,
                        who() + ": dependency '" + text(tok) + "' is outside 1.." + std::to_string(count),
                        true);
                    return true;
                }
                listed.push_back(*d);
                const std::uint64_t elements = md_.variables[*d - 1].array_size();
                if (count_dependencies(u, elements - 1))
                    return false;
                for (std::uint64_t k = 1; k < elements; ++k) // an array: each of its elements
                    listed.push_back(*d + k);
                if (knowns[*d] != 0)
                    return true;
                const std::string dep = "dependency " + text(tok) + " ('" + md_.variables[*d - 1].name + "')";
                if (!initial && parameter_like(*d))
                    add("MS-010", u,
                        who() + ": " + dep + " is a parameter or constant, not a known of " + where +
                            " (FMI 2.0 §2.2.8: inputs, continuous states, the independent variable); "
                            "accepted, as "
                            "the reference tools do",
                        false);
                else
                    add("MS-004", u,
                        who() + ": " + dep + " is not a known (" +
                            (initial ? "an input, the independent variable or initial='exact'"
                                     : "an input, a continuous state or the independent variable") +
                            ")",
                        false);
                return true;
            });
            item.dependencies = std::move(listed);
        }
        if (auto kinds = u.attribute("dependenciesKind")) {
            static const std::set<std::string_view> valid = {"dependent", "constant", "fixed", "tunable",
                                                             "discrete"};
            std::size_t n_kinds = 0;
            for_each_token(*kinds, [&](std::string_view tok) {
                ++n_kinds;
                if (valid.count(tok) == 0)
                    add("MS-005", u, who() + ": dependenciesKind '" + text(tok) + "' is not a valid kind",
                        false);
                return true;
            });
            if (!deps)
                add("MS-005", u, who() + ": dependenciesKind without dependencies", false);
            else if (n_kinds != n_deps && !over_dependency_limit_)
                add("MS-005", u,
                    who() + ": " + std::to_string(n_kinds) + " dependenciesKind for " +
                        std::to_string(n_deps) + " dependencies",
                    false);
        }
        const std::size_t at = out.size();
        out.push_back(std::move(item));
        for (std::size_t e = index + 1; e <= last; ++e) { // the other elements of an array
            if (over_dependency_limit_ ||
                (out[at].dependencies && count_dependencies(u, out[at].dependencies->size())))
                break;
            unknown element = out[at];
            element.index = e;
            out.push_back(std::move(element));
        }
    }
    return out;
}

void description_reader::structure(xml_element n) {
    // FMI 2.0: the lists <Outputs>, <Derivatives>, <InitialUnknowns> of <Unknown>s; FMI 3.0: the
    // entries <Output>, <ContinuousStateDerivative>, <InitialUnknown> directly in <ModelStructure>.
    // `outputs` etc. are the FMI 2.0 list (FMI 3.0: the first entry), where findings point.
    xml_element outputs, derivatives, initial;
    std::vector<xml_element> output_items, derivative_items, initial_items;
    for (const xml_element c : n.children()) {
        if (fmi3_) {
            auto* items = c.name() == "Output"                      ? &output_items
                          : c.name() == "ContinuousStateDerivative" ? &derivative_items
                          : c.name() == "InitialUnknown"            ? &initial_items
                                                                    : nullptr;
            if (items != nullptr)
                items->push_back(c);
            else if (c.name() == "ClockedState")
                unsupported(c, "clocked states (<ClockedState>) are");
            else if (c.name() != "EventIndicator") // Model Exchange only: not used in co-simulation
                add("MD-007", c, "unexpected <" + text(c.name()) + "> in <ModelStructure>", true);
            continue;
        }
        xml_element* slot = c.name() == "Outputs"           ? &outputs
                            : c.name() == "Derivatives"     ? &derivatives
                            : c.name() == "InitialUnknowns" ? &initial
                                                            : nullptr;
        if (slot == nullptr) {
            add("MD-007", c, "unexpected <" + text(c.name()) + "> in <ModelStructure>", true);
            continue;
        }
        if (*slot) {
            add("MD-007", c, "<" + text(c.name()) + "> appears more than once (the first is read)", false);
            continue;
        }
        *slot = c;
        auto& items = slot == &outputs       ? output_items
                      : slot == &derivatives ? derivative_items
                                             : initial_items;
        for (const xml_element u : c.children()) // elements other than <Unknown>: findings of unknowns()
            items.push_back(u);
    }
    if (fmi3_) {
        outputs = output_items.empty() ? xml_element() : output_items.front();
        derivatives = derivative_items.empty() ? xml_element() : derivative_items.front();
        initial = initial_items.empty() ? xml_element() : initial_items.front();
    }
    const char* outputs_name = fmi3_ ? "Output" : "Outputs";
    const char* derivatives_name = fmi3_ ? "ContinuousStateDerivative" : "Derivatives";
    const char* initial_name = fmi3_ ? "InitialUnknown" : "InitialUnknowns";
    const std::size_t count = md_.variables.size();
    // Continuous states: the variables some derivative attribute points at.
    std::vector<char> state(count + 1, 0);
    for (const auto& v : md_.variables)
        if (v.derivative_of)
            state[*v.derivative_of] = 1;
    std::vector<char> knowns = state;
    std::vector<char> initial_knowns(count + 1, 0);
    for (std::size_t i = 0; i < count; ++i) {
        const auto& v = md_.variables[i];
        if (v.causality_ == causality::input || v.causality_ == causality::independent) {
            knowns[i + 1] = 1;
            initial_knowns[i + 1] = 1;
        }
        if (facts_[i].initial == initial_kind::exact)
            initial_knowns[i + 1] = 1;
    }
    std::vector<char> listed_output(count + 1, 0);
    if (outputs) {
        md_.outputs = unknowns(output_items, outputs_name, knowns, false);
        for (const auto& u : md_.outputs) {
            listed_output[u.index] = 1;
            if (md_.variables[u.index - 1].causality_ != causality::output)
                add("MS-002", outputs,
                    "<Outputs> lists '" + md_.variables[u.index - 1].name + "' (index " +
                        std::to_string(u.index) + "), whose causality is not output",
                    true);
        }
    }
    for (std::size_t i = 0; i < count; ++i)
        if (md_.variables[i].causality_ == causality::output && listed_output[i + 1] == 0)
            add("MS-001", outputs ? outputs : n,
                "output '" + md_.variables[i].name + "' (index " + std::to_string(i + 1) +
                    ") is not listed in <Outputs>",
                false);
    std::vector<char> listed_derivative(count + 1, 0);
    if (derivatives) {
        md_.derivatives = unknowns(derivative_items, derivatives_name, knowns, false);
        for (const auto& u : md_.derivatives) {
            listed_derivative[u.index] = 1;
            if (md_.variables[u.index - 1].type != var_type::real ||
                !md_.variables[u.index - 1].derivative_of)
                add("MS-006", derivatives,
                    "<Derivatives> lists '" + md_.variables[u.index - 1].name + "' (index " +
                        std::to_string(u.index) + "), which is not a Real with a derivative attribute",
                    false);
        }
    }
    // Required initial unknowns.
    std::vector<std::size_t> required_list;
    std::vector<char> required_set(count + 1, 0);
    for (std::size_t i = 0; i < count; ++i) {
        const auto& v = md_.variables[i];
        if (!facts_[i].type_ok)
            continue;
        const auto init = facts_[i].initial;
        const bool unknown_initial = init == initial_kind::approx || init == initial_kind::calculated;
        const bool state_or_derivative = state[i + 1] != 0 || listed_derivative[i + 1] != 0;
        if ((v.causality_ == causality::output && unknown_initial) ||
            v.causality_ == causality::calculated_parameter || (state_or_derivative && unknown_initial)) {
            required_list.push_back(i + 1);
            required_set[i + 1] = 1;
        }
    }
    if (!initial) {
        if (!required_list.empty()) {
            std::string list;
            for (std::size_t k = 0; k < required_list.size() && k < 10; ++k)
                list += (list.empty() ? "'" : ", '") + md_.variables[required_list[k] - 1].name + "'";
            if (required_list.size() > 10)
                list += ", ...";
            add("MS-009", n, "no <InitialUnknowns>, although " + list + " must be listed there", false);
        }
        return;
    }
    md_.initial_unknowns = unknowns(initial_items, initial_name, initial_knowns, true);
    std::vector<char> listed(count + 1, 0);
    for (const auto& u : md_.initial_unknowns)
        listed[u.index] = 1;
    for (std::size_t idx : required_list)
        if (listed[idx] == 0)
            add("MS-007", initial,
                "'" + md_.variables[idx - 1].name + "' (index " + std::to_string(idx) + ", causality '" +
                    to_string(md_.variables[idx - 1].causality_) + "') is missing from <InitialUnknowns>",
                false);
    for (std::size_t idx = 1; idx <= count; ++idx)
        // A variable whose initial is unknown (already an MD finding) is not judged again.
        if (listed[idx] != 0 && required_set[idx] == 0 &&
            (facts_[idx - 1].initial || md_.variables[idx - 1].causality_ == causality::calculated_parameter))
            add("MS-007", initial,
                "<InitialUnknowns> lists '" + md_.variables[idx - 1].name + "' (index " +
                    std::to_string(idx) + "), which is not an initial unknown",
                false);
}

// --- XSD (libxml2 xmlSchema, on libxml2's own tree of the same text) ---

struct schema_context {
    diagnostics_sink* sink = nullptr;
    bool any = false;
};

void report_schema(schema_context& s, long line, std::string message) {
    diagnostic d;
    d.violated = &rule_by_id("XS-001");
    d.line = line;
    d.message = std::move(message);
    s.sink->report(d);
    s.any = true;
}

void on_schema_error(void* ctx, xmlErrorPtr e) {
    auto* s = static_cast<schema_context*>(ctx);
    if (s == nullptr || e == nullptr)
        return;
    std::string msg = e->message != nullptr ? e->message : "schema violation";
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' '))
        msg.pop_back();
    // libxml2 calls back from C: a sink that throws must not unwind through it.
    try {
        report_schema(*s, e->line, msg);
    } catch (...) {
    }
}

void on_schema_parse_error(void* ctx, xmlErrorPtr e) {
    auto* text_out = static_cast<std::string*>(ctx);
    if (text_out != nullptr && e != nullptr && e->message != nullptr && text_out->empty())
        *text_out = e->message;
}

void validate_schema(std::string_view xml, const std::string& display, const std::filesystem::path& xsd,
                     diagnostics_sink& sink) {
    std::unique_ptr<xmlSchemaParserCtxt, decltype(&xmlSchemaFreeParserCtxt)> pctxt(
        xmlSchemaNewParserCtxt(xsd.c_str()), &xmlSchemaFreeParserCtxt);
    if (!pctxt)
        throw error(errc::usage, "--schema: cannot read " + xsd.string());
    std::string parse_error;
    xmlSchemaSetParserStructuredErrors(pctxt.get(), &on_schema_parse_error, &parse_error);
    std::unique_ptr<xmlSchema, decltype(&xmlSchemaFree)> schema(xmlSchemaParse(pctxt.get()), &xmlSchemaFree);
    if (!schema)
        throw error(errc::usage, "--schema: " + xsd.string() + " is not a usable XML schema: " + parse_error);
    std::unique_ptr<xmlSchemaValidCtxt, decltype(&xmlSchemaFreeValidCtxt)> vctxt(
        xmlSchemaNewValidCtxt(schema.get()), &xmlSchemaFreeValidCtxt);
    if (!vctxt)
        throw error(errc::io_error, "out of memory creating the schema validator");
    const detail::xml_document doc(xml, display, errc::bad_model_description, display, true);
    schema_context ctx{&sink};
    xmlSchemaSetValidStructuredErrors(vctxt.get(), &on_schema_error, &ctx);
    const int rc = xmlSchemaValidateDoc(vctxt.get(), doc.root()->doc);
    if (rc != 0 && !ctx.any)
        report_schema(ctx, 0, "does not validate against " + xsd.string());
}

void report_unreadable(diagnostics_sink& sink, long line, std::string message) {
    diagnostic d;
    d.violated = &rule_by_id("MD-001");
    d.line = line;
    d.message = std::move(message);
    d.fatal = true;
    sink.report(d);
}

} // namespace

namespace {

/// Parses `xml` into the tree, validates it against the schema if asked, and walks the tree.
/// `owned`, when given, holds the text and is released once the tree is built (the walk does
/// not need it), so the text and the description do not both stay in memory.
model_description read_text(std::string_view xml, std::string* owned, const std::string& display,
                            diagnostics_sink& sink, const reader_options& options) {
    model_description md;
    md.display_name = display;
    if (xml.size() > options.limits.max_bytes) {
        report_unreadable(sink, 0,
                          std::to_string(xml.size()) + " bytes is too large (the reader's limit is " +
                              std::to_string(options.limits.max_bytes) + ")");
        return md;
    }
    std::unique_ptr<detail::xml_tree> tree;
    try {
        tree = std::make_unique<detail::xml_tree>(
            xml, true, detail::xml_tree_limits{options.limits.max_elements, options.limits.max_attributes});
    } catch (const detail::xml_parse_error& e) {
        report_unreadable(sink, e.line, e.message);
        return md;
    }
    if (options.schema)
        validate_schema(xml, display, *options.schema, sink);
    if (owned != nullptr)
        std::string().swap(*owned);
    description_reader(*tree, md, sink, options).run();
    return md;
}

} // namespace

model_description read_model_description_text(std::string_view xml, const std::string& display,
                                              diagnostics_sink& sink, const reader_options& options) {
    return read_text(xml, nullptr, display, sink, options);
}

model_description read_model_description(const std::filesystem::path& file, const std::string& display,
                                         diagnostics_sink& sink, const reader_options& options) {
    const std::string name = display.empty() ? file.string() : display;
    std::string xml;
    model_description md;
    if (auto problem = detail::read_xml_file(file, xml, options.limits.max_bytes)) {
        md.display_name = name;
        report_unreadable(sink, 0, *problem);
    } else {
        md = read_text(xml, &xml, name, sink, options);
    }
    md.file = file;
    return md;
}

} // namespace flm::master
