// The FMI 3.0 co-simulation slave: the only code that sees fmi3Status. It drives an FMU through the
// FMI 3.0 co-simulation states this master uses (Instantiated, Initialization Mode, Step Mode,
// Terminated), with event mode, early return and intermediate update all off, and offers the same
// interface as the FMI 2.0 slave: Float64 variables are the master's Reals, Int32 its Integers.

#include <algorithm>
#include <cfloat>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <vector>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "slave_internal.hpp"

namespace flm::master::detail {

namespace {

void fmi3_logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                 fmi3String message) noexcept {
    auto* ctx = static_cast<log_context*>(env);
    if (ctx == nullptr)
        return;
    try {
        const log_level level = status == fmi3Warning ? log_level::warning
                                : status == fmi3Error || status == fmi3Fatal || status == fmi3Discard
                                    ? log_level::error
                                    : log_level::info;
        log_message(*ctx, level, status == fmi3Error || status == fmi3Fatal, fmi3_status_name(status),
                    nullptr, category, message != nullptr ? message : "(null)");
    } catch (...) {
        // A logger must never throw into the FMU's C code.
    }
}

const char* boolean_name(fmi3Boolean b) {
    return b ? "fmi3True" : "fmi3False";
}

class fmi3_slave final : public slave_common {
public:
    fmi3_slave(std::shared_ptr<const fmu> f, std::string instance_name, const slave_options& options)
        : slave_common(std::move(f), std::move(instance_name), options, "fmi3",
                       "fmi3InstantiateCoSimulation"),
          fn_(fmu_->library3().functions()) {
        // FMI 3.0: the resources folder as a native path with a trailing separator.
        const std::string resources = std::filesystem::absolute(fmu_->root() / "resources").string() + "/";
        const fmi3Boolean logging_on = options.level >= log_level::debug;
        log_.call = "fmi3InstantiateCoSimulation";
        instance_ =
            fn_.instantiateCoSimulation(name_.c_str(), md_.guid.c_str(), resources.c_str(), false, logging_on,
                                        false, false, nullptr, 0, &log_, fmi3_logger, nullptr);
        if (trace_)
            trace(
                "fmi3InstantiateCoSimulation(instanceName=\"" + name_ + "\", instantiationToken=\"" +
                md_.guid + "\", resourcePath=\"" + resources +
                "\", visible=fmi3False, loggingOn=" + boolean_name(logging_on) +
                ", eventModeUsed=fmi3False, earlyReturnAllowed=fmi3False, nRequiredIntermediateVariables=0, "
                "intermediateUpdate=NULL) -> " +
                (instance_ != nullptr ? "instance" : "NULL"));
        if (instance_ == nullptr) // the registration ends in ~slave_common
            throw fmu_error(errc::model_error, name_, "fmi3InstantiateCoSimulation", 0.0,
                            "returned NULL for " + fmu_->file().string() +
                                (log_.last_error.empty() ? std::string() : ": " + log_.last_error));
    }

    // fmi3Terminate only from Step Mode (also after a step that asked to end the simulation); an
    // instance that never reached Step Mode, or that returned fmi3Error, gets fmi3FreeInstance alone;
    // after fmi3Fatal nothing may be called.
    ~fmi3_slave() override {
        if (instance_ != nullptr && state_ != state::fatal) {
            if (state_ == state::step_mode) {
                log_.call = "fmi3Terminate";
                const fmi3Status s = fn_.terminate(instance_);
                if (trace_)
                    trace(std::string("fmi3Terminate() -> ") + fmi3_status_name(s));
            }
            log_.call = "fmi3FreeInstance";
            fn_.freeInstance(instance_);
            if (trace_)
                trace("fmi3FreeInstance()");
        }
    }

    fmi3_slave(const fmi3_slave&) = delete;
    fmi3_slave& operator=(const fmi3_slave&) = delete;

    // FMI 3.0 has no fmi3SetupExperiment: the times go to fmi3EnterInitializationMode.
    void setup_experiment(double start, std::optional<double> stop,
                          std::optional<double> tolerance) override {
        time_ = start;
        stop_ = stop;
        tolerance_ = tolerance;
    }

