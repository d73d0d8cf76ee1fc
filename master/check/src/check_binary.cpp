// Platform (PL-), binary (BI-), capability-function (CS-002) and run (RT-) rules. The binaries of
// every platform are read from their headers only; the linux64 one is loaded and run in this
// process: a crash of the FMU is out of scope, but every fmi2 status becomes a finding.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <memory>

#include "flm/master/errors.hpp"
#include "flm/master/fmi2_library.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/platform_binaries.hpp"
#include "flm/master/slave.hpp"
#include "internal.hpp"

namespace flm::check::detail {

namespace {

namespace fs = std::filesystem;
using master::format_real;

/// The functions of fmi2Functions.h for co-simulation, the 34 a DLL exports (PL-003); the first 19
/// are required of every co-simulation FMU and called by the run (BI-003 on linux64).
const char* const fmi2_functions[] = {"fmi2GetTypesPlatform",
                                      "fmi2GetVersion",
                                      "fmi2SetDebugLogging",
                                      "fmi2Instantiate",
                                      "fmi2FreeInstance",
                                      "fmi2SetupExperiment",
                                      "fmi2EnterInitializationMode",
                                      "fmi2ExitInitializationMode",
                                      "fmi2Terminate",
                                      "fmi2Reset",
                                      "fmi2GetReal",
                                      "fmi2GetInteger",
                                      "fmi2GetBoolean",
                                      "fmi2GetString",
                                      "fmi2SetReal",
                                      "fmi2SetInteger",
                                      "fmi2SetBoolean",
                                      "fmi2SetString",
                                      "fmi2DoStep",
                                      "fmi2GetFMUstate",
                                      "fmi2SetFMUstate",
                                      "fmi2FreeFMUstate",
                                      "fmi2SerializedFMUstateSize",
                                      "fmi2SerializeFMUstate",
                                      "fmi2DeSerializeFMUstate",
                                      "fmi2GetDirectionalDerivative",
                                      "fmi2SetRealInputDerivatives",
                                      "fmi2GetRealOutputDerivatives",
                                      "fmi2CancelStep",
                                      "fmi2GetStatus",
                                      "fmi2GetRealStatus",
                                      "fmi2GetIntegerStatus",
                                      "fmi2GetBooleanStatus",
                                      "fmi2GetStringStatus"};
static_assert(std::size(fmi2_functions) == 34);
const std::span<const char* const> required_functions = std::span(fmi2_functions).first(19);

struct log_context {
    std::string last_error;
};

void logger(fmi2ComponentEnvironment env, fmi2String, fmi2Status status, fmi2String, fmi2String message,
            ...) {
    auto* ctx = static_cast<log_context*>(env);
    if (ctx == nullptr || (status != fmi2Error && status != fmi2Fatal && status != fmi2Discard))
        return;
    try {
        std::va_list args;
        va_start(args, message);
        ctx->last_error = master::format_fmu_message(message, args);
        va_end(args);
    } catch (...) {
        // never throw into the FMU's C code
    }
}

std::string version_text(std::pair<int, int> v) {
    return std::to_string(v.first) + "." + std::to_string(v.second);
}

// --- Platforms: every binaries/<platform>/ folder, from the headers of its binary ---

// --- The run: the whole DefaultExperiment (or --stop-time), bounded by --max-steps, --timeout ---

class run {
public:
    run(const fs::path& root, const master::model_description& md, const master::fmi2_functions& fn,
        const options& opts, sink& out)
        : root_(root), md_(md), fn_(fn), opts_(opts), out_(out) {}

