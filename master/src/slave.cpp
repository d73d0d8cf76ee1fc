#include "flm/master/slave.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <set>
#include <type_traits>
#include <vector>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "slave_internal.hpp"

namespace flm::master {

std::optional<log_level> parse_log_level(std::string_view text) {
    if (text == "error")
        return log_level::error;
    if (text == "warning")
        return log_level::warning;
    if (text == "info")
        return log_level::info;
    if (text == "debug")
        return log_level::debug;
    return std::nullopt;
}

std::string format_fmu_message(const char* format, std::va_list args) {
    if (format == nullptr)
        return "(null)";
    constexpr std::size_t max_message = 1 << 16;
    std::va_list copy;
    va_copy(copy, args);
    char small[512];
    const int n = std::vsnprintf(small, sizeof small, format, copy);
    va_end(copy);
    if (n < 0)
        return format; // a broken format: show it as it is
    if (static_cast<std::size_t>(n) < sizeof small)
        return std::string(small, static_cast<std::size_t>(n));
    std::vector<char> big(std::min<std::size_t>(static_cast<std::size_t>(n) + 1, max_message));
    std::vsnprintf(big.data(), big.size(), format, args);
    return std::string(big.data());
}

std::shared_ptr<const fmu> fmu::load(const std::filesystem::path& fmu_file) {
    return std::shared_ptr<const fmu>(new fmu(fmu_file));
}

namespace {

// Library errors name the extracted copy, a temporary path the user never saw (and that is gone
// by the time the message is read): name the binary inside the .fmu file instead, as the XML
// errors do ("model.fmu/binaries/linux64/x.so: ...").
template <class Library>
std::optional<Library> open_library(const std::filesystem::path& fmu_file, const std::filesystem::path& root,
                                    const model_description& md) {
    if (md.is_fmi3() != std::is_same_v<Library, fmi3_library>)
        return std::nullopt; // the other standard's library
    try {
        return Library::open_in(root, md);
    } catch (const error& e) {
        std::string what = e.what();
        const std::string from = root.string() + "/", to = fmu_file.string() + "/";
        for (auto pos = what.find(from); pos != std::string::npos; pos = what.find(from, pos + to.size()))
            what.replace(pos, from.size(), to);
        throw error(e.code(), what);
    }
}

} // namespace

fmu::fmu(const std::filesystem::path& fmu_file)
    : archive_(fmu_file, "modelDescription.xml"),
      md_(parse_model_description(archive_.root() / "modelDescription.xml",
                                  fmu_file.string() + "/modelDescription.xml")),
      lib_(open_library<fmi2_library>(fmu_file, archive_.root(), md_)),
      lib3_(open_library<fmi3_library>(fmu_file, archive_.root(), md_)) {}

namespace {

// Process-wide by nature: canBeInstantiatedOnlyOncePerProcess is about this process.
std::mutex once_mutex;
std::set<std::string> once_guids;

} // namespace

bool detail::register_only_instance(const std::string& guid) {
    std::lock_guard lock(once_mutex);
    return once_guids.insert(guid).second;
}

void detail::release_only_instance(const std::string& guid) {
    std::lock_guard lock(once_mutex);
    once_guids.erase(guid);
}

namespace {

using detail::log_context;

void fmu_logger(fmi2ComponentEnvironment env, fmi2String instance_name, fmi2Status status,
                fmi2String category, fmi2String message, ...) {
    auto* ctx = static_cast<log_context*>(env);
    if (ctx == nullptr)
        return;
    try {
        std::va_list args;
        va_start(args, message);
        const std::string text = format_fmu_message(message, args);
        va_end(args);
        const log_level level = status == fmi2Warning ? log_level::warning
                                : status == fmi2Error || status == fmi2Fatal || status == fmi2Discard
                                    ? log_level::error
                                    : log_level::info;
        detail::log_message(*ctx, level, status == fmi2Error || status == fmi2Fatal, fmi2_status_name(status),
                            instance_name, category, text);
    } catch (...) {
        // A logger must never throw into the FMU's C code.
    }
}

} // namespace

void detail::log_message(log_context& ctx, log_level level, bool error_status, const char* status_name,
                         const char* instance_name, const char* category, const std::string& text) noexcept {
    try {
        if (level == log_level::error)
            ctx.last_error = text;
        if (error_status && ctx.first_error_call.empty()) {
            ctx.first_error_call = ctx.call;
            ctx.first_error = text;
        }
        if (level > ctx.threshold)
            return;
        std::string line =
            std::string(instance_name != nullptr && *instance_name != '\0' ? instance_name
                                                                           : ctx.instance.c_str()) +
            " [" + status_name + "]";
        if (category != nullptr && *category != '\0')
            line += std::string(" ") + category;
        line += ": " + text;
        ctx.sink(level, line);
    } catch (...) {
        // Called from an FMU's log callback: nothing may escape into its C code.
    }
}

detail::slave_common::slave_common(std::shared_ptr<const fmu> f, std::string instance_name,
                                   const slave_options& options, const char* fmi, const char* instantiate_fn)
    : fmu_(std::move(f)), md_(fmu_->description()), name_(std::move(instance_name)), fmi_(fmi),
      trace_(options.trace_fmi), trace_sink_(options.trace_sink) {
    log_.instance = name_;
    log_.threshold = options.level;
    log_.sink = options.log_sink ? options.log_sink : [](log_level, const std::string& line) {
        std::cerr << line << '\n';
    };
    if (!trace_sink_)
        trace_sink_ = [](const std::string& line) {
            std::cout << line << '\n' << std::flush;
        };
    if (md_.co_simulation.can_be_instantiated_only_once_per_process) {
        if (!register_only_instance(md_.guid))
            throw fmu_error(errc::model_error, name_, instantiate_fn, 0.0,
                            "FMU '" + md_.model_name + "' (" + fmu_->file().string() +
                                ") declares canBeInstantiatedOnlyOncePerProcess and is already instantiated "
                                "in this process");
        once_registered_ = true;
    }
}

void detail::slave_common::release_once() {
    if (once_registered_) {
        release_only_instance(md_.guid);
        once_registered_ = false;
    }
}

void detail::slave_common::fail(const char* fn, const std::string& what) {
    if (!log_.first_error_call.empty() && log_.first_error_call != fn)
        throw fmu_error(errc::model_error, name_, log_.first_error_call, time_,
                        "logged an error but returned " + std::string(fmi_) + "OK or " + fmi_ +
                            "Warning: " + log_.first_error + " (" + fn + " then " + what + ")");
    throw fmu_error(errc::model_error, name_, fn, time_, what);
}

namespace {

std::string join_vrs(std::span<const value_reference> vrs) {
    std::string s = "[";
    for (std::size_t i = 0; i < vrs.size(); ++i)
        s += (i ? ", " : "") + std::to_string(vrs[i]);
    return s + "]";
}

class fmu_slave final : public detail::slave_common {
public:
    fmu_slave(std::shared_ptr<const fmu> f, std::string instance_name, const slave_options& options)
        : slave_common(std::move(f), std::move(instance_name), options, "fmi2", "fmi2Instantiate"),
          fn_(fmu_->library().functions()) {
        const std::string uri = file_uri(std::filesystem::absolute(fmu_->root() / "resources"));
        const fmi2Boolean logging_on = options.level >= log_level::debug ? fmi2True : fmi2False;
        log_.call = "fmi2Instantiate";
        component_ = fn_.instantiate(name_.c_str(), fmi2CoSimulation, md_.guid.c_str(), uri.c_str(),
                                     &callbacks_, fmi2False, logging_on);
        if (trace_)
            trace("fmi2Instantiate(instanceName=\"" + name_ + "\", fmuType=fmi2CoSimulation, fmuGUID=\"" +
                  md_.guid + "\", fmuResourceLocation=\"" + uri +
                  "\", functions=" + "{calloc, free, stepFinished=NULL}" +
                  ", visible=fmi2False, loggingOn=" + (logging_on ? "fmi2True" : "fmi2False") + ") -> " +
                  (component_ != nullptr ? "instance" : "NULL"));
        if (component_ == nullptr) // the registration ends in ~slave_common
            throw fmu_error(errc::model_error, name_, "fmi2Instantiate", 0.0,
                            "returned NULL for " + fmu_->file().string() +
                                (log_.last_error.empty() ? std::string() : ": " + log_.last_error));
    }