    void enter_initialization_mode() override {
        log_.call = "fmi3EnterInitializationMode";
        const fmi3Status s =
            fn_.enterInitializationMode(instance_, tolerance_.has_value(), tolerance_.value_or(0.0), time_,
                                        stop_.has_value(), stop_.value_or(0.0));
        if (trace_)
            trace("fmi3EnterInitializationMode(toleranceDefined=" +
                  std::string(boolean_name(tolerance_.has_value())) + ", tolerance=" +
                  format_real(tolerance_.value_or(0.0)) + ", startTime=" + format_real(time_) +
                  ", stopTimeDefined=" + boolean_name(stop_.has_value()) +
                  ", stopTime=" + format_real(stop_.value_or(0.0)) + ") -> " + fmi3_status_name(s));
        check(s, "fmi3EnterInitializationMode");
        state_ = state::initialization;
    }

    void exit_initialization_mode() override {
        log_.call = "fmi3ExitInitializationMode";
        const fmi3Status s = fn_.exitInitializationMode(instance_);
        if (trace_)
            trace(std::string("fmi3ExitInitializationMode() -> ") + fmi3_status_name(s));
        check(s, "fmi3ExitInitializationMode");
        state_ = state::step_mode; // eventModeUsed = false: straight into Step Mode
    }

    // terminateSimulation = true ends the run at the start of this step, as fmi2Discard with
    // fmi2Terminated does for FMI 2.0 (the samples up to t are complete); with fmi3OK or fmi3Warning
    // the FMU is still in Step Mode and gets fmi3Terminate. earlyReturn = true is an error: the
    // instance was made with earlyReturnAllowed = false.
    step_result do_step(double t, double h) override {
        fmi3Boolean event_handling_needed = false, terminate_simulation = false, early_return = false;
        fmi3Float64 last_successful_time = t;
        log_.call = "fmi3DoStep";
        const fmi3Status s = fn_.doStep(instance_, t, h, true, &event_handling_needed, &terminate_simulation,
                                        &early_return, &last_successful_time);
        if (trace_)
            trace("fmi3DoStep(currentCommunicationPoint=" + format_real(t) + ", communicationStepSize=" +
                  format_real(h) + ", noSetFMUStatePriorToCurrentPoint=fmi3True) -> " + fmi3_status_name(s) +
                  " eventHandlingNeeded=" + boolean_name(event_handling_needed) + " terminateSimulation=" +
                  boolean_name(terminate_simulation) + " earlyReturn=" + boolean_name(early_return) +
                  " lastSuccessfulTime=" + format_real(last_successful_time));
        time_ = t;
        if ((s == fmi3OK || s == fmi3Warning || s == fmi3Discard) && terminate_simulation)
            return step_result::terminated; // Discard: Step Mode after a discarded step, Terminate allowed
        check(s, "fmi3DoStep");
        if (early_return) {
            state_ = state::error;
            fail("fmi3DoStep",
                 "returned early (earlyReturn = fmi3True at t=" + format_real(last_successful_time) +
                     "), although the instance was made with earlyReturnAllowed = fmi3False");
        }
        time_ = t + h;
        return step_result::done;
    }

    void terminate() override {
        if (state_ != state::step_mode)
            return;
        log_.call = "fmi3Terminate";
        const fmi3Status s = fn_.terminate(instance_);
        if (trace_)
            trace(std::string("fmi3Terminate() -> ") + fmi3_status_name(s));
        state_ = state::terminated;
        check(s, "fmi3Terminate");
    }