    void go();

private:
    /// Records a bad status; true when the run may continue.
    bool status(const char* rule_id, const char* function, fmi2Status s, double t) {
        if (s == fmi2OK || s == fmi2Warning)
            return true;
        std::string msg =
            std::string(function) + " returned " + master::fmi2_status_name(s) + " at t=" + format_real(t);
        if (s != fmi2Discard && s != fmi2Error && s != fmi2Fatal && s != fmi2Pending)
            msg =
                std::string(function) + " returned the invalid status " + std::to_string(static_cast<int>(s));
        fail(rule_id, function, msg, s == fmi2Fatal);
        return false;
    }
    void fail(const char* rule_id, const char* function, std::string msg, bool fatal = false) {
        if (!log_.last_error.empty())
            msg += ": " + log_.last_error;
        log_.last_error.clear();
        out_.add(rule_id, function, msg);
        errored_ = true;
        fatal_ = fatal_ || fatal;
    }
    /// After fmi2Discard: whether the FMU asked to stop (fmi2GetBooleanStatus(fmi2Terminated)).
    bool asked_to_stop(double t);
    bool read_outputs(double t);

    const fs::path& root_;
    const master::model_description& md_;
    const master::fmi2_functions& fn_;
    const options& opts_;
    sink& out_;
    log_context log_;
    fmi2Component c_ = nullptr;
    bool fatal_ = false;
    bool errored_ = false; ///< an fmi2 function failed: only fmi2FreeInstance is allowed now
};

bool run::read_outputs(double t) {
    for (const auto& v : md_.variables) {
        if (v.causality_ != master::causality::output)
            continue;
        const fmi2ValueReference vr = v.vr;
        const std::string where = " of output '" + v.name + "' (vr " + std::to_string(vr) + ")";
        switch (v.type) {
        case master::var_type::binary: // FMI 3.0 only; check reads FMI 2.0 FMUs
            break;
        case master::var_type::real: {
            fmi2Real x = 0;
            if (!status("RT-004", "fmi2GetReal", fn_.getReal(c_, &vr, 1, &x), t))
                return false;
            if (!std::isfinite(x)) {
                fail("RT-004", "fmi2GetReal",
                     "output '" + v.name + "' is " + format_real(x) + " at t=" + format_real(t));
                return false;
            }
            break;
        }
        case master::var_type::integer:
        case master::var_type::enumeration: {
            fmi2Integer x = 0;
            if (!status("RT-004", "fmi2GetInteger", fn_.getInteger(c_, &vr, 1, &x), t))
                return false;
            break;
        }
        case master::var_type::boolean: {
            fmi2Boolean x = fmi2False;
            if (!status("RT-004", "fmi2GetBoolean", fn_.getBoolean(c_, &vr, 1, &x), t))
                return false;
            break;
        }
        case master::var_type::string: {
            fmi2String x = nullptr;
            if (!status("RT-004", "fmi2GetString", fn_.getString(c_, &vr, 1, &x), t))
                return false;
            if (x == nullptr) {
                fail("RT-004", "fmi2GetString", "returned a NULL string" + where);
                return false;
            }
            break;
        }
        }
    }
    return true;
}

bool run::asked_to_stop(double t) {
    const std::string at = "fmi2DoStep returned fmi2Discard at t=" + format_real(t);
    if (fn_.getBooleanStatus == nullptr) {
        fail("RT-003", "fmi2DoStep",
             at + " and fmi2GetBooleanStatus is not exported to say whether it terminated");
        return false;
    }
    const std::string discard_log = log_.last_error;
    log_.last_error.clear();
    fmi2Boolean terminated = fmi2False;
    const fmi2Status s = fn_.getBooleanStatus(c_, fmi2Terminated, &terminated);
    if (s != fmi2OK && s != fmi2Warning) {
        fail("RT-003", "fmi2GetBooleanStatus",
             at + "; fmi2GetBooleanStatus(fmi2Terminated) returned " + master::fmi2_status_name(s));
        return false;
    }
    if (terminated != fmi2True) {
        log_.last_error = discard_log;
        fail("RT-003", "fmi2DoStep", at + " without fmi2Terminated (no variable-step retry here)");
        return false;
    }
    return true;
}

void run::go() {
    const step_plan plan = plan_steps(md_, opts_, out_);
    if (!plan.usable)
        return;
    const auto& e = md_.experiment;
    const double start = plan.start;
    const double stop = plan.stop;
    const double h = plan.h;
    const std::size_t steps = plan.steps;

    auto& summary = out_.result().run.emplace();
    summary.start_time = start;
    summary.stop_time = stop;
    summary.end_time = start;
    summary.ended = "error";

    const fmi2CallbackFunctions callbacks{logger, std::calloc, std::free, nullptr, &log_};
    const std::string uri = master::file_uri(fs::absolute(root_ / "resources"));
    c_ = fn_.instantiate("check", fmi2CoSimulation, md_.guid.c_str(), uri.c_str(), &callbacks, fmi2False,
                         fmi2False);
    if (c_ == nullptr) {
        fail("RT-001", "fmi2Instantiate", "returned NULL");
        return;
    }
    bool ok = status("RT-002", "fmi2SetupExperiment",
                     fn_.setupExperiment(c_, e.tolerance ? fmi2True : fmi2False, e.tolerance.value_or(0.0),
                                         start, fmi2True, stop),
                     start);
    ok = ok && status("RT-002", "fmi2EnterInitializationMode", fn_.enterInitializationMode(c_), start);
    ok = ok && status("RT-002", "fmi2ExitInitializationMode", fn_.exitInitializationMode(c_), start);
    const bool initialised = ok;
    ok = ok && read_outputs(start);
    const auto began = std::chrono::steady_clock::now();
    bool stopped_by_fmu = false;
    std::optional<std::string> limit;
    for (std::size_t k = 0; ok && k < steps; ++k) {
        if (opts_.timeout && std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count() >
                                 *opts_.timeout) {
            limit = "--timeout";
            break;
        }
        const double t = start + static_cast<double>(k) * h;
        const double step = plan.step(k);
        const fmi2Status s = fn_.doStep(c_, t, step, fmi2True);
        if (s == fmi2Pending) {
            fail("RT-003", "fmi2DoStep",
                 "returned fmi2Pending at t=" + format_real(t) +
                     ", but the checker's fmi2DoStep is synchronous");
            break;
        }
        if (s == fmi2Discard) {
            if (!asked_to_stop(t))
                break;
            // The FMU asked to stop: a clean end of the run where it got to (its last successful
            // time, when it says one within the step, else the step's start), as fmusim and FMPy end it.
            stopped_by_fmu = true;
            summary.end_time = t;
            fmi2Real reached = t;
            if (fn_.getRealStatus != nullptr &&
                fn_.getRealStatus(c_, fmi2LastSuccessfulTime, &reached) == fmi2OK && reached >= t &&
                reached <= t + step)
                summary.end_time = reached;
            ok = read_outputs(summary.end_time);
            break;
        }
        ok = status("RT-003", "fmi2DoStep", s, t) && read_outputs(t + step);
        if (ok) {
            summary.steps = k + 1;
            summary.end_time = t + step;
        }
    }
    if (ok && !stopped_by_fmu && !limit && plan.too_many)
        limit = "--max-steps";
    if (!errored_)
        finish_run(summary, plan, stopped_by_fmu, limit, opts_,
                   "fmi2DoStep returned fmi2Discard with fmi2Terminated true", out_);
    if (fatal_)
        return; // fmi2Fatal: no further call is allowed, not even fmi2FreeInstance
    if (initialised && !errored_)
        status("RT-005", "fmi2Terminate", fn_.terminate(c_), summary.end_time);
    if (errored_)
        summary.completed = false;
    fn_.freeInstance(c_);
}

} // namespace

void dl_closer::operator()(void* h) const noexcept {
    dlclose(h);
}

library_handle open_library(const fs::path& so, const std::string& rel, const char* rule, sink& out) {
    dlerror();
    library_handle handle(dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL));
    if (!handle) {
        const char* why = dlerror();
        std::string text = why != nullptr ? why : "unknown reason";
        // dlerror names the temporary folder: keep only the part after the path.
        if (auto pos = text.find(rel); pos != std::string::npos)
            text = text.substr(pos);
        out.add(rule, rel, "cannot be loaded: " + text);
        out.note("run stage skipped: the binary does not load");
    }
    return handle;
}

