#include "instance.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <new>
#include <span>
#include <string>
#include <variant>

#include "flm/fmu/guid.hpp"
#include "flm/fmu/number_format.hpp"

namespace flm::fmu::detail {
namespace {

constexpr std::uint64_t state_magic = 0x464c4d5354415445ULL; // "FLMSTATE"
constexpr std::uint32_t state_format_version = 1;

// FMI gives no tolerance for communication points; Reference-FMUs compare with a relative one.
// Ours: 1e-9 max(1, |t|), and within it the importer's value is taken.
bool close_to(double a, double b) {
    return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b));
}

std::string vr_text(unsigned vr) {
    return "value reference " + std::to_string(vr);
}

bool is_blank(const char* s) {
    for (; *s != '\0'; ++s) {
        if (std::isspace(static_cast<unsigned char>(*s)) == 0)
            return false;
    }
    return true;
}

/// This binary's instance tags, one per standard, from the GUIDs of a default-constructed model
/// (computed once per process; immutable afterwards).
std::uint64_t binary_tag(fmi_standard standard) {
    static const std::array<std::uint64_t, 2> tags = [] {
        const model_info info = describe_model();
        const auto m = create_model(model_context{});
        return std::array<std::uint64_t, 2>{
            instance_tag(interface_guid(info, m->variables(), fmi_standard::fmi2)),
            instance_tag(interface_guid(info, m->variables(), fmi_standard::fmi3))};
    }();
    return tags[standard == fmi_standard::fmi2 ? 0 : 1];
}

// The setters' rules on one value, shared with the FMU-state restore: a description of what is
// wrong ("'K' = nan is not finite"), or nothing.
std::optional<std::string> real_problem(const variable& v, double x) {
    const auto& s = v.spec;
    if (!std::isfinite(x))
        return "'" + s.name + "' = " + format_double(x) + " is not finite";
    if ((s.min && x < *s.min) || (s.max && x > *s.max)) {
        return "'" + s.name + "' = " + format_double(x) + " is outside [" +
               (s.min ? format_double(*s.min) : "-inf") + ", " + (s.max ? format_double(*s.max) : "inf") +
               "]";
    }
    return std::nullopt;
}
std::optional<std::string> integer_problem(const variable& v, int x) {
    const auto& s = v.spec;
    if ((s.min && x < *s.min) || (s.max && x > *s.max))
        return "'" + s.name + "' = " + std::to_string(x) + " is out of range";
    return std::nullopt;
}
/// Booleans arrive as int (fmi2Boolean), as a byte (fmi3Boolean) or as u32 (an FMU state).
std::optional<std::string> boolean_problem(const variable& v, long long x) {
    if (x != 0 && x != 1)
        return "'" + v.spec.name + "' = " + std::to_string(x) + " is neither true (1) nor false (0)";
    return std::nullopt;
}

using stored_value = std::variant<double, int, bool, std::string>;

/// The framework's part of an FMU-state payload, read and checked before anything is changed.
struct framework_state {
    std::uint32_t phase = 0;
    double start = 0.0;
    bool has_stop = false;
    double stop = 0.0;
    bool has_tol = false;
    double tol = 0.0;
    double time = 0.0;
    double next = 0.0;
    std::uint32_t last = 0;
    std::vector<stored_value> values;
    std::size_t model_part = 0; ///< offset of the model's own internal state
};

bool read_flag(state_reader& r) {
    const std::uint32_t f = r.get_u32();
    if (f > 1U)
        throw error("FMU state holds an invalid flag " + std::to_string(f));
    return f != 0;
}

