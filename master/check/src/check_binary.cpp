// Binary (BI-), capability-function (CS-002) and short-run (RT-) rules. The FMU's code runs in
// this process: a crash of the FMU is out of scope, but every fmi2 status becomes a finding.

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <memory>

#include "flm/master/errors.hpp"
#include "flm/master/fmi2_library.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/slave.hpp"
#include "internal.hpp"

namespace flm::check::detail {

namespace {

namespace fs = std::filesystem;
using master::format_real;

const char* const required_functions[] = {"fmi2GetTypesPlatform",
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
                                          "fmi2DoStep"};

struct dl_closer {
    void operator()(void* h) const noexcept { dlclose(h); }
};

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
        if (s != fmi2OK && s != fmi2Warning && s != fmi2Discard && s != fmi2Error && s != fmi2Fatal &&
            s != fmi2Pending)
            msg =
                std::string(function) + " returned the invalid status " + std::to_string(static_cast<int>(s));
        if (!log_.last_error.empty())
            msg += ": " + log_.last_error;
        log_.last_error.clear();
        out_.add(rule_id, function, msg);
        errored_ = true;
        if (s == fmi2Fatal)
            fatal_ = true;
        return false;
    }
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
        case master::var_type::real: {
            fmi2Real x = 0;
            if (!status("RT-004", "fmi2GetReal", fn_.getReal(c_, &vr, 1, &x), t))
                return false;
            if (!std::isfinite(x)) {
                out_.add("RT-004", "fmi2GetReal",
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
                out_.add("RT-004", "fmi2GetString", "returned a NULL string" + where);
                return false;
            }
            break;
        }
        }
    }
    return true;
}

void run::go() {
    // Times: the default experiment, a few steps of it, or --stop-time / --step-size.
    const auto& e = md_.experiment;
    const double start = e.start_time.value_or(0.0);
    const double de_stop = e.stop_time.value_or(start + 1.0);
    const double stop = opts_.stop_time.value_or(de_stop);
    const double h = opts_.step_size ? *opts_.step_size
                     : e.step_size   ? *e.step_size
                                     : (de_stop - start) / 100.0;
    if (!(h > 0) || !std::isfinite(h) || !(stop > start)) {
        out_.skip("run: no usable experiment (start " + format_real(start) + ", stop " + format_real(stop) +
                  ", step " + format_real(h) + ")");
        return;
    }
    const double span = (stop - start) / h;
    // An integer number of steps when (stop - start)/h is one up to rounding, else one more
    // (shorter) last step.
    const double nearest = std::round(span);
    const double whole = std::abs(span - nearest) <= 1e-9 * std::max(1.0, span) ? nearest : std::ceil(span);
    std::size_t steps = whole >= 1e7 ? std::size_t{10000000} : static_cast<std::size_t>(whole);
    if (steps == 0)
        steps = 1;
    if (!opts_.stop_time)
        steps = std::min(steps, opts_.default_steps);

    const fmi2CallbackFunctions callbacks{logger, std::calloc, std::free, nullptr, &log_};
    const std::string uri = master::file_uri(fs::absolute(root_ / "resources"));
    c_ = fn_.instantiate("check", fmi2CoSimulation, md_.guid.c_str(), uri.c_str(), &callbacks, fmi2False,
                         fmi2False);
    if (c_ == nullptr) {
        out_.add("RT-001", "fmi2Instantiate",
                 "returned NULL" + (log_.last_error.empty() ? std::string() : ": " + log_.last_error));
        return;
    }
    bool ok = status("RT-002", "fmi2SetupExperiment",
                     fn_.setupExperiment(c_, e.tolerance ? fmi2True : fmi2False, e.tolerance.value_or(0.0),
                                         start, fmi2True, stop),
                     start);
    ok = ok && status("RT-002", "fmi2EnterInitializationMode", fn_.enterInitializationMode(c_), start);
    ok = ok && status("RT-002", "fmi2ExitInitializationMode", fn_.exitInitializationMode(c_), start);
    bool initialised = ok;
    ok = ok && read_outputs(start);
    for (std::size_t k = 0; ok && k < steps; ++k) {
        const double t = start + static_cast<double>(k) * h;
        const double step = k + 1 == steps && opts_.stop_time ? std::min(h, stop - t) : h;
        const fmi2Status s = fn_.doStep(c_, t, step, fmi2True);
        if (s == fmi2Pending) {
            out_.add("RT-003", "fmi2DoStep",
                     "returned fmi2Pending at t=" + format_real(t) +
                         ", but the checker's fmi2DoStep is synchronous");
            errored_ = true;
            break;
        }
        ok = status("RT-003", "fmi2DoStep", s, t) && read_outputs(t + step);
    }
    if (fatal_)
        return; // fmi2Fatal: no further call is allowed, not even fmi2FreeInstance
    if (initialised && !errored_)
        status("RT-005", "fmi2Terminate", fn_.terminate(c_), stop);
    fn_.freeInstance(c_);
}

} // namespace

void check_binary_and_run(const fs::path& root, const master::model_description& md, bool run_it,
                          const options& opts, sink& out) {
    const auto& cs = md.co_simulation;
    const std::string rel = "binaries/linux64/" + cs.model_identifier + ".so";
    const fs::path so = root / "binaries" / "linux64" / (cs.model_identifier + ".so");
    std::error_code ec;
    if (!fs::is_regular_file(so, ec)) {
        out.add("BI-001", rel,
                "no shared library for linux64 (modelIdentifier '" + cs.model_identifier + "')");
        out.skip("run: no binary");
        return;
    }
    dlerror();
    std::unique_ptr<void, dl_closer> handle(dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL));
    if (!handle) {
        const char* why = dlerror();
        std::string text = why != nullptr ? why : "unknown reason";
        // dlerror names the temporary folder: keep only the part after the path.
        if (auto pos = text.find(rel); pos != std::string::npos)
            text = text.substr(pos);
        out.add("BI-002", rel, "cannot be loaded: " + text);
        out.skip("run: the binary does not load");
        return;
    }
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
    struct gated {
        bool flag;
        const char* flag_name;
        const char* function;
    };
    const gated capability[] = {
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
    for (const auto& g : capability)
        if (g.flag && !exported(g.function)) {
            out.add("CS-002", rel,
                    std::string(g.flag_name) + " is declared but " + g.function + " is not exported");
            complete = false;
        }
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
    if (!run_it)
        return;
    if (!complete) {
        out.skip("run: the binary is incomplete");
        return;
    }
    // The master's library layer resolves the same functions into its table.
    try {
        const master::fmi2_library lib(so, md);
        run(root, md, lib.functions(), opts, out).go();
    } catch (const master::error& e) {
        out.add("BI-003", rel, e.what());
    }
}

} // namespace flm::check::detail