    // The FMI 2.0 co-simulation state machine (section 4.2.4): fmi2Terminate only from Step Complete or
    // Step Failed; an instance that never left Instantiated or Initialization Mode, or that is in the
    // error state, gets fmi2FreeInstance alone; after fmi2Fatal nothing may be called.
    ~fmu_slave() override {
        if (component_ != nullptr && state_ != state::fatal) {
            if (state_ == state::step_complete || state_ == state::step_failed) {
                log_.call = "fmi2Terminate";
                const fmi2Status s = fn_.terminate(component_);
                if (trace_)
                    trace(std::string("fmi2Terminate() -> ") + fmi2_status_name(s));
            }
            log_.call = "fmi2FreeInstance";
            fn_.freeInstance(component_);
            if (trace_)
                trace("fmi2FreeInstance()");
        }
    }

    fmu_slave(const fmu_slave&) = delete;
    fmu_slave& operator=(const fmu_slave&) = delete;

    void setup_experiment(double start, std::optional<double> stop,
                          std::optional<double> tolerance) override {
        time_ = start;
        log_.call = "fmi2SetupExperiment";
        const fmi2Status s =
            fn_.setupExperiment(component_, tolerance ? fmi2True : fmi2False, tolerance.value_or(0.0), start,
                                stop ? fmi2True : fmi2False, stop.value_or(0.0));
        if (trace_)
            trace(
                "fmi2SetupExperiment(toleranceDefined=" + std::string(tolerance ? "fmi2True" : "fmi2False") +
                ", tolerance=" + format_real(tolerance.value_or(0.0)) + ", startTime=" + format_real(start) +
                ", stopTimeDefined=" + (stop ? "fmi2True" : "fmi2False") +
                ", stopTime=" + format_real(stop.value_or(0.0)) + ") -> " + fmi2_status_name(s));
        check(s, "fmi2SetupExperiment");
    }