/// Reads the framework's part of `payload` for `entries`; with `check`, every value must pass
/// the setters' rules and the experiment must be one fmi2SetupExperiment/fmi3EnterInitializationMode accepts.
framework_state read_framework_state(const std::vector<char>& payload, const std::vector<variable>& entries,
                                     bool check) {
    state_reader r(payload);
    framework_state st;
    st.phase = r.get_u32();
    const phase_mask valid = all_but_fatal | fatal_state;
    if (st.phase == 0 || (st.phase & (st.phase - 1)) != 0 || (st.phase & valid) != st.phase)
        throw error("FMU state holds an invalid call state");
    st.start = r.get_double();
    st.has_stop = read_flag(r);
    st.stop = r.get_double();
    st.has_tol = read_flag(r);
    st.tol = r.get_double();
    st.time = r.get_double();
    st.next = r.get_double();
    st.last = r.get_u32();
    if (st.last > static_cast<std::uint32_t>(status::fatal))
        throw error("FMU state holds an invalid step status");
    if (check) {
        if (!std::isfinite(st.start) || !std::isfinite(st.time) || !std::isfinite(st.next) ||
            (st.has_stop && (!std::isfinite(st.stop) || st.stop < st.start)) ||
            (st.has_tol && (!std::isfinite(st.tol) || st.tol <= 0.0))) {
            throw error(
                "FMU state holds a start, stop or current time or a tolerance that is not finite, or a "
                "stop time before the start time, or a tolerance that is not positive");
        }
    }
    if (r.get_u64() != entries.size())
        throw error("FMU state was saved by a model with other variables");
    st.values.reserve(entries.size());
    for (const auto& v : entries) {
        std::optional<std::string> problem;
        switch (v.ref.index()) {
        case 0: {
            const double x = r.get_double();
            problem = check ? real_problem(v, x) : std::nullopt;
            st.values.emplace_back(x);
            break;
        }
        case 1: {
            const int x = static_cast<int>(r.get_u32());
            problem = check ? integer_problem(v, x) : std::nullopt;
            st.values.emplace_back(x);
            break;
        }
        case 2: {
            const std::uint32_t x = r.get_u32();
            problem = check ? boolean_problem(v, x) : std::nullopt;
            st.values.emplace_back(x != 0);
            break;
        }
        default: {
            std::string x = r.get_string();
            if (check && x.find('\0') != std::string::npos)
                problem = "'" + v.spec.name + "' holds a NUL character, which no C string can set";
            st.values.emplace_back(std::move(x));
            break;
        }
        }
        if (problem)
            throw error("the FMU state sets " + *problem + " (restored values follow the setters' rules)");
    }
    st.model_part = payload.size() - r.remaining();
    return st;
}

} // namespace

instance::instance(instance_request request, model_info info)
    : tag_(0), standard_(request.standard), name_(request.name), log_(std::move(request.log)),
      info_(std::move(info)), resource_dir_(std::move(request.resource_dir)) {
    for (const auto& c : framework_log_categories())
        categories_.push_back(c.name);
    for (const auto& c : info_.extra_log_categories)
        categories_.push_back(c.name);
    // loggingOn sets every category; fmi2SetDebugLogging/fmi3SetDebugLogging then change them one by one.
    enabled_.assign(categories_.size(), request.logging_on);
}

instance::~instance() {
    tag_ = 0;
}

instance* instance::from(void* handle, fmi_standard standard) noexcept {
    if (handle == nullptr)
        return nullptr;
    try {
        const std::uint64_t expected = binary_tag(standard);
        auto* self = static_cast<instance*>(handle);
        return self->tag_ == expected ? self : nullptr;
    } catch (...) {
        return nullptr; // this binary cannot even describe its model: no handle is ours
    }
}

void instance::make_model() {
    model_context ctx;
    ctx.resource_dir = resource_dir_;
    ctx.log = [this](log_level level, std::string_view category, std::string_view text) {
        const status s = level == log_level::error     ? status::error
                         : level == log_level::warning ? status::warning
                                                       : status::ok;
        log(s, category, text);
    };
    model_ = create_model(std::move(ctx));
    model_->variables().validate();
    time_variable_.reset();
    if (standard_ == fmi_standard::fmi3) {
        if (auto spec = implicit_time(model_->variables()))
            time_variable_ = variable{std::move(*spec), &time_};
    }
}

