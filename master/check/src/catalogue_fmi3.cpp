// The FMI 3.0 rule family: the FMI 2.0 rule of the same stage and number plus 300 (AR-007 and
// AR-307 are the same check of each standard's layout). The model-description ones are the
// master's reader's findings on an FMI 3.0 document (read with reader_options::fmi3), filed here
// under their FMI 3.0 ids; a reader rule that cannot fire on an FMI 3.0 document has no FMI 3.0
// twin: MD-001 (XML that is not well-formed has no version to read), MD-002 (fmiVersion "3.0" or
// "3.0.x" is what makes a document FMI 3.0; another version is MD-002 and the document is judged
// as FMI 2.0), MD-012/MD-013 (FMI 2.0 alias sets), MD-022
// (Enumeration items: the reader refuses FMI 3.0 enumerations, MD-325).
// FMI 3.0.2 = "Functional Mock-up Interface Specification", version 3.0.2; section numbers are
// those of that document (§2.2 API, §2.3 states, §2.4 description schema, §2.5 distribution, §4
// Co-Simulation).

#include <iterator>

#include "internal.hpp"

namespace flm::check::detail {

namespace {
constexpr severity E = severity::error;
constexpr severity W = severity::warning;

constexpr rule fmi3[] = {
    {"AR-307", W,
     "top-level entries are those of the FMI 3.0 layout (modelDescription.xml, documentation, "
     "terminalsAndIcons, sources, binaries, resources, extra)",
     "FMI 3.0.2 §2.5 (structure of the ZIP file)"},
    {"AR-308", W,
     "folders under binaries/ are FMI 3.0 platform tuples <arch>-<sys>[-<abi>] (arch aarch32, aarch64, "
     "riscv32, riscv64, x86, x86_64, ppc32, ppc64; sys darwin, linux, windows), not FMI 2.0 platform names "
     "(linux64, win64, ...)",
     "FMI 3.0.2 §2.5 (platform tuple definition)"},
    {"AR-309", W, "a sources/ folder holds sources/buildDescription.xml",
     "FMI 3.0.2 §2.5 (directory sources: buildDescription.xml)"},
    {"XS-301", E, "modelDescription.xml validates against fmi3ModelDescription.xsd (only with --schema)",
     "FMI 3.0.2 §2.4 (FMI description schema)"},
    {"MD-303", E, "instantiationToken is present and not empty", "FMI 3.0.2 §2.4.1 (instantiationToken)"},
    {"MD-304", E, "required attributes are present (modelName, name, valueReference, modelIdentifier, ...)",
     "FMI 3.0.2 §2.4.1-2.4.8 (use=\"required\" attributes)"},
    {"MD-305", E, "attribute values have their schema type (numbers, booleans, enumerated values)",
     "FMI 3.0.2 §2.4 (attribute types of the schema)"},
    {"MD-306", E,
     "a <CoSimulation>, <ModelExchange> or <ScheduledExecution> element is present (without <CoSimulation>: "
     "MD-325, only the archive and XML rules apply)",
     "FMI 3.0.2 §2.4.1 (interface types)"},
    {"MD-307", E,
     "element structure: ModelVariables and ModelStructure present, at most one of each section, known "
     "elements",
     "FMI 3.0.2 §2.4.1, §2.4.7, §2.4.8"},
    {"MD-308", E, "modelIdentifier is a valid C identifier (it names the binary and the function prefix)",
     "FMI 3.0.2 §2.4.2 (modelIdentifier)"},
    {"MD-309", E, "variable names are unique", "FMI 3.0.2 §2.4.7 (name)"},
    {"MD-310", E, "names of Units, type definitions and log Categories are unique",
     "FMI 3.0.2 §2.4.3-2.4.5 (units, variable types, log categories)"},
    {"MD-311", E, "value references are unique (one variable per valueReference)",
     "FMI 3.0.2 §2.4.7 (valueReference)"},
    {"MD-314", E, "causality x variability is one of the legal combinations",
     "FMI 3.0.2 §2.4.7 (combinations of causality and variability)"},
    {"MD-315", E, "initial is legal for the causality and variability",
     "FMI 3.0.2 §2.4.7 (combinations of initial)"},
    {"MD-316", E, "a start value is present when initial is exact or approx, for inputs and for constants",
     "FMI 3.0.2 §2.4.7 (start)"},
    {"MD-317", E, "no start value when initial is calculated or for the independent variable",
     "FMI 3.0.2 §2.4.7 (start)"},
    {"MD-318", E, "declaredType names a type definition of the variable's type",
     "FMI 3.0.2 §2.4.4, §2.4.7 (declaredType)"},
    {"MD-319", E, "unit and displayUnit are defined in <UnitDefinitions>",
     "FMI 3.0.2 §2.4.3 (UnitDefinitions)"},
    {"MD-320", E, "min <= max", "FMI 3.0.2 §2.4.4, §2.4.7 (min, max)"},
    {"MD-321", E, "min <= start <= max", "FMI 3.0.2 §2.4.7 (start, min, max)"},
    {"MD-323", E, "DefaultExperiment: startTime < stopTime, stepSize > 0, tolerance > 0",
     "FMI 3.0.2 §2.4.6 (DefaultExperiment)"},
    {"MD-324", E, "a derivative attribute is the valueReference of a Float variable",
     "FMI 3.0.2 §2.4.7 (derivative)"},
    {"MD-325", W,
     "features flm-cosim imports (Co-Simulation; what the master's reader refuses, e.g. Clock variables, "
     "is listed in docs/fmi3.md): otherwise the master cannot run the FMU, which is not a compliance error "
     "(the run stage is skipped)",
     "FMI 3.0.2 §2.4.1 (interface types), §2.4.7 (variables)"},
    {"MS-301", E, "every output variable is listed as an <Output>", "FMI 3.0.2 §2.4.8 (Output)"},
    {"MS-302", E, "<Output> lists only variables with causality output", "FMI 3.0.2 §2.4.8 (Output)"},
    {"MS-303", E, "<ModelStructure> entries and their dependencies are value references of variables",
     "FMI 3.0.2 §2.4.8 (valueReference, dependencies)"},
    {"MS-304", E,
     "dependencies refer to knowns (inputs, continuous states, the independent variable; initial=exact for "
     "<InitialUnknown>), or to parameters (MS-310)",
     "FMI 3.0.2 §2.4.8 (dependencies)"},
    {"MS-305", E, "dependenciesKind has as many valid entries as dependencies",
     "FMI 3.0.2 §2.4.8 (dependenciesKind)"},
    {"MS-306", E, "<ContinuousStateDerivative> lists Float variables that have a derivative attribute",
     "FMI 3.0.2 §2.4.8 (ContinuousStateDerivative)"},
    {"MS-307", E,
     "<InitialUnknown> lists exactly the outputs with initial approx/calculated, calculated parameters and "
     "states/derivatives with approx/calculated",
     "FMI 3.0.2 §2.4.8 (InitialUnknown)"},
    {"MS-308", E, "each kind of <ModelStructure> entry is in the order of the variables, each variable once",
     "FMI 3.0.2 §2.4.8 (ordered lists)"},
    {"MS-309", W, "<InitialUnknown> entries are given when there are initial unknowns",
     "FMI 3.0.2 §2.4.8 (InitialUnknown)"},
    {"MS-310", W,
     "dependencies of <Output> and <ContinuousStateDerivative> are not on parameters or constants (FMPy "
     "and the Reference FMUs accept parameters, as for FMI 2.0: MS-010)",
     "FMI 3.0.2 §2.4.8 (dependencies)"},
    {"CS-301", W, "canSerializeFMUState implies canGetAndSetFMUState", "FMI 3.0.2 §2.4.2 (capability flags)"},
    {"CS-302", E, "each capability flag set to true has its functions exported by the x86_64-linux library",
     "FMI 3.0.2 §2.4.2 (capability flags)"},
    {"BI-301", E,
     "the FMU carries a binary of its modelIdentifier for some platform tuple (without an x86_64-linux one "
     "the run stage is skipped, a NOTE)",
     "FMI 3.0.2 §2.5 (binaries/<platformTuple>/<modelIdentifier>)"},
    {"BI-302", E, "the x86_64-linux shared library loads (dlopen RTLD_NOW)", "FMI 3.0.2 §2.5 (binaries)"},
    {"BI-303", E,
     "the x86_64-linux library exports the functions every co-simulation run calls (fmi3GetVersion, "
     "fmi3InstantiateCoSimulation, fmi3EnterInitializationMode, fmi3ExitInitializationMode, fmi3DoStep, "
     "fmi3Terminate, fmi3FreeInstance) and fmi3Get/fmi3Set of each variable type the FMU has",
     "FMI 3.0.2 §2.2, §4.2 (required functions)"},
    {"BI-304", E, "fmi3GetVersion returns \"3.0\" (or 3.0.x)", "FMI 3.0.2 §2.2 (fmi3GetVersion)"},
    {"BI-305", W,
     "the x86_64-linux library exports all 62 functions of the FMI 3.0 common and co-simulation interface "
     "(importers that resolve only what they call, as flm-cosim and FMPy, run without the others)",
     "FMI 3.0.2 §2.5 (all functions of the interface type are present)"},
    {"PL-301", E,
     "each <arch>-<sys> folder under binaries/ holds the binary of the modelIdentifier (<id>.dll on windows, "
     "<id>.so on linux, <id>.dylib on darwin)",
     "FMI 3.0.2 §2.5 (binaries/<platformTuple>/<modelIdentifier>.<extension>)"},
    {"PL-302", E,
     "an x86_64-windows binary is a PE32+ AMD64 DLL, x86-windows a PE32 i386 DLL, x86-linux an ELF32 i386 "
     "shared object, aarch64-linux an ELF64 AArch64 one (x86_64-linux: BI-302)",
     "FMI 3.0.2 §2.5 (platform tuples)"},
    {"PL-303", E, "a windows DLL exports the 62 functions of the FMI 3.0 common and co-simulation interface",
     "FMI 3.0.2 §2.5 (all functions of the interface type are present)"},
    {"PL-304", E,
     "with --glibc-floor VERSION: a linux binary needs no GLIBC symbol version newer than VERSION (without "
     "the "
     "option the newest one is only noted)",
     "FMI 3.0.2 §2.5 (binaries/x86_64-linux: runs on the target's glibc)"},
    {"RT-301", E, "fmi3InstantiateCoSimulation (eventModeUsed false) returns an instance",
     "FMI 3.0.2 §4.2 (fmi3InstantiateCoSimulation)"},
    {"RT-302", E, "fmi3EnterInitializationMode and fmi3ExitInitializationMode return fmi3OK",
     "FMI 3.0.2 §2.2, §2.3 (Initialization Mode)"},
    {"RT-303", E,
     "fmi3DoStep returns fmi3OK over the whole experiment (terminateSimulation true ends it early)",
     "FMI 3.0.2 §4.2 (fmi3DoStep)"},
    {"RT-304", E, "every output can be read (fmi3GetXXX returns fmi3OK) and Float outputs are finite",
     "FMI 3.0.2 §2.2 (fmi3GetXXX)"},
    {"RT-305", E, "fmi3Terminate returns fmi3OK", "FMI 3.0.2 §2.2 (fmi3Terminate)"},
};
} // namespace

std::span<const rule> fmi3_rules() noexcept {
    return fmi3;
}

std::string fmi3_rule_id(std::string_view fmi2_id) {
    if (fmi2_id.size() != 6 || fmi2_id[3] != '0')
        return std::string(fmi2_id);
    std::string id(fmi2_id);
    id[3] = '3';
    for (const auto& r : fmi3)
        if (id == r.id)
            return id;
    return std::string(fmi2_id); // no FMI 3.0 twin (cannot fire on an FMI 3.0 document)
}

} // namespace flm::check::detail