    void enter_initialization_mode() override {
        log_.call = "fmi2EnterInitializationMode";
        const fmi2Status s = fn_.enterInitializationMode(component_);
        if (trace_)
            trace(std::string("fmi2EnterInitializationMode() -> ") + fmi2_status_name(s));
        check(s, "fmi2EnterInitializationMode");
        state_ = state::initialization;
    }

    void exit_initialization_mode() override {
        log_.call = "fmi2ExitInitializationMode";
        const fmi2Status s = fn_.exitInitializationMode(component_);
        if (trace_)
            trace(std::string("fmi2ExitInitializationMode() -> ") + fmi2_status_name(s));
        check(s, "fmi2ExitInitializationMode");
        state_ = state::step_complete;
    }

    step_result do_step(double t, double h) override {
        log_.call = "fmi2DoStep";
        const fmi2Status s = fn_.doStep(component_, t, h, fmi2True);
        if (trace_)
            trace("fmi2DoStep(currentCommunicationPoint=" + format_real(t) + ", communicationStepSize=" +
                  format_real(h) + ", noSetFMUStatePriorToCurrentPoint=fmi2True) -> " + fmi2_status_name(s));
        time_ = t;
        if (s == fmi2Pending) {
            state_ = state::error; // a step in progress that we will not wait for: only free it
            fail("fmi2DoStep",
                 "returned fmi2Pending, but this master runs steps synchronously (stepFinished is "
                 "NULL and canRunAsynchronuously is not used)");
        }
        if (s == fmi2Discard && asked_to_terminate()) {
            state_ = state::step_failed;
            return step_result::terminated;
        }
        check(s, "fmi2DoStep");
        time_ = t + h;
        return step_result::done;
    }

    void terminate() override {
        if (state_ != state::step_complete && state_ != state::step_failed)
            return;
        log_.call = "fmi2Terminate";
        const fmi2Status s = fn_.terminate(component_);
        if (trace_)
            trace(std::string("fmi2Terminate() -> ") + fmi2_status_name(s));
        state_ = state::terminated;
        check(s, "fmi2Terminate");
    }

    // The hot path of a transfer sweep: Reals without tracing go to the FMU in one fmi2GetReal /
    // fmi2SetReal call for all of them, with the status checked inline. Anything else (other types, an
    // int for a Real, --trace-fmi) goes one variable at a time through get_one/set_one.
    void get(std::span<const std::size_t> indices, std::span<value> out) override {
        FLM_INPUT_CHECK(indices.size() == out.size());
        if (gather_reals(indices)) {
            real_scratch_.resize(indices.size());
            log_.call = "fmi2GetReal";
            const fmi2Status s =
                fn_.getReal(component_, vr_scratch_.data(), vr_scratch_.size(), real_scratch_.data());
            if (s != fmi2OK)
                check(s, "fmi2GetReal");
            for (std::size_t k = 0; k < indices.size(); ++k)
                out[k] = real_scratch_[k];
            return;
        }
        for (std::size_t k = 0; k < indices.size(); ++k) {
            FLM_INPUT_CHECK(indices[k] < md_.variables.size());
            get_one(md_.variables[indices[k]], out[k]);
        }
    }