void instance::refuse_instantiation(const instance_request& request, const std::string& why) noexcept {
    if (!request.log)
        return;
    try {
        const std::string text = std::string(request.function) + ": " + why;
        request.log(status::error, "logStatusError", text.c_str());
    } catch (...) {
        request.log(status::error, "logStatusError", "instantiation refused (message lost: out of memory)");
    }
}

instance* instance::create(const instance_request& request) noexcept {
    try {
        if (request.name == nullptr || is_blank(request.name)) {
            refuse_instantiation(request, "instanceName is NULL, empty or blank");
            return nullptr;
        }
        const std::string token = request.token != nullptr ? request.token : "(NULL)";
        const bool token_given = request.token != nullptr;
        model_info info = describe_model();
        auto self = std::unique_ptr<instance>(new instance(request, std::move(info)));
        self->make_model();
        self->guid_ = interface_guid(self->info_, self->model_->variables(), self->standard_);
        if (!token_given || self->guid_ != token) {
            const bool v2 = self->standard_ == fmi_standard::fmi2;
            const fmi_standard other = v2 ? fmi_standard::fmi3 : fmi_standard::fmi2;
            const bool is_other = interface_guid(self->info_, self->model_->variables(), other) == token;
            refuse_instantiation(
                request,
                std::string(v2 ? "GUID " : "instantiationToken ") + token + " does not match this binary's " +
                    self->guid_ +
                    (is_other ? std::string(" (it is this FMU's FMI ") + std::string(version_text(other)) +
                                    " token: use the modelDescription.xml of FMI " +
                                    std::string(version_text(self->standard_)) + ")"
                              : " (modelDescription.xml and binary from different builds?)"));
            return nullptr;
        }
        self->tag_ = instance_tag(self->guid_);
        return self.release();
    } catch (const std::exception& e) {
        refuse_instantiation(request, e.what());
    } catch (...) {
        refuse_instantiation(request, "unknown exception");
    }
    return nullptr;
}

bool instance::category_enabled(std::string_view category) const noexcept {
    for (std::size_t i = 0; i < categories_.size(); ++i) {
        if (categories_[i] == category)
            return enabled_[i];
    }
    return false; // not declared in <LogCategories>: only errors get through
}

void instance::log(status s, std::string_view category, std::string_view text) noexcept {
    if (!log_)
        return;
    const bool always = s == status::error || s == status::fatal;
    if (!always && !category_enabled(category))
        return;
    try {
        const std::string cat(category);
        const std::string msg(text);
        log_(s, cat.c_str(), msg.c_str());
    } catch (...) {
        log_(s, "logStatusError", "(message lost: out of memory)");
    }
}

void instance::log_call(const char* fn) noexcept {
    if (category_enabled("logCalls"))
        log(status::ok, "logCalls", fn);
}

status instance::refuse(const char* fn) noexcept {
    try {
        log(status::error, "logStatusError",
            std::string(fn) + ": not allowed in state " + phase_name(standard_, phase_) +
                (standard_ == fmi_standard::fmi2 ? " (FMI 2.0 section 4.2.4)"
                                                 : " (FMI 3.0 co-simulation state machine)"));
    } catch (...) {
    }
    if (phase_ != fatal_state)
        phase_ = error_state;
    return status::error;
}

status instance::fail(const char* fn, const std::exception_ptr& e) noexcept {
    status s = status::error;
    std::string what = "unknown exception";
    try {
        std::rethrow_exception(e);
    } catch (const fatal_error& x) {
        s = status::fatal;
        what = x.what();
    } catch (const discard& x) {
        s = status::discard;
        what = x.what();
    } catch (const std::bad_alloc&) {
        what = "out of memory";
    } catch (const std::exception& x) {
        what = x.what();
    } catch (...) {
    }
    switch (s) {
    case status::fatal:
        phase_ = fatal_state;
        break;
    case status::discard:
        phase_ = step_failed;
        break;
    default:
        phase_ = error_state;
        break;
    }
    try {
        const char* cat = s == status::fatal     ? "logStatusFatal"
                          : s == status::discard ? "logStatusWarning"
                                                 : "logStatusError";
        // The message names the function once: most of the checks already begin with it.
        const std::string prefix = std::string(fn) + ": ";
        log(s == status::discard ? status::warning : s, cat,
            what.rfind(prefix, 0) == 0 ? what : prefix + what);
    } catch (...) {
    }
    return s;
}