bool check_capability_functions(std::span<const gated_function> gated, void* handle, const std::string& rel,
                                const char* rule, sink& out) {
    bool complete = true;
    for (const auto& g : gated)
        if (g.flag && dlsym(handle, g.function) == nullptr) {
            out.add(rule, rel,
                    std::string(g.flag_name) + " is declared but " + g.function + " is not exported");
            complete = false;
        }
    return complete;
}

void check_format(const std::string& platform, const std::string& rel, const master::binary_image& img,
                  const char* rule, sink& out) {
    using format = master::binary_image::format;
    struct expected {
        const char* platform;
        format kind;
        bool is_64bit;
        std::uint16_t machine;
        const char* text;
    };
    static constexpr expected table[] = {
        // FMI 2.0 platforms
        {"win64", format::pe, true, 0x8664, "a PE32+ AMD64 DLL"},
        {"win32", format::pe, false, 0x14c, "a PE32 i386 DLL"},
        {"linux32", format::elf, false, 3, "an ELF32 i386 shared object"},
        // FMI 3.0 platform tuples
        {"x86_64-windows", format::pe, true, 0x8664, "a PE32+ AMD64 DLL"},
        {"x86-windows", format::pe, false, 0x14c, "a PE32 i386 DLL"},
        {"x86-linux", format::elf, false, 3, "an ELF32 i386 shared object"},
        {"aarch64-linux", format::elf, true, 183, "an ELF64 AArch64 shared object"},
    };
    for (const auto& e : table)
        if (platform == e.platform && (img.kind != e.kind || img.is_64bit != e.is_64bit ||
                                       img.machine != e.machine || !img.shared_library))
            out.add(rule, rel, "is " + describe(img) + "; " + platform + " needs " + e.text);
}

