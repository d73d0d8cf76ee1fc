#pragma once
// Model-description layer: modelDescription.xml (FMI 2.0) → plain structs.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace flm::master {

/// Base type of a variable. Enumeration values travel through fmi2Get/SetInteger.
enum class var_type { real, integer, boolean, string, enumeration };
enum class causality { parameter, calculated_parameter, input, output, local, independent };
enum class variability { constant, fixed, tunable, discrete, continuous };
enum class initial_kind { none, exact, approx, calculated };

const char* to_string(var_type t) noexcept;
const char* to_string(causality c) noexcept;
const char* to_string(variability v) noexcept;
const char* to_string(initial_kind i) noexcept;

/// The standard's spellings back to the enums ("Real", "calculatedParameter", "tunable",
/// "exact", ...); nullopt for anything else.
std::optional<var_type> var_type_from_element(const std::string& element);
std::optional<causality> causality_from_string(const std::string& text);
std::optional<variability> variability_from_string(const std::string& text);
std::optional<initial_kind> initial_from_string(const std::string& text);

/// The fmi2 value class a type travels through: enumeration and integer share one.
inline bool same_api_type(var_type a, var_type b) noexcept {
    auto api = [](var_type t) {
        return t == var_type::enumeration ? var_type::integer : t;
    };
    return api(a) == api(b);
}

/// A value of any FMI 2.0 type (enumeration values are ints).
using value = std::variant<double, int, bool, std::string>;

using value_reference = std::uint32_t;

struct enumeration_item {
    std::string name;
    int value = 0;
    std::string description;
};

struct type_definition {
    std::string name;
    var_type type = var_type::real;
    std::string quantity;
    std::string unit;
    std::string display_unit;
    std::optional<double> min;
    std::optional<double> max;
    std::vector<enumeration_item> items; ///< Enumeration only
};

struct unit_definition {
    std::string name;
    std::map<std::string, double> base_unit; ///< kg, m, s, ..., factor, offset as given
};

struct scalar_variable {
    std::string name;
    value_reference vr = 0;
    std::string description;
    var_type type = var_type::real;
    causality causality_ = causality::local;
    variability variability_ = variability::continuous;
    initial_kind initial = initial_kind::none; ///< after applying the FMI 2.0 defaults
    std::optional<value> start;
    std::string declared_type; ///< empty if none
    std::string unit;          ///< own or from declaredType
    std::optional<double> min;
    std::optional<double> max;
    long line = 0; ///< line in modelDescription.xml
    std::size_t alias_of =
        0; ///< 1-based index of the first variable with the same type and VR (itself if none)
};

/// One entry of <Outputs>, <Derivatives> or <InitialUnknowns>.
struct unknown {
    std::size_t index = 0;                                ///< 1-based index into model_variables
    std::optional<std::vector<std::size_t>> dependencies; ///< nullopt: depends on everything
};

struct co_simulation_capabilities {
    std::string model_identifier;
    bool needs_execution_tool = false;
    bool can_handle_variable_communication_step_size = false;
    bool can_interpolate_inputs = false;
    int max_output_derivative_order = 0;
    bool can_run_asynchronuously = false;
    bool can_be_instantiated_only_once_per_process = false;
    bool can_not_use_memory_management_functions = false;
    bool can_get_and_set_fmu_state = false;
    bool can_serialize_fmu_state = false;
    bool provides_directional_derivative = false;
};

struct default_experiment {
    std::optional<double> start_time;
    std::optional<double> stop_time;
    std::optional<double> tolerance;
    std::optional<double> step_size;
};

struct model_description {
    std::filesystem::path file; ///< where it was read from
    std::string display_name;   ///< how messages name it ("plant.fmu/modelDescription.xml")
    std::string fmi_version;
    std::string model_name;
    std::string guid;
    std::string description;
    std::string author;
    std::string version;
    std::string generation_tool;
    std::string generation_date_and_time;
    std::string variable_naming_convention = "flat";
    std::optional<std::uint32_t> number_of_event_indicators;
    co_simulation_capabilities co_simulation;
    std::vector<unit_definition> units;
    std::vector<type_definition> types;
    std::vector<scalar_variable> variables;
    std::vector<unknown> outputs;
    std::vector<unknown> derivatives;
    std::vector<unknown> initial_unknowns;
    default_experiment experiment;

    /// Variable by name, or nullptr.
    const scalar_variable* find(const std::string& name) const;
    /// 1-based index of a variable by name, or 0.
    std::size_t index_of(const std::string& name) const;
    /// True if output `output_index` (1-based) depends directly on input `input_index` (1-based):
    /// listed in its dependencies, or no dependencies attribute (full dependency), or the output is
    /// missing from <ModelStructure>.
    bool output_depends_on(std::size_t output_index, std::size_t input_index) const;
};

/// Parses a modelDescription.xml. Throws error(bad_model_description) with "file:line: problem"
/// for malformed XML, any DOCTYPE, missing required attributes, invalid enumerations, duplicate
/// names, aliases of different types, unresolved declaredType, bad ModelStructure indices and a
/// missing <CoSimulation> element.
/// `display` names the file in messages (e.g. "plant.fmu/modelDescription.xml"); default `file`.
model_description parse_model_description(const std::filesystem::path& file, const std::string& display = {});
/// The same from XML text in memory (the file reader's parser; used by the fuzz target and by
/// callers that already hold the bytes). `display` names the text in messages.
model_description parse_model_description_text(std::string_view xml, const std::string& display);

/// Text form of a value ("1.5", "3", "true", the string itself).
std::string to_string(const value& v);

} // namespace flm::master