std::string_view instance::type_name(var_type t) const {
    return standard_ == fmi_standard::fmi2 ? to_string(t) : fmi3_type_name(t);
}

status instance::set_debug_logging(bool on, std::size_t n, const char* const categories[]) {
    if (n > 0 && categories == nullptr)
        throw error("categories is NULL with nCategories = " + std::to_string(n));
    std::vector<bool> enabled = enabled_;
    if (n == 0) {
        enabled.assign(categories_.size(), on);
    } else {
        for (std::size_t i = 0; i < n; ++i) {
            if (categories[i] == nullptr)
                throw error("category " + std::to_string(i) + " is NULL");
            const auto it = std::find(categories_.begin(), categories_.end(), categories[i]);
            if (it == categories_.end()) {
                throw error(std::string("unknown log category '") + categories[i] +
                            "' (see <LogCategories> in modelDescription.xml)");
            }
            enabled[static_cast<std::size_t>(it - categories_.begin())] = on;
        }
    }
    enabled_ = std::move(enabled);
    return status::ok;
}

status instance::setup_experiment(bool tol_defined, double tol, double start, bool stop_defined,
                                  double stop) {
    if (!std::isfinite(start))
        throw error("startTime is not finite: " + format_double(start));
    if (tol_defined && (!std::isfinite(tol) || tol <= 0.0)) {
        throw error("tolerance must be finite and positive, got " + format_double(tol));
    }
    if (stop_defined && (!std::isfinite(stop) || stop < start)) {
        throw error("stopTime " + format_double(stop) + " is not finite or lies before startTime " +
                    format_double(start));
    }
    start_time_ = start;
    stop_time_ = stop_defined ? std::optional<double>(stop) : std::nullopt;
    tolerance_ = tol_defined ? std::optional<double>(tol) : std::nullopt;
    model_->setup_experiment(start_time_, stop_time_, tolerance_);
    return status::ok;
}

status instance::enter_initialization_mode() {
    model_->initializing_ = true;
    model_->enter_initialization_mode();
    parameters_dirty_ = true;
    phase_ = initialization_mode;
    return status::ok;
}

void instance::refresh() {
    if (parameters_dirty_) {
        model_->update_parameters();
        parameters_dirty_ = false;
        outputs_dirty_ = true;
    }
    if (outputs_dirty_) {
        model_->update_outputs();
        outputs_dirty_ = false;
    }
}

status instance::exit_initialization_mode() {
    refresh();
    model_->initializing_ = false;
    model_->exit_initialization_mode();
    outputs_dirty_ = true;
    refresh();
    time_ = start_time_;
    next_point_ = start_time_;
    phase_ = step_complete;
    return status::ok;
}

status instance::terminate() {
    model_->terminate();
    phase_ = terminated;
    return status::ok;
}

status instance::reset() {
    // A fresh model restores every start value exactly as constructed.
    make_model();
    phase_ = instantiated;
    start_time_ = 0.0;
    stop_time_.reset();
    tolerance_.reset();
    time_ = 0.0;
    next_point_ = 0.0;
    parameters_dirty_ = true;
    outputs_dirty_ = true;
    last_step_status_ = status::ok;
    return status::ok;
}

const variable* instance::find_variable(unsigned vr) const {
    const auto& table = model_->variables();
    const std::size_t i = table.find(vr);
    if (i != variable_table::npos)
        return &table.entries()[i];
    if (time_variable_ && vr == time_variable_->spec.value_reference)
        return &*time_variable_;
    return nullptr;
}

const variable& instance::lookup(const char* fn, unsigned vr, var_type expected) const {
    const variable* v = find_variable(vr);
    if (v == nullptr)
        throw error(std::string(fn) + ": unknown " + vr_text(vr));
    if (v->spec.type != expected) {
        throw error(std::string(fn) + ": " + vr_text(vr) + " ('" + v->spec.name + "') is of type " +
                    std::string(type_name(v->spec.type)) + ", not " + std::string(type_name(expected)));
    }
    return *v;
}