    // Float64 variables without tracing go to the FMU in one call, as the FMI 2.0 slave does.
    void get(std::span<const std::size_t> indices, std::span<value> out) override {
        FLM_INPUT_CHECK(indices.size() == out.size());
        if (gather_reals(indices)) {
            real_scratch_.resize(indices.size());
            log_.call = "fmi3GetFloat64";
            check(fn_.getFloat64(instance_, vr_scratch_.data(), vr_scratch_.size(), real_scratch_.data(),
                                 real_scratch_.size()),
                  "fmi3GetFloat64");
            for (std::size_t k = 0; k < indices.size(); ++k)
                out[k] = real_scratch_[k];
            return;
        }
        got_.clear(); // arrays are read once per call, and anew at each call
        for (std::size_t k = 0; k < indices.size(); ++k) {
            FLM_INPUT_CHECK(indices[k] < md_.variables.size());
            const scalar_variable& v = md_.variables[indices[k]];
            if (!v.dimensions.empty())
                out[k] = element_of(got_, indices[k], [&](std::size_t first) { return get_array(first); });
            else
                get_one(v, out[k]);
        }
    }

    void set(std::span<const std::size_t> indices, std::span<const value> values) override {
        FLM_INPUT_CHECK(indices.size() == values.size());
        if (gather_reals(indices)) {
            if (gather_real_values(values)) {
                log_.call = "fmi3SetFloat64";
                check(fn_.setFloat64(instance_, vr_scratch_.data(), vr_scratch_.size(), real_scratch_.data(),
                                     real_scratch_.size()),
                      "fmi3SetFloat64");
                return;
            }
        }
        changed_.clear();
        for (std::size_t k = 0; k < indices.size(); ++k) {
            FLM_INPUT_CHECK(indices[k] < md_.variables.size());
            const scalar_variable& v = md_.variables[indices[k]];
            if (v.structural)
                throw error(
                    errc::invalid_connection,
                    name_ + "." + v.name +
                        ": a structural parameter cannot be set: that needs FMI 3.0 Configuration Mode, "
                        "which flm-cosim does not use (the arrays it sizes keep the size of its start "
                        "value)");
            if (v.dimensions.empty()) {
                set_one(v, values[k]);
                continue;
            }
            // An array element: the array's copy changes, and the array is sent whole below.
            element_of(sent_, indices[k], [&](std::size_t first) { return last_sent(first); }) = values[k];
            if (std::find(changed_.begin(), changed_.end(), indices[k] - v.element) == changed_.end())
                changed_.push_back(indices[k] - v.element);
        }
        for (const std::size_t first : changed_)
            set_array(first, sent_.find(md_.variables[first].vr)->second);
    }

private:
    enum class state { instantiated, initialization, step_mode, terminated, error, fatal };

    // FMI 3.0 arrays. A get or set carries all elements of each value reference (nValues = the
    // array's size, row-major), while the master's variables are the elements: a get reads each
    // array it needs once, and a set changes this instance's copy of the array and sends it whole.
    using arrays = std::map<value_reference, std::vector<value>>;

    /// The element `index` (0-based variable index) in `cache`, filling its array with
    /// `fetch(first element index)` when it is not there.
    template <class Fetch> value& element_of(arrays& cache, std::size_t index, Fetch&& fetch) {
        const scalar_variable& v = md_.variables[index];
        auto it = cache.find(v.vr);
        if (it == cache.end())
            it = cache.emplace(v.vr, fetch(index - v.element)).first;
        FLM_INPUT_CHECK(v.element < it->second.size());
        return it->second[v.element];
    }

    /// What the array starting at `first` holds before the master's first set of it: its start
    /// values (the FMU's own before Initialization Mode), else what the FMU says it holds.
    std::vector<value> last_sent(std::size_t first) {
        const auto n = static_cast<std::size_t>(md_.variables[first].array_size());
        FLM_INPUT_CHECK(first + n <= md_.variables.size());
        const bool all_start = std::all_of(md_.variables.begin() + static_cast<std::ptrdiff_t>(first),
                                           md_.variables.begin() + static_cast<std::ptrdiff_t>(first + n),
                                           [](const scalar_variable& e) { return e.start.has_value(); });
        if (!all_start && state_ != state::instantiated)
            return get_array(first);
        std::vector<value> out;
        out.reserve(n);
        for (std::size_t j = 0; j < n; ++j)
            out.push_back(md_.variables[first + j].start.value_or(zero_of(md_.variables[first + j])));
        return out;
    }