std::string list(const std::vector<std::string>& items, std::size_t shown) {
    std::string out;
    for (std::size_t k = 0; k < items.size() && k < shown; ++k)
        out += (k == 0 ? "" : ", ") + items[k];
    if (items.size() > shown)
        out += ", ... (" + std::to_string(items.size()) + " in all)";
    return out;
}

void check_glibc(const std::string& rel, const master::binary_image& img, const options& opts,
                 const char* floor_rule, sink& out) {
    const auto* newest = master::newest_glibc(img);
    if (newest != nullptr)
        out.note(rel + " needs " + newest->version + " (its newest glibc symbol version)");
    else if (!img.has_version_table)
        out.note(rel + " has no symbol version table: the glibc it needs is unknown");
    if (opts.glibc_floor && newest != nullptr &&
        *master::glibc_version(newest->version) > *opts.glibc_floor) {
        const auto above = master::symbols_above_glibc(img, *opts.glibc_floor);
        out.add(floor_rule, rel,
                "needs " + newest->version + ", newer than the floor " + version_text(*opts.glibc_floor) +
                    ": " + list(above, 20));
    }
}

step_plan plan_steps(const master::model_description& md, const options& opts, sink& out) {
    step_plan p;
    const auto& e = md.experiment;
    p.start = e.start_time.value_or(0.0);
    p.stop = opts.stop_time.value_or(e.stop_time.value_or(p.start + 1.0));
    p.h = opts.step_size ? *opts.step_size : e.step_size ? *e.step_size : (p.stop - p.start) / 100.0;
    if (!(p.h > 0) || !std::isfinite(p.h) || !(p.stop > p.start) || !std::isfinite(p.stop)) {
        out.note("run stage skipped: no usable experiment (start " + format_real(p.start) + ", stop " +
                 format_real(p.stop) + ", step " + format_real(p.h) + ")");
        return p;
    }
    // An integer number of steps when (stop - start)/h is one up to rounding; else one more,
    // shorter, last step if the FMU can vary its step, or the whole steps that fit.
    const double span = (p.stop - p.start) / p.h;
    const double nearest = std::round(span);
    p.on_grid = std::abs(span - nearest) <= 1e-9 * std::max(1.0, span);
    p.shorten = !p.on_grid && md.co_simulation.can_handle_variable_communication_step_size;
    p.whole = p.on_grid ? nearest : p.shorten ? std::ceil(span) : std::floor(span);
    p.too_many = p.whole > static_cast<double>(opts.max_steps);
    p.steps = p.too_many ? opts.max_steps : static_cast<std::size_t>(p.whole);
    p.usable = true;
    return p;
}

