#pragma once
/// @file
/// Systems from SSP 1.0 (a subset, listed in master/README.md): .ssd files and .ssp archives.
///
/// Read (read_system_file): the top-level ssd:System and its nested ssd:Systems (flattened: the
/// component `c` of the sub-system `sub` is the instance "sub.c", its variables "sub.c.x"); FMU
/// components (`source` relative to the .ssd's folder or the .ssp's root); connectors with their
/// kind, type and unit; connections between components and through system connectors, with
/// ssc:LinearTransformation, ssc:BooleanMappingTransformation, ssc:IntegerMappingTransformation and
/// suppressUnitConversion; ssd:ParameterBindings of components and systems, inline
/// (ssd:ParameterValues) or from an .ssv file (`source`), with `prefix` and a renaming
/// ssd:ParameterMapping (inline or an .ssm file); ssd:Units; ssd:DefaultExperiment startTime and
/// stopTime; step sizes from our annotation (`ssc:Annotation type="org.flm-fmu"` holding an element
/// with a `stepSize` attribute) and from OSP's (`type="com.opensimulationplatform"`,
/// `osp:Algorithm/osp:FixedStepAlgorithm baseStepSize`); OSP's per-component `osp:StepSizeHint`.
/// Ignored with one notice per kind: graphical elements, ssd:Enumerations, metadata, annotations
/// of other types. Refused, naming element and line: signal dictionaries, components that are not
/// FMUs, ssc:EnumerationMappingTransformation and other transformations, mappings that transform
/// values, `sourceBase="component"`, Binary values, other OSP algorithms.
///
/// Built (build_system): nested systems flattened, each chain of connections through system
/// connectors becomes one connection from an FMU output to an FMU input whose transform composes
/// every hop (unit conversion, then the hop's transformation); parameters applied in SSP 1.0's
/// order of precedence.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flm/master/fmu_archive.hpp"
#include "flm/master/system.hpp"
#include "flm/master/units.hpp"

namespace flm::master {

struct ssp_connector {
    std::string name;
    std::string kind; ///< "input", "output", "parameter", ... as written
    std::string type; ///< "Real", "Integer", "Boolean", "String", "Enumeration"; empty if none given
    std::string unit; ///< the ssc:Real unit attribute, or empty
    long line = 0;
};

struct ssp_parameter {
    std::string variable; ///< the name after `prefix` and the mapping, relative to the bound element
    std::string type;     ///< "Real", "Integer", "Boolean", "String", "Enumeration"
    std::string text;     ///< the value attribute
    std::string unit;     ///< ssv:Real unit, or empty
    bool suppress_unit_conversion = false; ///< from the mapping entry that named it
    std::string file;                      ///< where the value is written (for messages)
    long line = 0;
};

/// One ssd:ParameterBinding: its parameter set, read and renamed.
struct ssp_binding {
    std::string source;      ///< the .ssv as written, or empty for inline values
    std::vector<unit> units; ///< the parameter set's own ssv:Units
    std::vector<ssp_parameter> parameters;
    std::string file; ///< the file holding the ssd:ParameterBinding (for messages)
    long line = 0;
};

struct ssp_component {
    std::string name;           ///< flattened: "sub.c" for the component c of the sub-system sub
    std::string source;         ///< as written
    std::filesystem::path path; ///< resolved FMU file
    std::string display;        ///< how messages name the FMU: the path, or "system.ssp:resources/x.fmu"
    std::string system;         ///< flattened name of the enclosing system ("" at the top level)
    std::vector<ssp_connector> connectors;
    std::vector<ssp_binding> bindings;
    std::optional<double> osp_step_size_hint; ///< osp:StepSizeHint value
    long line = 0;
};

/// An ssd:System: the top-level one (name "") or a nested one (flattened name "sub", "sub.inner").
struct ssp_system {
    std::string name;
    std::size_t depth = 0; ///< 0 for the top level
    std::vector<ssp_connector> connectors;
    std::vector<ssp_binding> bindings;
    long line = 0;
};

/// A connection's own transformation, as written.
struct ssp_transformation {
    enum class kind { none, linear, boolean_map, integer_map } type = kind::none;
    double factor = 1.0;
    double offset = 0.0;
    std::vector<std::pair<bool, bool>> booleans;
    std::vector<std::pair<int, int>> integers;
    long line = 0;
};

/// A connector of a component, or of a system (`element` is the system's flattened name, "" for
/// the top level; from outside a nested system and from inside it, the same connector).
struct ssp_endpoint {
    std::string element;
    std::string connector;
    std::string str() const { return element.empty() ? connector : element + "." + connector; }
};

struct ssp_connection {
    std::string system; ///< the enclosing system (flattened name)
    ssp_endpoint start;
    ssp_endpoint end;
    ssp_transformation transformation;
    bool suppress_unit_conversion = false;
    long line = 0;
};

struct system_file {
    std::filesystem::path file;                 ///< the .ssd or .ssp
    std::string display;                        ///< how messages name the .ssd ("x.ssp/SystemStructure.ssd")
    std::unique_ptr<extracted_archive> archive; ///< for .ssp
    std::string name;
    std::vector<ssp_component> components; ///< every FMU component, nested ones included, in document order
    std::vector<ssp_system> systems;       ///< the top-level system first, then nested ones in document order
    std::vector<ssp_connection> connections;
    std::vector<unit> units;                            ///< ssd:Units
    std::vector<std::filesystem::path> parameter_files; ///< every .ssv and .ssm read
    std::optional<double> start_time;
    std::optional<double> stop_time;
    std::optional<double> step_size;     ///< from our annotation (org.flm-fmu stepSize)
    std::optional<double> osp_step_size; ///< from OSP's annotation (osp:FixedStepAlgorithm baseStepSize)
    std::vector<std::string> notices;

    /// `message` with every resolved component path replaced by the component's display name (so
    /// that a component inside an .ssp is named "system.ssp:resources/x.fmu", not a deleted
    /// temporary path).
    std::string with_display_names(std::string message) const;
};

/// Reads a .ssd or .ssp. Throws error(bad_system | bad_archive) with "file:line: problem".
system_file read_system_file(const std::filesystem::path& file);

/// Builds a system: one instance per component (`describe` maps a resolved FMU path to its
/// description), the parameter bindings, the connections. Errors name the file and line.
/// Parameters that match no variable are ignored, as SSP 1.0 says: one notice per binding goes to
/// `notices` (if given).
system_structure build_system(
    const system_file& sf,
    const std::function<std::shared_ptr<const model_description>(const std::filesystem::path&)>& describe,
    std::vector<std::string>* notices = nullptr);

} // namespace flm::master