    static value zero_of(const scalar_variable& v) {
        switch (v.type) {
        case var_type::real:
            return v.number == number_type::float32 ? value(0.0f) : value(0.0);
        case var_type::integer:
        case var_type::enumeration:
            return *integer_as(value(0), v.number);
        case var_type::boolean:
            return false;
        case var_type::string:
            return std::string();
        case var_type::binary:
            return binary_value();
        }
        return 0.0;
    }

    /// The values, in order, for a trace line.
    static std::string joined(const std::vector<value>& xs) {
        std::string out;
        for (std::size_t j = 0; j < xs.size(); ++j)
            out.append(j == 0 ? "" : ", ").append(to_string(xs[j]));
        return out;
    }

    /// fmi3Get<T> of one array (nValues = its size), as the master's values.
    template <class T, class F>
    std::vector<value> get_values(const char* fn, F* getter, fmi3ValueReference vr, std::size_t n) {
        std::unique_ptr<T[]> x(new T[n]());
        log_.call = fn;
        const fmi3Status s = getter(instance_, &vr, 1, x.get(), n);
        std::vector<value> out;
        out.reserve(n);
        for (std::size_t j = 0; j < n; ++j)
            out.push_back(as_value(x[j]));
        call(fn, s, vr, [&] { return joined(out); });
        return out;
    }

    std::vector<value> get_array(std::size_t first) {
        const scalar_variable& v = md_.variables[first];
        const fmi3ValueReference vr = v.vr;
        const auto n = static_cast<std::size_t>(v.array_size());
        switch (v.number) {
        case number_type::float32:
            return get_values<fmi3Float32>("fmi3GetFloat32", fn_.getFloat32, vr, n);
        case number_type::int8:
            return get_values<fmi3Int8>("fmi3GetInt8", fn_.getInt8, vr, n);
        case number_type::uint8:
            return get_values<fmi3UInt8>("fmi3GetUInt8", fn_.getUInt8, vr, n);
        case number_type::int16:
            return get_values<fmi3Int16>("fmi3GetInt16", fn_.getInt16, vr, n);
        case number_type::uint16:
            return get_values<fmi3UInt16>("fmi3GetUInt16", fn_.getUInt16, vr, n);
        case number_type::uint32:
            return get_values<fmi3UInt32>("fmi3GetUInt32", fn_.getUInt32, vr, n);
        case number_type::int64:
            return get_values<fmi3Int64>("fmi3GetInt64", fn_.getInt64, vr, n);
        case number_type::uint64:
            return get_values<fmi3UInt64>("fmi3GetUInt64", fn_.getUInt64, vr, n);
        case number_type::native:
            break;
        }
        switch (v.type) {
        case var_type::real:
            return get_values<fmi3Float64>("fmi3GetFloat64", fn_.getFloat64, vr, n);
        case var_type::integer:
        case var_type::enumeration:
            return get_values<fmi3Int32>("fmi3GetInt32", fn_.getInt32, vr, n);
        case var_type::boolean:
            return get_values<fmi3Boolean>("fmi3GetBoolean", fn_.getBoolean, vr, n);
        case var_type::string: {
            std::unique_ptr<fmi3String[]> x(new fmi3String[n]());
            log_.call = "fmi3GetString";
            const fmi3Status s = fn_.getString(instance_, &vr, 1, x.get(), n);
            std::vector<value> out;
            out.reserve(n);
            for (std::size_t j = 0; j < n; ++j)
                out.emplace_back(std::string(x[j] != nullptr ? x[j] : ""));
            call("fmi3GetString", s, vr, [&] { return joined(out); });
            return out;
        }
        case var_type::binary: { // the FMU's bytes, copied before the next call may move them
            std::unique_ptr<size_t[]> sizes(new size_t[n]());
            std::unique_ptr<fmi3Binary[]> bytes(new fmi3Binary[n]());
            log_.call = "fmi3GetBinary";
            const fmi3Status s = fn_.getBinary(instance_, &vr, 1, sizes.get(), bytes.get(), n);
            std::vector<value> out;
            out.reserve(n);
            const bool ok = s == fmi3OK || s == fmi3Warning;
            for (std::size_t j = 0; j < n; ++j) {
                if (ok && bytes[j] == nullptr && sizes[j] != 0) {
                    state_ = state::error;
                    fail("fmi3GetBinary", "returned NULL for " + std::to_string(sizes[j]) + " bytes");
                }
                binary_value copy;
                if (ok && bytes[j] != nullptr)
                    copy.assign(bytes[j], bytes[j] + sizes[j]);
                out.emplace_back(std::move(copy));
            }
            call("fmi3GetBinary", s, vr, [&] { return joined(out); });
            return out;
        }
        }
        return {};
    }