void finish_run(run_summary& summary, const step_plan& plan, bool stopped_by_fmu,
                const std::optional<std::string>& limit, const options& opts, const std::string& stop_reason,
                sink& out) {
    summary.completed = !limit;
    summary.ended = stopped_by_fmu ? "the FMU asked to stop" : limit ? *limit : "stop time";
    if (stopped_by_fmu)
        out.note("run stage ended at t=" + format_real(summary.end_time) + " of " + format_real(plan.start) +
                 ".." + format_real(plan.stop) + ": the FMU asked to stop (" + stop_reason + ")");
    else if (limit == "--timeout")
        out.note("run stage stopped by --timeout " + format_real(*opts.timeout) +
                 " s at t=" + format_real(summary.end_time) + " after " + std::to_string(summary.steps) +
                 " steps, before the stop time " + format_real(plan.stop) + ": the rest was not run");
    else if (limit == "--max-steps")
        out.note("run stage stopped by --max-steps " + std::to_string(opts.max_steps) +
                 " at t=" + format_real(summary.end_time) + ", before the stop time " +
                 format_real(plan.stop) + " (" + format_real(plan.whole) + " steps): the rest was not run");
    else if (!plan.on_grid && !plan.shorten)
        out.note("run stage ended at t=" + format_real(summary.end_time) +
                 ", the last whole step before the stop time " + format_real(plan.stop) +
                 " (the FMU cannot shorten a step)");
}

std::optional<fs::path> check_platforms(const fs::path& root, const std::string& id, const options& opts,
                                        const platform_family& family, sink& out) {
    std::optional<fs::path> host;
    std::vector<std::string> carried;
    for (const auto& p : master::list_platform_binaries(root, id, family.fmi3)) {
        if (!p.known_platform)
            continue; // AR-008/AR-308 said so (or an FMI 3.0 tuple with an ABI part: static libraries)
        const std::string folder = "binaries/" + p.platform + "/";
        const std::string expected = *(family.fmi3 ? master::fmi3_binary_file_name(p.platform, id)
                                                   : master::binary_file_name(p.platform, id));
        if (p.file.empty()) {
            out.add(family.no_file, folder,
                    "no " + expected + " (modelIdentifier '" + id + "')" +
                        (p.other_files > 0 ? "; the folder holds " + std::to_string(p.other_files) +
                                                 " other file" + (p.other_files == 1 ? "" : "s")
                                           : std::string()));
            continue;
        }
        carried.push_back(p.platform);
        const std::string rel = folder + expected;
        if (p.platform == family.host)
            host = p.file;
        if (family.fmi3 ? p.platform.ends_with("-darwin") : p.platform.starts_with("darwin"))
            continue; // Mach-O: not read
        const master::binary_image img = master::read_binary_file(p.file);
        check_format(p.platform, rel, img, family.format, out);
        if (img.kind == master::binary_image::format::pe) {
            std::vector<std::string> missing;
            for (const char* f : family.dll_exports)
                if (std::find(img.exports.begin(), img.exports.end(), f) == img.exports.end())
                    missing.emplace_back(f);
            if (!missing.empty())
                out.add(family.exports, rel,
                        std::to_string(missing.size()) + " of the " +
                            std::to_string(family.dll_exports.size()) + " " + family.standard +
                            " functions are not exported: " + list(missing, 12));
        }
        if (img.kind == master::binary_image::format::elf)
            check_glibc(rel, img, opts, family.glibc, out);
    }
    if (!host) {
        if (carried.empty()) {
            out.add(family.no_binary, "binaries/",
                    "no binary of modelIdentifier '" + id + "' for any " + family.folder_kind +
                        " (binaries/" + std::string(family.host) + "/" + id + ".so, binaries/" +
                        family.windows + "/" + id + ".dll, ...)");
            out.note("run stage skipped: no binary");
        } else {
            out.note("run stage skipped: no " + std::string(family.host) + " binary (the FMU carries " +
                     list(carried, 6) + ")");
        }
    }
    return host;
}