    void set(std::span<const std::size_t> indices, std::span<const value> values) override {
        FLM_INPUT_CHECK(indices.size() == values.size());
        if (gather_reals(indices)) {
            if (gather_real_values(values)) {
                log_.call = "fmi2SetReal";
                const fmi2Status s =
                    fn_.setReal(component_, vr_scratch_.data(), vr_scratch_.size(), real_scratch_.data());
                if (s != fmi2OK)
                    check(s, "fmi2SetReal");
                return;
            }
        }
        for (std::size_t k = 0; k < indices.size(); ++k) {
            FLM_INPUT_CHECK(indices[k] < md_.variables.size());
            set_one(md_.variables[indices[k]], values[k]);
        }
    }

private:
    /// The states of FMI 2.0 section 4.2.4 that this master can reach (steps are synchronous).
    enum class state { instantiated, initialization, step_complete, step_failed, terminated, error, fatal };

    /// After a fmi2Discard of fmi2DoStep: whether the FMU asks to end the simulation
    /// (fmi2GetBooleanStatus(fmi2Terminated) = fmi2True).
    bool asked_to_terminate() {
        if (fn_.getBooleanStatus == nullptr)
            return false;
        fmi2Boolean terminated = fmi2False;
        log_.call = "fmi2GetBooleanStatus";
        const fmi2Status s = fn_.getBooleanStatus(component_, fmi2Terminated, &terminated);
        if (trace_)
            trace(std::string("fmi2GetBooleanStatus(s=fmi2Terminated) -> ") + fmi2_status_name(s) +
                  " value=" + (terminated != fmi2False ? "fmi2True" : "fmi2False"));
        return (s == fmi2OK || s == fmi2Warning) && terminated != fmi2False;
    }

    [[gnu::noinline]] void get_one(const scalar_variable& v, value& out) { // kept out of the hot loop
        const value_reference vr = v.vr;
        const std::span<const value_reference> vrs(&vr, 1);
        switch (v.type) {
        case var_type::binary: // FMI 3.0 only: the reader makes none for FMI 2.0
            throw error(errc::usage, name_ + "." + v.name + ": FMI 2.0 has no Binary variables");
        case var_type::real: {
            fmi2Real x = 0;
            log_.call = "fmi2GetReal";
            call_get("fmi2GetReal", fn_.getReal(component_, &vr, 1, &x), vrs, [&] { return format_real(x); });
            out = x;
            break;
        }
        case var_type::integer:
        case var_type::enumeration: {
            fmi2Integer x = 0;
            log_.call = "fmi2GetInteger";
            call_get("fmi2GetInteger", fn_.getInteger(component_, &vr, 1, &x), vrs,
                     [&] { return std::to_string(x); });
            out = static_cast<int>(x);
            break;
        }
        case var_type::boolean: {
            fmi2Boolean x = fmi2False;
            log_.call = "fmi2GetBoolean";
            call_get("fmi2GetBoolean", fn_.getBoolean(component_, &vr, 1, &x), vrs,
                     [&] { return std::string(x ? "fmi2True" : "fmi2False"); });
            out = x != fmi2False;
            break;
        }
        case var_type::string: {
            fmi2String x = nullptr;
            log_.call = "fmi2GetString";
            const fmi2Status s = fn_.getString(component_, &vr, 1, &x);
            std::string copy = x != nullptr ? x : "";
            call_get("fmi2GetString", s, vrs, [&] { return "\"" + copy + "\""; });
            out = std::move(copy);
            break;
        }
        }
    }

