// The rules the model-description reader checks. FMI 2.0 = "Functional Mock-up Interface for
// Model Exchange and Co-Simulation", version 2.0 (2014-07-25); section numbers are those of that
// document.

#include "flm/master/diagnostics.hpp"

namespace flm::master {

namespace {
constexpr severity E = severity::error;
constexpr severity W = severity::warning;

constexpr rule rules[] = {
    {"XS-001", E, "modelDescription.xml validates against fmi2ModelDescription.xsd (only with --schema)",
     "FMI 2.0 §2.2 (FMI description schema)"},
    {"MD-001", E,
     "modelDescription.xml is well-formed XML without a DOCTYPE, within the reader's size limits (one "
     "finding, "
     "then stop)",
     "FMI 2.0 §2.2 (XML, UTF-8)"},
    {"MD-002", E, "the root element is fmiModelDescription with fmiVersion=\"2.0\"",
     "FMI 2.0 §2.2.1 (fmiVersion)"},
    {"MD-003", E, "guid is present and not empty", "FMI 2.0 §2.2.1 (guid)"},
    {"MD-004", E,
     "required attributes are present (modelName, name, valueReference, modelIdentifier, index, ...)",
     "FMI 2.0 §2.2.1-2.2.8 (use=\"required\" attributes)"},
    {"MD-005", E, "attribute values have their schema type (numbers, booleans, enumerated values)",
     "FMI 2.0 §2.2 (attribute types of the schema)"},
    {"MD-006", E, "a <CoSimulation> element is present", "FMI 2.0 §4.3.1 (CoSimulation)"},
    {"MD-007", E,
     "element structure: ModelVariables and ModelStructure present, at most one of each section, known "
     "children, one type element per ScalarVariable",
     "FMI 2.0 §2.2.1, §2.2.7"},
    {"MD-008", E, "modelIdentifier is a valid C identifier (it names the binary and the function prefix)",
     "FMI 2.0 §2.2.1 (modelIdentifier)"},
    {"MD-009", E, "variable names are unique", "FMI 2.0 §2.2.7 (name)"},
    {"MD-010", E, "names of Units, SimpleTypes and log Categories are unique", "FMI 2.0 §2.2.2-2.2.4"},
    {"MD-011", E,
     "variables sharing a value reference through one fmi2 type have the same base type and declaredType",
     "FMI 2.0 §2.2.7 (valueReference, aliases)"},
    {"MD-012", E,
     "in an alias set at most one non-constant variable has a start value, so at most one alias is settable",
     "FMI 2.0 §2.2.7 (valueReference, aliases)"},
    {"MD-013", E, "an alias set is either all constant or has no constant member",
     "FMI 2.0 §2.2.7 (aliases)"},
    {"MD-014", E, "causality x variability is one of the legal combinations",
     "FMI 2.0 §2.2.7 (table of causality/variability)"},
    {"MD-015", E, "initial is legal for the causality and variability", "FMI 2.0 §2.2.7 (table of initial)"},
    {"MD-016", E, "a start value is present when initial is exact or approx, for inputs and for constants",
     "FMI 2.0 §2.2.7 (start)"},
    {"MD-017", E, "no start value when initial is calculated or for the independent variable",
     "FMI 2.0 §2.2.7 (start)"},
    {"MD-018", E, "declaredType names a SimpleType of the same base type; an Enumeration has one",
     "FMI 2.0 §2.2.3, §2.2.7 (declaredType)"},
    {"MD-019", E, "unit and displayUnit are defined in <UnitDefinitions>",
     "FMI 2.0 §2.2.2 (UnitDefinitions)"},
    {"MD-020", E, "min <= max", "FMI 2.0 §2.2.3, §2.2.7 (min, max)"},
    {"MD-021", E, "min <= start <= max", "FMI 2.0 §2.2.7 (start, min, max)"},
    {"MD-022", E, "an Enumeration has items with unique names and values; a start value is one of them",
     "FMI 2.0 §2.2.3 (Enumeration)"},
    {"MD-023", E, "DefaultExperiment: startTime < stopTime, stepSize > 0, tolerance > 0",
     "FMI 2.0 §2.2.5 (DefaultExperiment)"},
    {"MD-024", E, "a derivative attribute is the index of a Real variable", "FMI 2.0 §2.2.7 (derivative)"},
    {"MS-001", E, "every output variable is listed in <Outputs>", "FMI 2.0 §2.2.8 (Outputs)"},
    {"MS-002", E, "<Outputs> lists only variables with causality output", "FMI 2.0 §2.2.8 (Outputs)"},
    {"MS-003", E, "indices and dependencies are 1-based ScalarVariable indices in range",
     "FMI 2.0 §2.2.8 (index)"},
    {"MS-004", E,
     "dependencies refer to knowns (inputs, continuous states, the independent variable; initial=exact in "
     "InitialUnknowns), or to parameters (MS-010)",
     "FMI 2.0 §2.2.8 (dependencies)"},
    {"MS-005", E, "dependenciesKind has as many valid entries as dependencies",
     "FMI 2.0 §2.2.8 (dependenciesKind)"},
    {"MS-006", E, "<Derivatives> lists Real variables that have a derivative attribute",
     "FMI 2.0 §2.2.8 (Derivatives)"},
    {"MS-007", E,
     "<InitialUnknowns> lists exactly the outputs with initial approx/calculated, calculated parameters and "
     "states/derivatives with approx/calculated",
     "FMI 2.0 §2.2.8 (InitialUnknowns)"},
    {"MS-008", E, "each list of <ModelStructure> is in ascending index order without duplicates",
     "FMI 2.0 §2.2.8 (ordered lists)"},
    {"MS-009", W, "<InitialUnknowns> is given when there are initial unknowns",
     "FMI 2.0 §2.2.8 (InitialUnknowns)"},
    {"MS-010", W,
     "dependencies in <Outputs> and <Derivatives> are not on parameters or constants (the standard's knowns "
     "there are inputs, continuous states and the independent variable; FMPy and the FMU Compliance Checker "
     "accept parameters, as in the Reference FMU BouncingBall)",
     "FMI 2.0 §2.2.8 (Outputs, Derivatives: dependencies)"},
    {"CS-001", W, "canSerializeFMUstate implies canGetAndSetFMUstate",
     "FMI 2.0 §2.1.8, §4.3.1 (capability flags)"},
};
} // namespace

const char* to_string(severity s) noexcept {
    return s == severity::error ? "ERROR" : "WARNING";
}

std::span<const rule> model_description_rules() noexcept {
    return rules;
}

} // namespace flm::master