    /// fmi3Set<T> of one array: `convert` makes each element's C value (and checks it).
    template <class T, class F, class Convert>
    void set_values(const char* fn, F* setter, std::size_t first, const std::vector<value>& xs,
                    Convert&& convert) {
        const std::size_t n = xs.size();
        std::unique_ptr<T[]> c(new T[n]());
        for (std::size_t j = 0; j < n; ++j)
            c[j] = static_cast<T>(convert(xs[j], md_.variables[first + j])); // in range: checked
        const fmi3ValueReference vr = md_.variables[first].vr;
        log_.call = fn;
        call(fn, setter(instance_, &vr, 1, c.get(), n), vr, [&] { return joined(xs); });
    }

    void set_array(std::size_t first, const std::vector<value>& xs) {
        const scalar_variable& v = md_.variables[first];
        const auto as_int = [this](const value& x, const scalar_variable& e) {
            return std::get<int>(expect_integer(x, e));
        };
        switch (v.number) {
        case number_type::float32:
            set_values<fmi3Float32>(
                "fmi3SetFloat32", fn_.setFloat32, first, xs,
                [this](const value& x, const scalar_variable& e) { return to_float32(x, e); });
            return;
        case number_type::int8:
            set_values<fmi3Int8>("fmi3SetInt8", fn_.setInt8, first, xs, as_int);
            return;
        case number_type::uint8:
            set_values<fmi3UInt8>("fmi3SetUInt8", fn_.setUInt8, first, xs, as_int);
            return;
        case number_type::int16:
            set_values<fmi3Int16>("fmi3SetInt16", fn_.setInt16, first, xs, as_int);
            return;
        case number_type::uint16:
            set_values<fmi3UInt16>("fmi3SetUInt16", fn_.setUInt16, first, xs, as_int);
            return;
        case number_type::uint32:
            set_values<fmi3UInt32>(
                "fmi3SetUInt32", fn_.setUInt32, first, xs, [this](const value& x, const scalar_variable& e) {
                    return static_cast<fmi3UInt32>(std::get<std::int64_t>(expect_integer(x, e)));
                });
            return;
        case number_type::int64:
            set_values<fmi3Int64>("fmi3SetInt64", fn_.setInt64, first, xs,
                                  [this](const value& x, const scalar_variable& e) {
                                      return std::get<std::int64_t>(expect_integer(x, e));
                                  });
            return;
        case number_type::uint64:
            set_values<fmi3UInt64>("fmi3SetUInt64", fn_.setUInt64, first, xs,
                                   [this](const value& x, const scalar_variable& e) {
                                       return std::get<std::uint64_t>(expect_integer(x, e));
                                   });
            return;
        case number_type::native:
            break;
        }
        switch (v.type) {
        case var_type::real:
            set_values<fmi3Float64>(
                "fmi3SetFloat64", fn_.setFloat64, first, xs,
                [this](const value& x, const scalar_variable& e) { return expect_real(x, e); });
            return;
        case var_type::integer:
        case var_type::enumeration:
            set_values<fmi3Int32>("fmi3SetInt32", fn_.setInt32, first, xs, as_int);
            return;
        case var_type::boolean:
            set_values<fmi3Boolean>(
                "fmi3SetBoolean", fn_.setBoolean, first, xs,
                [this](const value& x, const scalar_variable& e) { return expect<bool>(x, e); });
            return;
        case var_type::string:
            set_values<fmi3String>("fmi3SetString", fn_.setString, first, xs,
                                   [this](const value& x, const scalar_variable& e) {
                                       return expect<std::string>(x, e).c_str(); // xs outlives the call
                                   });
            return;
        case var_type::binary: {
            const std::size_t n = xs.size();
            std::unique_ptr<size_t[]> sizes(new size_t[n]());
            std::unique_ptr<fmi3Binary[]> bytes(new fmi3Binary[n]());
            for (std::size_t j = 0; j < n; ++j) {
                const binary_value& b = expect<binary_value>(xs[j], md_.variables[first + j]);
                sizes[j] = b.size();
                bytes[j] = b.data();
            }
            const fmi3ValueReference vr = v.vr;
            log_.call = "fmi3SetBinary";
            call("fmi3SetBinary", fn_.setBinary(instance_, &vr, 1, sizes.get(), bytes.get(), n), vr,
                 [&] { return joined(xs); });
            return;
        }
        }
    }

