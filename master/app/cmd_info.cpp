// `flm-cosim info MODEL.fmu`: reads the archive and modelDescription.xml only; no FMU code runs.

#include <algorithm>
#include <iostream>

#include "flm/cli/arguments.hpp"
#include "flm/cli/common.hpp"
#include "flm/cli/core_commands.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/input_file.hpp"
#include "flm/master/model_description.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/platform_binaries.hpp"

namespace flm::cosim_app {

using namespace flm::master;

namespace {

void row(const char* key, const std::string& v) {
    if (v.empty())
        return;
    std::string k = key;
    k.resize(40, ' ');
    std::cout << "  " << k << v << "\n";
}
const char* yes(bool b) {
    return b ? "true" : "false";
}

void print_table(const std::vector<std::vector<std::string>>& rows) {
    std::vector<std::size_t> width;
    for (const auto& r : rows)
        for (std::size_t c = 0; c < r.size(); ++c) {
            if (width.size() <= c)
                width.push_back(0);
            width[c] = std::max(width[c], r[c].size());
        }
    for (const auto& r : rows) {
        std::string line = " ";
        for (std::size_t c = 0; c < r.size(); ++c) {
            std::string cell = r[c];
            if (c + 1 < r.size())
                cell.resize(width[c], ' ');
            line += " " + cell;
        }
        while (!line.empty() && line.back() == ' ')
            line.pop_back();
        std::cout << line << "\n";
    }
}

/// One row per binaries/<platform>/ folder: the model's binary and what its headers say. No code
/// of the FMU is loaded; a linux binary's newest glibc symbol version is reported. `fmi3`: the
/// folders are FMI 3.0's platform tuples (x86_64-linux, ...).
void print_platforms(const std::filesystem::path& root, const std::string& id, bool fmi3) {
    const auto platforms = list_platform_binaries(root, id, fmi3);
    std::cout << "platforms (" << platforms.size() << ")\n";
    for (const auto& p : platforms) {
        const std::string folder = "binaries/" + p.platform + "/";
        const std::string others = p.other_files == 0 ? ""
                                                      : ", " + std::to_string(p.other_files) + " other file" +
                                                            (p.other_files == 1 ? "" : "s");
        if (!p.known_platform) {
            row(p.platform.c_str(),
                folder + (fmi3 ? ": not an FMI 3.0 platform" : ": not an FMI 2.0 platform") + others);
            continue;
        }
        if (p.file.empty()) {
            row(p.platform.c_str(),
                folder + ": no " +
                    *(fmi3 ? fmi3_binary_file_name(p.platform, id) : binary_file_name(p.platform, id)) +
                    others);
            continue;
        }
        std::string detail = folder + p.file.filename().string();
        if (p.platform.find("darwin") != std::string::npos) {
            row(p.platform.c_str(), detail + others);
            continue;
        }
        const binary_image img = read_binary_file(p.file);
        detail += ": " + describe(img);
        if (img.kind == binary_image::format::pe) {
            const char* prefix = fmi3 ? "fmi3" : "fmi2";
            const auto n = std::count_if(img.exports.begin(), img.exports.end(),
                                         [&](const std::string& e) { return e.rfind(prefix, 0) == 0; });
            detail += ", " + std::to_string(n) + " " + prefix + " functions exported";
        }
        if (img.kind == binary_image::format::elf) {
            const auto* newest = newest_glibc(img);
            detail +=
                newest != nullptr ? ", needs " + newest->version : std::string(", no glibc version needs");
        }
        row(p.platform.c_str(), detail + others);
    }
}

} // namespace

int run_info(const std::vector<std::string>& argv) {
    const std::vector<option_spec> specs;
    const auto args = parse_args(argv, specs);
    const std::string usage = "flm-cosim info MODEL.fmu|SYSTEM.ssd|SYSTEM.ssp";
    if (args.help) {
        std::cout << help_text(usage,
                               "Prints the FMU's attributes, co-simulation capabilities, its default\n"
                               "experiment, the platforms it carries binaries for (read from their\n"
                               "headers: machine, exports, the glibc version a linux binary needs) and a\n"
                               "table of its variables. For a system file: its components, connections\n"
                               "and times, and the step size `run` would use and from where.\n"
                               "Runs no FMU code.",
                               specs);
        return 0;
    }
    if (args.positional.size() != 1)
        throw error(errc::usage, "usage: " + usage);
    const std::filesystem::path file = args.positional.front();
    if (const auto ext = file.extension(); ext == ".ssd" || ext == ".ssp") {
        print_system_info(file, std::cout);
        return 0;
    }
    check_input_file(file, errc::bad_archive, "an FMU file");
    const extracted_archive archive(file, "modelDescription.xml");
    const model_description md = parse_model_description(archive.root() / "modelDescription.xml",
                                                         file.string() + "/modelDescription.xml");

    std::cout << "model\n";
    row("file", file.string());
    row("fmiVersion", md.fmi_version);
    row("modelName", md.model_name);
    row(md.is_fmi3() ? "instantiationToken" : "guid", md.guid);
    row("description", md.description);
    row("author", md.author);
    row("version", md.version);
    row("generationTool", md.generation_tool);
    row("generationDateAndTime", md.generation_date_and_time);
    row("variableNamingConvention", md.variable_naming_convention);
    const auto& cs = md.co_simulation;
    std::cout << "co-simulation\n";
    row("modelIdentifier", cs.model_identifier);
    row("needsExecutionTool", yes(cs.needs_execution_tool));
    row("canHandleVariableCommunicationStepSize", yes(cs.can_handle_variable_communication_step_size));
    if (!md.is_fmi3())
        row("canInterpolateInputs", yes(cs.can_interpolate_inputs));
    row("maxOutputDerivativeOrder", std::to_string(cs.max_output_derivative_order));
    if (!md.is_fmi3())
        row("canRunAsynchronuously", yes(cs.can_run_asynchronuously));
    row("canBeInstantiatedOnlyOncePerProcess", yes(cs.can_be_instantiated_only_once_per_process));
    if (!md.is_fmi3())
        row("canNotUseMemoryManagementFunctions", yes(cs.can_not_use_memory_management_functions));
    // FMI 3.0 spells FMUState with a capital S and pluralises Derivatives.
    row(md.is_fmi3() ? "canGetAndSetFMUState" : "canGetAndSetFMUstate", yes(cs.can_get_and_set_fmu_state));
    row(md.is_fmi3() ? "canSerializeFMUState" : "canSerializeFMUstate", yes(cs.can_serialize_fmu_state));
    row(md.is_fmi3() ? "providesDirectionalDerivatives" : "providesDirectionalDerivative",
        yes(cs.provides_directional_derivative));
    std::cout << "default experiment\n";
    auto opt = [](const std::optional<double>& x) {
        return x ? format_real(*x) : std::string("-");
    };
    row("startTime", opt(md.experiment.start_time));
    row("stopTime", opt(md.experiment.stop_time));
    row("stepSize", opt(md.experiment.step_size));
    row("tolerance", opt(md.experiment.tolerance));
    print_platforms(archive.root(), cs.model_identifier, md.is_fmi3());
    if (!md.types.empty()) {
        std::cout << "types (" << md.types.size() << ")\n";
        for (const auto& t : md.types) {
            std::string detail = to_string(t.type);
            if (!t.unit.empty())
                detail += " [" + t.unit + "]";
            for (std::size_t k = 0; k < t.items.size(); ++k)
                detail += (k == 0 ? " " : ", ") + t.items[k].name + "=" + std::to_string(t.items[k].value);
            row(t.name.c_str(), detail);
        }
    }
    std::cout << "variables (" << md.variables.size() << ")\n";
    std::vector<std::vector<std::string>> rows = {
        {"name", "vr", "type", "causality", "variability", "initial", "start", "unit", "description"}};
    for (std::size_t i = 0; i < md.variables.size(); ++i) {
        const auto& v = md.variables[i];
        // FMI 3.0 names the types by their width; the master reads Float64 as Real, Int32 as Integer.
        std::string type = md.is_fmi3() ? fmi3_type_name(v.type, v.number) : to_string(v.type);
        if (!v.declared_type.empty())
            type += "(" + v.declared_type + ")";
        for (std::size_t d = 0; d < v.dimensions.size(); ++d) { // an FMI 3.0 array's element: "Int32[2x3]"
            type.push_back(d == 0 ? '[' : 'x'); // appended: GCC 12 warns falsely on string + at -O3
            type.append(std::to_string(v.dimensions[d]));
            if (d + 1 == v.dimensions.size())
                type.push_back(']');
        }
        std::string desc = v.description;
        if (v.alias_of != i + 1)
            desc = "alias of " + md.variables[v.alias_of - 1].name + (desc.empty() ? "" : "; " + desc);
        rows.push_back({v.name, std::to_string(v.vr), type,
                        v.structural ? "structuralParameter" : to_string(v.causality_),
                        to_string(v.variability_), to_string(v.initial), v.start ? to_string(*v.start) : "",
                        v.unit, desc});
    }
    print_table(rows);
    return 0;
}

} // namespace flm::cosim_app