void instance::check_settable(const char* fn, const variable& v) const {
    const auto& s = v.spec;
    // Built only for a refusal: this runs for every value of every fmi2Set call.
    const auto who = [&] {
        return std::string(fn) + ": '" + s.name + "' (" + std::string(to_string(s.causality)) + ", " +
               std::string(to_string(s.variability)) + ")";
    };
    if (s.causality == causality::input)
        return;
    if (s.causality == causality::parameter && s.variability != variability::constant) {
        if (s.variability == variability::tunable || phase_ != step_complete)
            return;
        throw error(who() + " is a fixed parameter and cannot be set after initialisation");
    }
    throw error(who() + " cannot be set: only inputs and parameters can");
}

template <class T, class Read>
status instance::get_values(const char* fn, var_type type, const unsigned vr[], std::size_t nvr, T value[],
                            Read read) {
    if (nvr == 0)
        return status::ok;
    if (vr == nullptr || value == nullptr) {
        throw error(std::string(fn) + ": vr or value is NULL with nvr = " + std::to_string(nvr));
    }
    // In Instantiated (FMI 3.0 only) the getters return the start values: nothing is computed yet.
    if (phase_ != instantiated)
        refresh();
    for (std::size_t k = 0; k < nvr; ++k)
        value[k] = read(lookup(fn, vr[k], type).ref);
    return status::ok;
}

template <class T, class Check, class Write>
status instance::set_values(const char* fn, var_type type, const unsigned vr[], std::size_t nvr,
                            const T value[], Check check, Write write) {
    if (nvr == 0)
        return status::ok;
    if (vr == nullptr || value == nullptr) {
        throw error(std::string(fn) + ": vr or value is NULL with nvr = " + std::to_string(nvr));
    }
    // Check every element before writing any, so a refused call changes nothing.
    for (std::size_t k = 0; k < nvr; ++k) {
        const auto& v = lookup(fn, vr[k], type);
        check_settable(fn, v);
        if (const auto problem = check(v, value[k]))
            throw error(std::string(fn) + ": " + *problem);
    }
    for (std::size_t k = 0; k < nvr; ++k) {
        const variable& v = *find_variable(vr[k]);
        write(v.ref, value[k]);
        if (v.spec.causality == causality::parameter)
            parameters_dirty_ = true;
        outputs_dirty_ = true;
    }
    return status::ok;
}

