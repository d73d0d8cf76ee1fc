#pragma once
// Model-description layer: modelDescription.xml (FMI 2.0, or FMI 3.0 co-simulation with scalar and array
// Float32, Float64, Int8..UInt64, Boolean, String and Binary variables: docs/fmi3.md) → plain
// structs, by one reader that reports every finding to a diagnostics sink (diagnostics.hpp). The
// master stops at the first fatal one (parse_model_description); `flm-cosim check` lists them all.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "flm/master/diagnostics.hpp"

namespace flm::master {

namespace detail {
struct model_description_access; // the reader's use of the sorted indices
} // namespace detail

/// Base type of a variable. Enumeration values travel through fmi2Get/SetInteger. FMI 3.0 Float64
/// variables are `real`, Int32 `integer` (so that connections between FMI 2.0 and 3.0 FMUs match);
/// `binary` is FMI 3.0's Binary (no FMI 2.0 type).
enum class var_type { real, integer, boolean, string, enumeration, binary };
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
inline var_type value_class(var_type t) noexcept {
    return t == var_type::enumeration ? var_type::integer : t;
}
inline bool same_api_type(var_type a, var_type b) noexcept {
    return value_class(a) == value_class(b);
}

/// The machine type of a real or integer variable: FMI 2.0 Real and Integer and FMI 3.0 Float64 and
/// Int32 are `native` (double, int); the other FMI 3.0 numbers name their type (a Float32 is a
/// `real`, an Int8..UInt64 an `integer`, so SSP connectors and connections treat them as such).
enum class number_type : std::uint8_t { native, float32, int8, uint8, int16, uint16, uint32, int64, uint64 };

/// The FMI 3.0 element name of a variable type ("Float64", "Float32", "UInt64", "Boolean", ...).
const char* fmi3_type_name(var_type t, number_type n) noexcept;

/// An FMI 3.0 Binary value: its bytes.
using binary_value = std::vector<std::uint8_t>;

/// A value of any FMI 2.0 type (enumeration values are ints), and of the FMI 3.0 numbers: a Float32
/// is a float; Int8, UInt8, Int16, UInt16 travel as int like Int32; UInt32 and Int64 as
/// std::int64_t, UInt64 as std::uint64_t; a Binary as its bytes. The FMI 2.0 alternatives keep
/// their indices 0..3.
using value = std::variant<double, int, bool, std::string, float, std::int64_t, std::uint64_t, binary_value>;

/// Lowercase hexadecimal without prefix ("" for no bytes): how a Binary value is written.
std::string to_hex(const binary_value& bytes);
/// Pairs of hexadecimal digits (either case, no prefix, no blanks but at both ends) as bytes;
/// nullopt otherwise.
std::optional<binary_value> parse_hex(std::string_view text);

/// The integer value `x` (an int, std::int64_t or std::uint64_t) as a value of the integer type `n`
/// (`native`: Int32), if it is in that type's range; nullopt otherwise (never wraps).
std::optional<value> integer_as(const value& x, number_type n) noexcept;
/// The number `x` (float, double or any integer) as a Float32: the nearest float (round to
/// nearest, ties to even); nullopt for a finite value beyond +-FLT_MAX or for a non-number.
/// NaN and infinities stay what they are.
std::optional<float> float32_of(const value& x) noexcept;
/// "[-128, 127]" etc.: the range of integer type `n`, for messages.
std::string integer_range(number_type n);
/// Parses `text` as a value of integer type `n` (exactly, up to UInt64's 2^64-1); nullopt with `why`
/// ("is not an integer", "is outside the range of Int8 [-128, 127]") otherwise.
std::optional<value> parse_integer(std::string_view text, number_type n, std::string& why);
/// Parses `text` as a Float32 value (the nearest float); nullopt with `why` otherwise.
std::optional<value> parse_float32(std::string_view text, std::string& why);

using value_reference = std::uint32_t;

struct enumeration_item {
    std::string name;
    int value = 0;
    std::string description;
};

struct type_definition {
    std::string name;
    var_type type = var_type::real;
    number_type number = number_type::native; ///< FMI 3.0 Float32Type, Int8Type, ...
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
    number_type number = number_type::native; ///< FMI 3.0 Float32, Int8, ..., UInt64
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
    /// Real with a derivative attribute: the 1-based index of the variable it is the derivative of.
    std::optional<std::size_t> derivative_of;
    /// FMI 3.0 array variables are read as one entry per element, named `a[i]`, `a[i,j]`, ...
    /// (1-based, row-major), each with the array's value reference. `dimensions` are the array's
    /// sizes (empty: a scalar), `element` this entry's 0-based row-major index in it.
    std::vector<std::uint64_t> dimensions;
    std::uint64_t element = 0;
    /// FMI 3.0 causality="structuralParameter": read as a parameter (causality_) with this flag.
    bool structural = false;
    /// The number of elements of the array this entry belongs to (1 for a scalar).
    std::uint64_t array_size() const noexcept {
        std::uint64_t n = 1;
        for (const std::uint64_t d : dimensions)
            n *= d;
        return n;
    }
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
    std::string guid; ///< FMI 2.0 guid, or FMI 3.0 instantiationToken
    /// fmiVersion "3.0": the FMU is loaded through the fmi3* functions.
    bool is_fmi3() const noexcept { return fmi_version.starts_with("3."); }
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

