// FMI 3.0 platform (PL-3xx), binary (BI-3xx), capability-function (CS-302) and run (RT-3xx) rules.
// The binaries of every platform tuple are read from their headers only; the x86_64-linux one is
// loaded here to look up its functions and ask fmi3GetVersion, and run through the master's own
// FMI 3.0 slave (the same code `flm-cosim simulate` uses), in this process.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <dlfcn.h>
#include <memory>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/slave.hpp"
#include "internal.hpp"

namespace flm::check::detail {

namespace {

namespace fs = std::filesystem;
using master::format_real;

/// Called by every co-simulation run: BI-303 (with the get/set of each variable type the FMU has).
constexpr const char* lifecycle_functions[] = {"fmi3GetVersion",
                                               "fmi3InstantiateCoSimulation",
                                               "fmi3FreeInstance",
                                               "fmi3EnterInitializationMode",
                                               "fmi3ExitInitializationMode",
                                               "fmi3DoStep",
                                               "fmi3Terminate"};

/// The FMI 3.0 common and co-simulation interface (fmi3Functions.h without the Model Exchange and
/// Scheduled Execution functions): the 62 of BI-305 and PL-303.
constexpr const char* interface_functions[] = {"fmi3GetVersion",
                                               "fmi3SetDebugLogging",
                                               "fmi3InstantiateCoSimulation",
                                               "fmi3FreeInstance",
                                               "fmi3EnterInitializationMode",
                                               "fmi3ExitInitializationMode",
                                               "fmi3EnterEventMode",
                                               "fmi3Terminate",
                                               "fmi3Reset",
                                               "fmi3GetFloat32",
                                               "fmi3GetFloat64",
                                               "fmi3GetInt8",
                                               "fmi3GetUInt8",
                                               "fmi3GetInt16",
                                               "fmi3GetUInt16",
                                               "fmi3GetInt32",
                                               "fmi3GetUInt32",
                                               "fmi3GetInt64",
                                               "fmi3GetUInt64",
                                               "fmi3GetBoolean",
                                               "fmi3GetString",
                                               "fmi3GetBinary",
                                               "fmi3GetClock",
                                               "fmi3SetFloat32",
                                               "fmi3SetFloat64",
                                               "fmi3SetInt8",
                                               "fmi3SetUInt8",
                                               "fmi3SetInt16",
                                               "fmi3SetUInt16",
                                               "fmi3SetInt32",
                                               "fmi3SetUInt32",
                                               "fmi3SetInt64",
                                               "fmi3SetUInt64",
                                               "fmi3SetBoolean",
                                               "fmi3SetString",
                                               "fmi3SetBinary",
                                               "fmi3SetClock",
                                               "fmi3GetNumberOfVariableDependencies",
                                               "fmi3GetVariableDependencies",
                                               "fmi3GetFMUState",
                                               "fmi3SetFMUState",
                                               "fmi3FreeFMUState",
                                               "fmi3SerializedFMUStateSize",
                                               "fmi3SerializeFMUState",
                                               "fmi3DeserializeFMUState",
                                               "fmi3GetDirectionalDerivative",
                                               "fmi3GetAdjointDerivative",
                                               "fmi3EnterConfigurationMode",
                                               "fmi3ExitConfigurationMode",
                                               "fmi3GetIntervalDecimal",
                                               "fmi3GetIntervalFraction",
                                               "fmi3GetShiftDecimal",
                                               "fmi3GetShiftFraction",
                                               "fmi3SetIntervalDecimal",
                                               "fmi3SetIntervalFraction",
                                               "fmi3SetShiftDecimal",
                                               "fmi3SetShiftFraction",
                                               "fmi3EvaluateDiscreteStates",
                                               "fmi3UpdateDiscreteStates",
                                               "fmi3EnterStepMode",
                                               "fmi3GetOutputDerivatives",
                                               "fmi3DoStep"};
constexpr std::size_t interface_size = std::size(interface_functions);
static_assert(interface_size == 62);

/// Names of the interface's functions that `has` does not find.
template <class Has> std::vector<std::string> missing_functions(const Has& has) {
    std::vector<std::string> missing;
    for (const char* f : interface_functions)
        if (!has(f))
            missing.emplace_back(f);
    return missing;
}

/// The run rule of an fmi3 function the slave names in its error.
const char* run_rule(const std::string& function) {
    if (function == "fmi3InstantiateCoSimulation")
        return "RT-301";
    if (function == "fmi3EnterInitializationMode" || function == "fmi3ExitInitializationMode")
        return "RT-302";
    if (function == "fmi3DoStep")
        return "RT-303";
    if (function == "fmi3Terminate")
        return "RT-305";
    return "RT-304"; // fmi3Get<Type>
}

/// The run, through the master's FMI 3.0 slave: the whole DefaultExperiment (or --stop-time),
/// bounded by --max-steps and --timeout; every output read after initialisation and each step.
void run3(const fs::path& fmu_file, const options& opts, sink& out) {
    std::shared_ptr<const master::fmu> f;
    try {
        f = master::fmu::load(fmu_file); // the master's own reading and loading
    } catch (const master::error& e) {
        // After the rules above passed: the master's import asks for more than the run calls (it
        // resolves the get/set of Float64, Int32, Boolean and String of every FMU).
        out.note(std::string("run stage skipped: flm-cosim does not load the FMU (") + e.what() + ")");
        return;
    }
    const auto& md = f->description();
    const step_plan plan = plan_steps(md, opts, out);
    if (!plan.usable)
        return;
    auto& summary = out.result().run.emplace();
    summary.start_time = plan.start;
    summary.stop_time = plan.stop;
    summary.end_time = plan.start;
    summary.ended = "error";
    std::vector<std::size_t> outputs;
    for (std::size_t i = 0; i < md.variables.size(); ++i)
        if (md.variables[i].causality_ == master::causality::output)
            outputs.push_back(i);
    std::vector<master::value> values(outputs.size());
    master::slave_options quiet;
    quiet.level = master::log_level::error;
    quiet.log_sink = [](master::log_level, const std::string&) {
    }; // errors come back in the exceptions
    double t = plan.start;
    const char* stage = "RT-301"; // the rule of what runs, for an error that names no fmi3 function
    try {
        auto s = master::make_fmu_slave(f, "check", quiet);
        stage = "RT-302";
        s->setup_experiment(plan.start, plan.stop, md.experiment.tolerance);
        s->enter_initialization_mode();
        s->exit_initialization_mode();
        stage = "RT-303";
        auto read_outputs = [&](double at) {
            s->get(outputs, values);
            for (std::size_t k = 0; k < outputs.size(); ++k) {
                const auto& v = md.variables[outputs[k]];
                const double* x = std::get_if<double>(&values[k]);
                const float* y = std::get_if<float>(&values[k]);
                if ((x != nullptr && !std::isfinite(*x)) || (y != nullptr && !std::isfinite(*y)))
                    throw master::fmu_error(
                        master::errc::model_error, "check",
                        std::string("fmi3Get") + master::fmi3_type_name(v.type, v.number), at,
                        "returned " + master::to_string(values[k]) + " for output '" + v.name + "'");
            }
        };
        read_outputs(t);
        const auto began = std::chrono::steady_clock::now();
        bool stopped_by_fmu = false;
        std::optional<std::string> limit;
        for (std::size_t k = 0; k < plan.steps; ++k) {
            if (opts.timeout &&
                std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count() >
                    *opts.timeout) {
                limit = "--timeout";
                break;
            }
            t = plan.start + static_cast<double>(k) * plan.h;
            const double step = plan.step(k);
            if (s->do_step(t, step) == master::step_result::terminated) {
                stopped_by_fmu = true; // the run ends at the start of the step, as the slave says
                read_outputs(t);
                break;
            }
            read_outputs(t + step);
            summary.steps = k + 1;
            summary.end_time = t + step;
        }
        if (!stopped_by_fmu && !limit && plan.too_many)
            limit = "--max-steps";
        stage = "RT-305";
        s->terminate();
        finish_run(summary, plan, stopped_by_fmu, limit, opts, "fmi3DoStep returned terminateSimulation true",
                   out);
    } catch (const master::fmu_error& e) {
        out.add(run_rule(e.function()), e.function(),
                e.function() + " " + e.detail() + " (at t=" + format_real(e.time()) + ")");
        summary.completed = false;
        summary.ended = "error";
    } catch (const master::error& e) {
        out.add(stage, "", std::string(e.what()) + " (at t=" + format_real(t) + ")");
        summary.completed = false;
        summary.ended = "error";
    }
}

} // namespace

void check_binary_and_run3(const fs::path& root, const fs::path& fmu_file, const description_result& d,
                           bool run_it, const options& opts, sink& out) {
    const auto& md = d.md;
    const auto& cs = md.co_simulation;
    const platform_family family{true,
                                 master::host_platform_tuple,
                                 "x86_64-windows",
                                 "platform tuple",
                                 interface_functions,
                                 "FMI 3.0",
                                 "PL-301",
                                 "PL-302",
                                 "PL-303",
                                 "PL-304",
                                 "BI-301"};
    const auto so = check_platforms(root, cs.model_identifier, opts, family, out);
    if (!so)
        return;
    const std::string rel = "binaries/x86_64-linux/" + cs.model_identifier + ".so";
    library_handle handle = open_library(*so, rel, "BI-302", out);
    if (!handle)
        return;
    auto exported = [&](const char* name) {
        return dlsym(handle.get(), name) != nullptr;
    };
    bool complete = true;
    for (const char* f : lifecycle_functions)
        if (!exported(f)) {
            out.add("BI-303", rel, std::string("required function ") + f + " is not exported");
            complete = false;
        }
    std::vector<std::string> typed; // get/set of each variable type the FMU has
    for (const auto& v : md.variables)
        for (const char* prefix : {"fmi3Get", "fmi3Set"})
            if (const std::string f = prefix + std::string(master::fmi3_type_name(v.type, v.number));
                std::find(typed.begin(), typed.end(), f) == typed.end()) {
                typed.push_back(f);
                if (!exported(f.c_str())) {
                    out.add("BI-303", rel,
                            f + " is not exported, although variable '" + v.name + "' is a " +
                                master::fmi3_type_name(v.type, v.number));
                    complete = false;
                }
            }
    const gated_function capability[] = {
        {cs.can_get_and_set_fmu_state, "canGetAndSetFMUState", "fmi3GetFMUState"},
        {cs.can_get_and_set_fmu_state, "canGetAndSetFMUState", "fmi3SetFMUState"},
        {cs.can_get_and_set_fmu_state, "canGetAndSetFMUState", "fmi3FreeFMUState"},
        {cs.can_serialize_fmu_state, "canSerializeFMUState", "fmi3SerializedFMUStateSize"},
        {cs.can_serialize_fmu_state, "canSerializeFMUState", "fmi3SerializeFMUState"},
        {cs.can_serialize_fmu_state, "canSerializeFMUState", "fmi3DeserializeFMUState"},
        {cs.provides_directional_derivative, "providesDirectionalDerivatives",
         "fmi3GetDirectionalDerivative"},
        {cs.max_output_derivative_order > 0, "maxOutputDerivativeOrder > 0", "fmi3GetOutputDerivatives"},
    };
    complete = check_capability_functions(capability, handle.get(), rel, "CS-302", out) && complete;
    if (const auto missing = missing_functions(exported); !missing.empty() && complete)
        out.add("BI-305", rel,
                std::to_string(missing.size()) + " of the " + std::to_string(interface_size) +
                    " FMI 3.0 common and co-simulation functions are not exported: " + list(missing, 12));
    if (exported("fmi3GetVersion")) {
        using text_fn = const char*();
        auto* version = reinterpret_cast<text_fn*>(dlsym(handle.get(), "fmi3GetVersion"));
        const char* v = version();
        if (v == nullptr || !(std::strcmp(v, "3.0") == 0 || std::strncmp(v, "3.0.", 4) == 0)) {
            out.add("BI-304", "fmi3GetVersion",
                    std::string("returned '") + (v != nullptr ? v : "(null)") +
                        "', expected '3.0' (or 3.0.x)");
            complete = false;
        }
    }
    handle.reset();
    if (!run_it) {
        out.note("run stage skipped: the errors above");
        return;
    }
    if (d.refused) {
        out.note("run stage skipped: the master cannot run the FMI 3.0 features above (MD-325)");
        return;
    }
    if (!complete) {
        out.note("run stage skipped: the binary is incomplete");
        return;
    }
    run3(fmu_file, opts, out);
}

} // namespace flm::check::detail