status instance::get_real(const char* fn, const unsigned vr[], std::size_t nvr, double value[]) {
    return get_values(fn, var_type::real, vr, nvr, value,
                      [](const binding& b) { return *std::get<double*>(b); });
}
status instance::get_integer(const char* fn, const unsigned vr[], std::size_t nvr, int value[]) {
    return get_values(fn, var_type::integer, vr, nvr, value,
                      [](const binding& b) { return *std::get<int*>(b); });
}
status instance::get_boolean(const char* fn, const unsigned vr[], std::size_t nvr, int value[]) {
    return get_values(fn, var_type::boolean, vr, nvr, value,
                      [](const binding& b) { return *std::get<bool*>(b) ? 1 : 0; });
}
status instance::get_boolean(const char* fn, const unsigned vr[], std::size_t nvr, bool value[]) {
    return get_values(fn, var_type::boolean, vr, nvr, value,
                      [](const binding& b) { return *std::get<bool*>(b); });
}
status instance::get_string(const char* fn, const unsigned vr[], std::size_t nvr, const char* value[]) {
    return get_values(fn, var_type::string, vr, nvr, value,
                      [](const binding& b) { return std::get<std::string*>(b)->c_str(); });
}
status instance::set_real(const char* fn, const unsigned vr[], std::size_t nvr, const double value[]) {
    return set_values(fn, var_type::real, vr, nvr, value, real_problem,
                      [](const binding& b, double x) { *std::get<double*>(b) = x; });
}
status instance::set_integer(const char* fn, const unsigned vr[], std::size_t nvr, const int value[]) {
    return set_values(fn, var_type::integer, vr, nvr, value, integer_problem,
                      [](const binding& b, int x) { *std::get<int*>(b) = x; });
}
status instance::set_boolean(const char* fn, const unsigned vr[], std::size_t nvr, const int value[]) {
    return set_values(
        fn, var_type::boolean, vr, nvr, value, [](const variable& v, int x) { return boolean_problem(v, x); },
        [](const binding& b, int x) { *std::get<bool*>(b) = x != 0; });
}
status instance::set_boolean(const char* fn, const unsigned vr[], std::size_t nvr, const bool value[]) {
    // Read as bytes: a C bool holding 2 is a caller's bug the FMU refuses, and loading it as
    // bool would be undefined behaviour.
    static_assert(sizeof(bool) == 1);
    return set_values(
        fn, var_type::boolean, vr, nvr, reinterpret_cast<const unsigned char*>(value),
        [](const variable& v, unsigned char x) { return boolean_problem(v, x); },
        [](const binding& b, unsigned char x) { *std::get<bool*>(b) = x != 0; });
}
status instance::set_string(const char* fn, const unsigned vr[], std::size_t nvr, const char* const value[]) {
    return set_values(
        fn, var_type::string, vr, nvr, value,
        [](const variable& v, const char* x) -> std::optional<std::string> {
            if (x == nullptr)
                return "'" + v.spec.name + "' is set to a NULL string";
            return std::nullopt;
        },
        [](const binding& b, const char* x) { *std::get<std::string*>(b) = x; });
}

status instance::no_variable_of_type(const char* fn, const unsigned vr[], std::size_t nvr,
                                     std::string_view type) {
    if (nvr == 0)
        return status::ok;
    if (vr == nullptr)
        throw error(std::string(fn) +
                    ": valueReferences is NULL with nValueReferences = " + std::to_string(nvr));
    const variable* v = find_variable(vr[0]);
    if (v == nullptr)
        throw error(std::string(fn) + ": unknown " + vr_text(vr[0]));
    throw error(std::string(fn) + ": " + vr_text(vr[0]) + " ('" + v->spec.name + "') is of type " +
                std::string(type_name(v->spec.type)) + ", not " + std::string(type) +
                " (this FMU has no variables of type " + std::string(type) + ")");
}

status instance::do_step(double t, double h) {
    if (!std::isfinite(t) || !std::isfinite(h) || h <= 0.0) {
        throw error(
            "communicationStepSize must be finite and positive and currentCommunicationPoint finite; got "
            "t = " +
            format_double(t) + ", h = " + format_double(h));
    }
    if (!close_to(t, next_point_)) {
        throw error("currentCommunicationPoint " + format_double(t) + " is not the expected " +
                    format_double(next_point_) + " (the previous point plus its step)");
    }
    const double t_end = t + h;
    // Time must advance and stay finite: h below the resolution of t would repeat the point.
    if (!std::isfinite(t_end) || t_end == t) {
        throw error(
            "the step from t = " + format_double(t) + " with h = " + format_double(h) +
            (t_end == t ? " does not advance time (t + h == t)" : " overflows (t + h is not finite)"));
    }
    if (stop_time_ && t_end > *stop_time_ && !close_to(t_end, *stop_time_)) {
        throw error("the step [" + format_double(t) + ", " + format_double(t_end) +
                    "] ends beyond stopTime " + format_double(*stop_time_));
    }
    refresh();
    model_->do_step(t, h);
    time_ = t_end;
    next_point_ = t_end;
    outputs_dirty_ = true;
    last_step_status_ = status::ok;
    return status::ok;
}

// ---- FMU state -------------------------------------------------------------------------
//
// Payload (host byte order): phase u32, startTime f64, stop defined u32 (0/1), stopTime f64,
// tolerance defined u32 (0/1), tolerance f64, time f64, next communication point f64, last step
// status u32, number of variables u64, then each variable in value-reference order (Real f64,
// Integer i32 as u32, Boolean u32 0/1, String u64 length + bytes), then the model's own part.