    /// Variable by name, or nullptr. O(log n) after build_index(), else a linear search.
    const scalar_variable* find(std::string_view name) const;
    /// 1-based index of a variable by name, or 0. O(log n) after build_index().
    std::size_t index_of(std::string_view name) const;
    /// 1-based indices of the variables that share variable `index`'s value reference and fmi2
    /// value class (its aliases, itself included), in document order. O(log n + aliases) after
    /// build_index(); `index` out of range gives an empty list.
    std::vector<std::size_t> aliases(std::size_t index) const;
    /// Sorts the lookup tables of find, index_of and aliases. The reader calls it; code that
    /// changes `variables` afterwards calls it again (until then the lookups search linearly only
    /// if the number of variables changed, so a renamed variable would be missed).
    void build_index();
    /// True if output `output_index` (1-based) depends directly on input `input_index` (1-based):
    /// listed in its dependencies, or no dependencies attribute (full dependency), or the output is
    /// missing from <ModelStructure>.
    bool output_depends_on(std::size_t output_index, std::size_t input_index) const;

private:
    friend struct detail::model_description_access;
    /// (hash of the name, 0-based index), sorted: integers compare faster than names, and equal
    /// hashes are resolved by comparing the names.
    std::vector<std::pair<std::uint64_t, std::size_t>> by_name_;
    std::vector<std::size_t> by_reference_; ///< 0-based indices sorted by (value class, vr, index)
};

/// Bounds of the reader. libxml2's own limits on one attribute or text (10 MB, "huge input") are
/// lifted with XML_PARSE_HUGE for a modelDescription.xml (an attribute listing 10^6 dependencies
/// is legitimate); these bounds take their place, so memory stays within a few times the file's
/// size. A description beyond them is refused (MD-001, fatal).
struct model_description_limits {
    std::size_t max_bytes = std::size_t{256} << 20;      ///< the file (256 MiB)
    std::size_t max_elements = 8'000'000;                ///< XML elements, about 2.5 million variables
    std::size_t max_attributes = 32'000'000;             ///< XML attributes
    std::size_t max_dependencies = std::size_t{1} << 25; ///< indices in all dependencies lists (32 Mi)
    /// FMI 3.0 array elements in all (1 Mi): each is a variable of the master (a few hundred bytes),
    /// and a few bytes of XML can declare any number of them.
    std::size_t max_array_elements = std::size_t{1} << 20;
};

struct reader_options {
    /// Also validate against this fmi2ModelDescription.xsd (XS-001 findings; libxml2's schema
    /// validator needs libxml2's own tree, so this costs a second, slower parse). A schema that
    /// cannot be read or parsed throws error(usage).
    std::optional<std::filesystem::path> schema;
    model_description_limits limits;
    /// Read fmiVersion="3.0" documents (the FMI 3.0 subset of docs/fmi3.md); false: an FMI 3.0
    /// document is one MD-002 finding and nothing else is read (`check`, whose rules are FMI 2.0's).
    bool fmi3 = true;
};

/// Reads a modelDescription.xml and reports every violation of model_description_rules() to
/// `sink`, in document order (at most one MD-001 finding, after which nothing else is read).
/// Returns what could be read: unknown values keep their defaults, so a description with fatal
/// findings must not be used to run an FMU. The FMI version is read first; "2.0" and "3.0" are
/// known (another version is an MD-002 finding and the rest is read as FMI 2.0); what of FMI 3.0
/// the master does not import is a fatal MD-002 finding naming the feature. Throws only what
/// `sink` throws, error(usage) for a bad `options.schema`, and std::bad_alloc.
/// `display` names the file in messages (e.g. "plant.fmu/modelDescription.xml"); default `file`.
model_description read_model_description(const std::filesystem::path& file, const std::string& display,
                                         diagnostics_sink& sink, const reader_options& options = {});
/// The same from XML text in memory.
model_description read_model_description_text(std::string_view xml, const std::string& display,
                                              diagnostics_sink& sink, const reader_options& options = {});

/// The master's reader: read_model_description stopping at the first fatal finding, thrown as
/// error(bad_model_description) "file:line: problem" (malformed XML, any DOCTYPE, missing
/// required attributes, invalid values, duplicate names, aliases of different types, unresolved
/// declaredType, bad ModelStructure indices, a missing <CoSimulation> element, ...). Findings that
/// are not fatal (e.g. an output missing from <Outputs>) are ignored: `check` reports them.
/// `display` names the file in messages; default `file`.
model_description parse_model_description(const std::filesystem::path& file, const std::string& display = {});
/// The same from XML text in memory (used by the fuzz target and by callers that already hold the
/// bytes). `display` names the text in messages.
model_description parse_model_description_text(std::string_view xml, const std::string& display);

/// Text form of a value ("1.5", "3", "true", the string itself; a float as the shortest text that
/// reads back as the same float).
std::string to_string(const value& v);

} // namespace flm::master