    /// A value as a Float32 (the nearest float), or the error of a value beyond its range.
    float to_float32(const value& x, const scalar_variable& v) const {
        const std::optional<float> f = float32_of(x);
        if (!f) {
            (void)expect_real(x, v); // throws for a value that is no number
            throw error(errc::invalid_connection, name_ + "." + v.name + ": value " + to_string(x) +
                                                      " is outside the range of Float32 (+-" +
                                                      format_float32(FLT_MAX) + ")");
        }
        return *f;
    }

    /// fmi3Get<T> of one variable (a scalar: nValues = 1), traced as its value.
    template <class T, class F> T get_scalar(const char* fn, F* getter, fmi3ValueReference vr) {
        T x{};
        log_.call = fn;
        call(fn, getter(instance_, &vr, 1, &x, 1), vr, [&] { return to_string(as_value(x)); });
        return x;
    }
    /// fmi3Set<T> of one variable.
    template <class T, class F> void set_scalar(const char* fn, F* setter, fmi3ValueReference vr, T x) {
        log_.call = fn;
        call(fn, setter(instance_, &vr, 1, &x, 1), vr, [&] { return to_string(as_value(x)); });
    }
    /// A C value as the master's value of its type (integer_as's representation).
    static value as_value(fmi3Float32 x) { return x; }
    static value as_value(fmi3Float64 x) { return x; }
    static value as_value(fmi3UInt64 x) { return x; }
    static value as_value(fmi3Int64 x) { return x; }
    static value as_value(fmi3UInt32 x) { return static_cast<std::int64_t>(x); }
    static value as_value(fmi3Boolean x) { return x; }
    template <class T> static value as_value(T x) { return static_cast<int>(x); } // 8 to 32 bits

    // FMI 3.0 Float32 and the integers other than Int32.
    void get_number(const scalar_variable& v, value& out) {
        const fmi3ValueReference vr = v.vr;
        switch (v.number) {
        case number_type::float32:
            out = get_scalar<fmi3Float32>("fmi3GetFloat32", fn_.getFloat32, vr);
            return;
        case number_type::int8:
            out = as_value(get_scalar<fmi3Int8>("fmi3GetInt8", fn_.getInt8, vr));
            return;
        case number_type::uint8:
            out = as_value(get_scalar<fmi3UInt8>("fmi3GetUInt8", fn_.getUInt8, vr));
            return;
        case number_type::int16:
            out = as_value(get_scalar<fmi3Int16>("fmi3GetInt16", fn_.getInt16, vr));
            return;
        case number_type::uint16:
            out = as_value(get_scalar<fmi3UInt16>("fmi3GetUInt16", fn_.getUInt16, vr));
            return;
        case number_type::uint32:
            out = as_value(get_scalar<fmi3UInt32>("fmi3GetUInt32", fn_.getUInt32, vr));
            return;
        case number_type::int64:
            out = get_scalar<fmi3Int64>("fmi3GetInt64", fn_.getInt64, vr);
            return;
        case number_type::uint64:
            out = get_scalar<fmi3UInt64>("fmi3GetUInt64", fn_.getUInt64, vr);
            return;
        case number_type::native:
            break;
        }
    }