std::vector<char> instance::capture() const {
    state_writer w;
    w.put_u32(static_cast<std::uint32_t>(phase_));
    w.put_double(start_time_);
    w.put_u32(stop_time_ ? 1U : 0U);
    w.put_double(stop_time_.value_or(0.0));
    w.put_u32(tolerance_ ? 1U : 0U);
    w.put_double(tolerance_.value_or(0.0));
    w.put_double(time_);
    w.put_double(next_point_);
    w.put_u32(static_cast<std::uint32_t>(last_step_status_));
    const auto& entries = model_->variables().entries();
    w.put_u64(entries.size());
    for (const auto& v : entries) {
        switch (v.ref.index()) {
        case 0:
            w.put_double(*std::get<double*>(v.ref));
            break;
        case 1:
            w.put_u32(static_cast<std::uint32_t>(*std::get<int*>(v.ref)));
            break;
        case 2:
            w.put_u32(*std::get<bool*>(v.ref) ? 1U : 0U);
            break;
        default:
            w.put_string(*std::get<std::string*>(v.ref));
            break;
        }
    }
    model_->save_internal_state(w);
    return w.take();
}

void instance::apply(const std::vector<char>& payload, bool trusted) {
    auto& entries = model_->variables().entries();
    framework_state st = read_framework_state(payload, entries, !trusted);
    // Everything the framework knows is checked; from here on values change. A failure below
    // (the model's own part) is undone by the caller.
    for (std::size_t k = 0; k < entries.size(); ++k) {
        std::visit(
            [&](auto& x) {
                using T = std::decay_t<decltype(x)>;
                *std::get<T*>(entries[k].ref) = std::move(x);
            },
            st.values[k]);
    }
    state_reader r(std::span<const char>(payload).subspan(st.model_part));
    model_->load_internal_state(r);
    if (r.remaining() != 0)
        throw error("FMU state has " + std::to_string(r.remaining()) + " unexpected trailing bytes");
    phase_ = static_cast<phase>(st.phase);
    start_time_ = st.start;
    stop_time_ = st.has_stop ? std::optional<double>(st.stop) : std::nullopt;
    tolerance_ = st.has_tol ? std::optional<double>(st.tol) : std::nullopt;
    time_ = st.time;
    next_point_ = st.next;
    model_->initializing_ = phase_ == initialization_mode;
    // Calculated parameters and outputs are derived again from the restored values, so a
    // fresh instance that deserialises a state continues exactly like the one that saved it.
    parameters_dirty_ = true;
    outputs_dirty_ = true;
    last_step_status_ = static_cast<status>(st.last);
}

saved_state* instance::owned(void* state, const char* fn) const {
    for (const auto& s : states_) {
        if (s.get() == state)
            return s.get();
    }
    throw error(std::string(fn) + ": the FMU state was not created by this instance or was already freed");
}

saved_state* instance::adopt(void** state, const char* fn) {
    if (state == nullptr)
        throw error(std::string(fn) + ": FMUstate pointer is NULL");
    if (*state != nullptr)
        return owned(*state, fn); // reuse, as the standard allows
    states_.push_back(std::make_unique<saved_state>());
    *state = states_.back().get();
    return states_.back().get();
}

status instance::get_fmu_state(const char* fn, void** state) {
    if (!info_.caps.can_get_and_set_fmu_state)
        throw error(std::string(fn) + ": canGetAndSetFMUstate is false");
    std::vector<char> payload = capture();
    adopt(state, fn)->payload = std::move(payload);
    model_->fmu_state_saved();
    return status::ok;
}

