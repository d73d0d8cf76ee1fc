#pragma once
// Systems from SSP 1.0 (a subset): .ssd files and .ssp archives.
//
// Supported: one ssd:System with ssd:Elements/ssd:Component (FMUs, `source` relative to the .ssd's
// folder or the .ssp's root), ssd:Connectors, ssd:Connections, ssd:ParameterBindings with inline
// ssd:ParameterValues/ssv:ParameterSet (Real, Integer, Boolean, String, Enumeration), and
// ssd:DefaultExperiment startTime/stopTime. The step size comes from `ssc:Annotation
// type="org.flm-fmu"` holding an element with a `stepSize` attribute, e.g.
// `<flm:Experiment stepSize="0.001"/>`, in ssd:DefaultExperiment/ssd:Annotations or the root's
// ssd:Annotations.
// Ignored with one notice per kind: graphical elements (ElementGeometry, ConnectionGeometry,
// SystemGeometry, GraphicalElements), ssd:Units, ssd:Enumerations, annotations of other types,
// the top-level system's own Connectors when nothing connects to them.
// Errors naming element and line: nested systems, SignalDictionaries and references to them,
// ParameterBindings with `source`, ParameterMapping, connection transformations, system-level
// ParameterBindings, connections to system connectors, non-FMU components.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flm/master/fmu_archive.hpp"
#include "flm/master/system.hpp"

namespace flm::master {

struct ssp_parameter {
    std::string variable;
    std::string type; ///< "Real", "Integer", "Boolean", "String", "Enumeration"
    std::string text; ///< the value attribute
    long line = 0;
};

struct ssp_component {
    std::string name;
    std::string source;         ///< as written
    std::filesystem::path path; ///< resolved FMU file
    std::vector<std::string> connectors;
    std::vector<ssp_parameter> parameters;
    long line = 0;
};

struct ssp_connection {
    variable_id start;
    variable_id end;
    long line = 0;
};

struct system_file {
    std::filesystem::path file;                 ///< the .ssd or .ssp
    std::string display;                        ///< how messages name the .ssd ("x.ssp/SystemStructure.ssd")
    std::unique_ptr<extracted_archive> archive; ///< for .ssp
    std::string name;
    std::vector<ssp_component> components;
    std::vector<ssp_connection> connections;
    std::optional<double> start_time;
    std::optional<double> stop_time;
    std::optional<double> step_size; ///< from our annotation
    std::vector<std::string> notices;
};

/// Reads a .ssd or .ssp. Throws error(bad_system | bad_archive) with "file:line: problem".
system_file read_system_file(const std::filesystem::path& file);

/// Builds a system: one instance per component (`describe` maps a resolved FMU path to its
/// description), the parameter bindings, the connections. Errors name the .ssd file and line.
system_structure build_system(
    const system_file& sf,
    const std::function<std::shared_ptr<const model_description>(const std::filesystem::path&)>& describe);

} // namespace flm::master