    [[gnu::noinline]] void set_one(const scalar_variable& v, const value& x) {
        const value_reference vr = v.vr;
        const std::span<const value_reference> vrs(&vr, 1);
        switch (v.type) {
        case var_type::binary: // FMI 3.0 only: the reader makes none for FMI 2.0
            throw error(errc::usage, name_ + "." + v.name + ": FMI 2.0 has no Binary variables");
        case var_type::real: {
            const fmi2Real r = expect_real(x, v);
            log_.call = "fmi2SetReal";
            call_set("fmi2SetReal", fn_.setReal(component_, &vr, 1, &r), vrs, [&] { return format_real(r); });
            break;
        }
        case var_type::integer:
        case var_type::enumeration: {
            const fmi2Integer i = std::get<int>(expect_integer(x, v)); // an FMI 3.0 integer in range
            log_.call = "fmi2SetInteger";
            call_set("fmi2SetInteger", fn_.setInteger(component_, &vr, 1, &i), vrs,
                     [&] { return std::to_string(i); });
            break;
        }
        case var_type::boolean: {
            const fmi2Boolean b = expect<bool>(x, v) ? fmi2True : fmi2False;
            log_.call = "fmi2SetBoolean";
            call_set("fmi2SetBoolean", fn_.setBoolean(component_, &vr, 1, &b), vrs,
                     [&] { return std::string(b ? "fmi2True" : "fmi2False"); });
            break;
        }
        case var_type::string: {
            const std::string& str = expect<std::string>(x, v);
            const fmi2String p = str.c_str();
            log_.call = "fmi2SetString";
            call_set("fmi2SetString", fn_.setString(component_, &vr, 1, &p), vrs,
                     [&] { return "\"" + str + "\""; });
            break;
        }
        }
    }

    // The fast path of every get and set: fmi2OK without tracing returns at once. `values` formats
    // the values for the trace, and is called only when tracing (a transfer sweep must not format
    // numbers nobody reads).
    template <class Values>
    void call_get(const char* fn, fmi2Status s, std::span<const value_reference> vrs, Values&& values) {
        if (!trace_ && s == fmi2OK)
            return;
        traced_get(fn, s, vrs, trace_ ? values() : std::string());
    }
    template <class Values>
    void call_set(const char* fn, fmi2Status s, std::span<const value_reference> vrs, Values&& values) {
        if (!trace_ && s == fmi2OK)
            return;
        traced_set(fn, s, vrs, trace_ ? values() : std::string());
    }
    void traced_get(const char* fn, fmi2Status s, std::span<const value_reference> vrs,
                    const std::string& values) {
        if (trace_)
            trace(std::string(fn) + "(vr=" + join_vrs(vrs) + ", nvr=" + std::to_string(vrs.size()) + ") -> " +
                  fmi2_status_name(s) + " value=[" + values + "]");
        check(s, fn);
    }
    void traced_set(const char* fn, fmi2Status s, std::span<const value_reference> vrs,
                    const std::string& values) {
        if (trace_)
            trace(std::string(fn) + "(vr=" + join_vrs(vrs) + ", nvr=" + std::to_string(vrs.size()) +
                  ", value=[" + values + "]) -> " + fmi2_status_name(s));
        check(s, fn);
    }

    // The one place where fmi2Status becomes an exception, and the state the FMU is then in. fmi2OK
    // returns before any string is made.
    void check(fmi2Status s, const char* fn) {
        if (s == fmi2OK || s == fmi2Warning)
            return;
        const std::string said = log_.last_error.empty() ? std::string() : ": " + log_.last_error;
        log_.last_error.clear();
        switch (s) {
        case fmi2OK:
        case fmi2Warning:
            return;
        case fmi2Discard: // from fmi2DoStep: Step Failed, which still allows fmi2Terminate
            state_ = std::string_view(fn) == "fmi2DoStep" ? state::step_failed : state::error;
            fail(fn, "returned fmi2Discard" + said);
        case fmi2Error:
            state_ = state::error;
            fail(fn, "returned fmi2Error" + said);
        case fmi2Fatal:
            state_ = state::fatal;
            fail(fn, "returned fmi2Fatal" + said);
        case fmi2Pending:
            state_ = state::error;
            fail(fn, "returned fmi2Pending, which is only allowed from fmi2DoStep of an asynchronous FMU");
        }
        state_ = state::error;
        fail(fn, "returned the invalid status " + std::to_string(static_cast<int>(s)));
    }

    const fmi2_functions& fn_;
    // FMI 2.0: the callback struct must outlive the instance.
    const fmi2CallbackFunctions callbacks_{fmu_logger, std::calloc, std::free, nullptr, &log_};
    fmi2Component component_ = nullptr;
    state state_ = state::instantiated;
};

} // namespace

std::unique_ptr<slave> make_fmu_slave(std::shared_ptr<const fmu> f, const std::string& instance_name,
                                      const slave_options& options) {
    FLM_INPUT_CHECK(f != nullptr);
    if (f->description().is_fmi3())
        return detail::make_fmi3_slave(std::move(f), instance_name, options);
    return std::make_unique<fmu_slave>(std::move(f), instance_name, options);
}

} // namespace flm::master