status instance::set_fmu_state(const char* fn, void* state) {
    if (!info_.caps.can_get_and_set_fmu_state)
        throw error(std::string(fn) + ": canGetAndSetFMUstate is false");
    const saved_state* s = owned(state, fn);
    const std::vector<char> before = capture();
    try {
        apply(s->payload, false);
        // After initialisation the calculated values are recomputed at once, so that the model's
        // own checks refuse the state here rather than at the next step. (Earlier, parameters may
        // still be in the making: they are checked when initialisation ends, as always.)
        if ((phase_ & (step_complete | step_failed | terminated)) != 0U)
            refresh();
    } catch (...) {
        apply(before, true); // all or nothing: the instance stays as it was
        throw;
    }
    model_->fmu_state_restored();
    return status::ok;
}

status instance::free_fmu_state(const char* fn, void** state) {
    if (state == nullptr)
        throw error(std::string(fn) + ": FMUstate pointer is NULL");
    if (*state == nullptr)
        return status::ok;
    const saved_state* s = owned(*state, fn);
    states_.erase(std::find_if(states_.begin(), states_.end(), [s](const auto& p) { return p.get() == s; }));
    *state = nullptr;
    return status::ok;
}

namespace {
// Serialized form: magic, format version, GUID or instantiationToken, payload size, payload.
std::size_t header_size(const std::string& guid) {
    return 8 + 4 + 8 + guid.size() + 8;
}
} // namespace

status instance::serialized_size(const char* fn, void* state, std::size_t* size) {
    if (!info_.caps.can_serialize_fmu_state)
        throw error(std::string(fn) + ": canSerializeFMUstate is false");
    if (size == nullptr)
        throw error(std::string(fn) + ": size is NULL");
    *size = header_size(guid_) + owned(state, fn)->payload.size();
    return status::ok;
}

status instance::serialize(const char* fn, void* state, void* bytes, std::size_t size) {
    if (!info_.caps.can_serialize_fmu_state)
        throw error(std::string(fn) + ": canSerializeFMUstate is false");
    const saved_state* s = owned(state, fn);
    const std::size_t needed = header_size(guid_) + s->payload.size();
    if (bytes == nullptr)
        throw error(std::string(fn) + ": serializedState is NULL");
    if (size < needed) {
        throw error(std::string(fn) + ": buffer of " + std::to_string(size) + " bytes is smaller than the " +
                    std::to_string(needed) + " that the serialized size gives");
    }
    state_writer w;
    w.put_u64(state_magic);
    w.put_u32(state_format_version);
    w.put_string(guid_);
    w.put_u64(s->payload.size());
    auto* out = static_cast<char*>(bytes);
    std::memcpy(out, w.bytes().data(), w.bytes().size());
    if (!s->payload.empty())
        std::memcpy(out + w.bytes().size(), s->payload.data(), s->payload.size());
    return status::ok;
}

status instance::deserialize(const char* fn, const void* bytes, std::size_t size, void** state) {
    if (!info_.caps.can_serialize_fmu_state)
        throw error(std::string(fn) + ": canSerializeFMUstate is false");
    if (bytes == nullptr)
        throw error(std::string(fn) + ": serializedState is NULL");
    const auto* in = static_cast<const char*>(bytes);
    state_reader r(std::span<const char>(in, size));
    if (r.get_u64() != state_magic)
        throw error(std::string(fn) + ": not an flm-fmu FMU state (bad magic)");
    const std::uint32_t version = r.get_u32();
    if (version != state_format_version) {
        throw error(std::string(fn) + ": state format version " + std::to_string(version) + ", expected " +
                    std::to_string(state_format_version));
    }
    if (r.get_string() != guid_) {
        throw error(
            std::string(fn) +
            ": the state was saved by a different FMU or through the other FMI version (GUID differs)");
    }
    const std::uint64_t payload_size = r.get_u64();
    if (payload_size != r.remaining()) {
        throw error(std::string(fn) + ": state declares " + std::to_string(payload_size) +
                    " payload bytes but " + std::to_string(r.remaining()) + " follow the header");
    }
    std::vector<char> payload(in + header_size(guid_), in + size);
    // The framework's part is checked now; the model's own part when the state is set.
    (void)read_framework_state(payload, model_->variables().entries(), true);
    adopt(state, fn)->payload = std::move(payload);
    return status::ok;
}

} // namespace flm::fmu::detail