    void set_number(const scalar_variable& v, const value& x) {
        const fmi3ValueReference vr = v.vr;
        if (v.number == number_type::float32) {
            set_scalar<fmi3Float32>("fmi3SetFloat32", fn_.setFloat32, vr, to_float32(x, v));
            return;
        }
        const value in = expect_integer(x, v); // in the width's range: the casts below are exact
        const auto i = [&in] {
            return std::get<int>(in);
        };
        switch (v.number) {
        case number_type::int8:
            set_scalar("fmi3SetInt8", fn_.setInt8, vr, static_cast<fmi3Int8>(i()));
            return;
        case number_type::uint8:
            set_scalar("fmi3SetUInt8", fn_.setUInt8, vr, static_cast<fmi3UInt8>(i()));
            return;
        case number_type::int16:
            set_scalar("fmi3SetInt16", fn_.setInt16, vr, static_cast<fmi3Int16>(i()));
            return;
        case number_type::uint16:
            set_scalar("fmi3SetUInt16", fn_.setUInt16, vr, static_cast<fmi3UInt16>(i()));
            return;
        case number_type::uint32:
            set_scalar("fmi3SetUInt32", fn_.setUInt32, vr,
                       static_cast<fmi3UInt32>(std::get<std::int64_t>(in)));
            return;
        case number_type::int64:
            set_scalar("fmi3SetInt64", fn_.setInt64, vr, std::get<std::int64_t>(in));
            return;
        case number_type::uint64:
            set_scalar("fmi3SetUInt64", fn_.setUInt64, vr, std::get<std::uint64_t>(in));
            return;
        case number_type::native:
        case number_type::float32:
            break;
        }
    }

    void get_one(const scalar_variable& v, value& out) {
        const fmi3ValueReference vr = v.vr;
        if (v.number != number_type::native) {
            get_number(v, out);
            return;
        }
        switch (v.type) {
        case var_type::real: {
            fmi3Float64 x = 0;
            call("fmi3GetFloat64", fn_.getFloat64(instance_, &vr, 1, &x, 1), vr,
                 [&] { return format_real(x); });
            out = x;
            break;
        }
        case var_type::integer:
        case var_type::enumeration: { // the reader maps no FMI 3.0 type to enumeration
            fmi3Int32 x = 0;
            call("fmi3GetInt32", fn_.getInt32(instance_, &vr, 1, &x, 1), vr,
                 [&] { return std::to_string(x); });
            out = static_cast<int>(x);
            break;
        }
        case var_type::boolean: {
            fmi3Boolean x = false;
            call("fmi3GetBoolean", fn_.getBoolean(instance_, &vr, 1, &x, 1), vr,
                 [&] { return std::string(boolean_name(x)); });
            out = x;
            break;
        }
        case var_type::string: {
            fmi3String x = nullptr;
            log_.call = "fmi3GetString";
            const fmi3Status s = fn_.getString(instance_, &vr, 1, &x, 1);
            std::string copy = x != nullptr ? x : "";
            call("fmi3GetString", s, vr, [&] { return "\"" + copy + "\""; });
            out = std::move(copy);
            break;
        }
        case var_type::binary: { // the FMU's bytes, copied before the next call may move them
            size_t size = 0;
            fmi3Binary bytes = nullptr;
            log_.call = "fmi3GetBinary";
            const fmi3Status s = fn_.getBinary(instance_, &vr, 1, &size, &bytes, 1);
            binary_value copy;
            if ((s == fmi3OK || s == fmi3Warning) && bytes == nullptr && size != 0) {
                state_ = state::error;
                fail("fmi3GetBinary", "returned NULL for " + std::to_string(size) + " bytes");
            }
            if (bytes != nullptr && (s == fmi3OK || s == fmi3Warning))
                copy.assign(bytes, bytes + size);
            call("fmi3GetBinary", s, vr, [&] { return to_hex(copy); });
            out = std::move(copy);
            break;
        }
        }
    }