void check_binary_and_run(const fs::path& root, const master::model_description& md, bool run_it,
                          const options& opts, sink& out) {
    const auto& cs = md.co_simulation;
    const platform_family family{false,          master::host_platform,
                                 "win64",        "platform",
                                 fmi2_functions, "FMI 2.0",
                                 "PL-001",       "PL-002",
                                 "PL-003",       "PL-004",
                                 "BI-001"};
    const auto so = check_platforms(root, cs.model_identifier, opts, family, out);
    if (!so)
        return;
    const std::string rel = "binaries/linux64/" + cs.model_identifier + ".so";
    const library_handle handle = open_library(*so, rel, "BI-002", out);
    if (!handle)
        return;
    bool complete = true;
    auto exported = [&](const char* name) {
        return dlsym(handle.get(), name) != nullptr;
    };
    for (const char* f : required_functions) {
        if (!exported(f)) {
            out.add("BI-003", rel, std::string("required function ") + f + " is not exported");
            complete = false;
        }
    }
    const gated_function capability[] = {
        {cs.can_get_and_set_fmu_state, "canGetAndSetFMUstate", "fmi2GetFMUstate"},
        {cs.can_get_and_set_fmu_state, "canGetAndSetFMUstate", "fmi2SetFMUstate"},
        {cs.can_get_and_set_fmu_state, "canGetAndSetFMUstate", "fmi2FreeFMUstate"},
        {cs.can_serialize_fmu_state, "canSerializeFMUstate", "fmi2SerializedFMUstateSize"},
        {cs.can_serialize_fmu_state, "canSerializeFMUstate", "fmi2SerializeFMUstate"},
        {cs.can_serialize_fmu_state, "canSerializeFMUstate", "fmi2DeSerializeFMUstate"},
        {cs.provides_directional_derivative, "providesDirectionalDerivative", "fmi2GetDirectionalDerivative"},
        {cs.can_interpolate_inputs, "canInterpolateInputs", "fmi2SetRealInputDerivatives"},
        {cs.max_output_derivative_order > 0, "maxOutputDerivativeOrder > 0", "fmi2GetRealOutputDerivatives"},
        {cs.can_run_asynchronuously, "canRunAsynchronuously", "fmi2CancelStep"},
        {cs.can_run_asynchronuously, "canRunAsynchronuously", "fmi2GetStatus"},
    };
    complete = check_capability_functions(capability, handle.get(), rel, "CS-002", out) && complete;
    if (exported("fmi2GetVersion") && exported("fmi2GetTypesPlatform")) {
        using text_fn = const char*();
        auto* version = reinterpret_cast<text_fn*>(dlsym(handle.get(), "fmi2GetVersion"));
        auto* platform = reinterpret_cast<text_fn*>(dlsym(handle.get(), "fmi2GetTypesPlatform"));
        const char* v = version();
        const char* p = platform();
        if (v == nullptr || std::strcmp(v, "2.0") != 0) {
            out.add("BI-004", "fmi2GetVersion",
                    std::string("returned '") + (v != nullptr ? v : "(null)") + "', expected '2.0'");
            complete = false;
        }
        if (p == nullptr || std::strcmp(p, "default") != 0) {
            out.add("BI-004", "fmi2GetTypesPlatform",
                    std::string("returned '") + (p != nullptr ? p : "(null)") + "', expected 'default'");
            complete = false;
        }
    }
    if (!run_it) {
        out.note("run stage skipped: the errors above");
        return;
    }
    if (!complete) {
        out.note("run stage skipped: the binary is incomplete");
        return;
    }
    // The master's library layer resolves the same functions into its table.
    try {
        const master::fmi2_library lib(*so, md);
        run(root, md, lib.functions(), opts, out).go();
    } catch (const master::error& e) {
        out.add("BI-003", rel, e.what());
    }
}

} // namespace flm::check::detail