    void set_one(const scalar_variable& v, const value& x) {
        const fmi3ValueReference vr = v.vr;
        if (v.number != number_type::native) {
            set_number(v, x);
            return;
        }
        switch (v.type) {
        case var_type::real: {
            const fmi3Float64 r = expect_real(x, v);
            call("fmi3SetFloat64", fn_.setFloat64(instance_, &vr, 1, &r, 1), vr,
                 [&] { return format_real(r); });
            break;
        }
        case var_type::integer:
        case var_type::enumeration: {
            const fmi3Int32 i = std::get<int>(expect_integer(x, v));
            call("fmi3SetInt32", fn_.setInt32(instance_, &vr, 1, &i, 1), vr,
                 [&] { return std::to_string(i); });
            break;
        }
        case var_type::boolean: {
            const fmi3Boolean b = expect<bool>(x, v);
            call("fmi3SetBoolean", fn_.setBoolean(instance_, &vr, 1, &b, 1), vr,
                 [&] { return std::string(boolean_name(b)); });
            break;
        }
        case var_type::string: {
            const std::string& str = expect<std::string>(x, v);
            const fmi3String p = str.c_str();
            call("fmi3SetString", fn_.setString(instance_, &vr, 1, &p, 1), vr,
                 [&] { return "\"" + str + "\""; });
            break;
        }
        case var_type::binary: {
            const binary_value& bytes = expect<binary_value>(x, v);
            const size_t size = bytes.size();
            const fmi3Binary p = bytes.data();
            log_.call = "fmi3SetBinary";
            call("fmi3SetBinary", fn_.setBinary(instance_, &vr, 1, &size, &p, 1), vr,
                 [&] { return to_hex(bytes); });
            break;
        }
        }
    }

    /// One get or set of one variable: traced when asked (`values` formats the value, only then),
    /// then checked. Arguments are evaluated before the call, so log_.call names it afterwards.
    template <class Values> void call(const char* fn, fmi3Status s, fmi3ValueReference vr, Values&& values) {
        if (!trace_ && s == fmi3OK)
            return;
        if (trace_)
            trace(std::string(fn) + "(vr=[" + std::to_string(vr) + "], nvr=1) -> " + fmi3_status_name(s) +
                  " value=[" + values() + "]");
        check(s, fn);
    }

    // The one place where fmi3Status becomes an exception, and the state the FMU is then in.
    void check(fmi3Status s, const char* fn) {
        if (s == fmi3OK || s == fmi3Warning)
            return;
        const std::string said = log_.last_error.empty() ? std::string() : ": " + log_.last_error;
        log_.last_error.clear();
        switch (s) {
        case fmi3OK:
        case fmi3Warning:
            return;
        case fmi3Discard: // from fmi3DoStep: still Step Mode, which allows fmi3Terminate
            if (std::string_view(fn) != "fmi3DoStep")
                state_ = state::error;
            fail(fn, "returned fmi3Discard" + said);
        case fmi3Error:
            state_ = state::error;
            fail(fn, "returned fmi3Error" + said);
        case fmi3Fatal:
            state_ = state::fatal;
            fail(fn, "returned fmi3Fatal" + said);
        }
        state_ = state::error;
        fail(fn, "returned the invalid status " + std::to_string(static_cast<int>(s)));
    }

    const fmi3_functions& fn_;
    fmi3Instance instance_ = nullptr;
    state state_ = state::instantiated;
    std::optional<double> stop_, tolerance_;
    arrays got_;  ///< the arrays read by the current get
    arrays sent_; ///< each array's values as last sent (or its start values before the first set)
    std::vector<std::size_t> changed_; ///< the first elements of the arrays the current set changes
};

} // namespace

std::unique_ptr<slave> make_fmi3_slave(std::shared_ptr<const fmu> f, const std::string& instance_name,
                                       const slave_options& options) {
    return std::make_unique<fmi3_slave>(std::move(f), instance_name, options);
}

} // namespace flm::master::detail
