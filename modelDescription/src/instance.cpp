#include "instance.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <string>

#include "flm/fmu/file_uri.hpp"
#include "flm/fmu/guid.hpp"
#include "flm/fmu/number_format.hpp"

namespace flm::fmu::detail {
namespace {

constexpr std::uint64_t instance_tag = 0x464c4d2d464d5532ULL; // "FLM-FMU2"
constexpr std::uint64_t state_magic = 0x464c4d5354415445ULL;  // "FLMSTATE"
constexpr std::uint32_t state_format_version = 1;

// FMI 2.0 gives no tolerance for communication points; Reference-FMUs compare with a
// relative one. Ours: 1e-9 max(1, |t|), and within it the master's value is taken.
bool close_to(double a, double b) {
    return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b));
}

std::string vr_text(fmi2ValueReference vr) {
    return "value reference " + std::to_string(vr);
}

} // namespace

instance::instance(std::string name, const fmi2CallbackFunctions& functions, model_info info,
                   std::string resource_dir)
    : tag_(instance_tag), name_(std::move(name)), logger_(functions.logger),
      env_(functions.componentEnvironment), info_(std::move(info)), resource_dir_(std::move(resource_dir)) {
    for (const auto& c : framework_log_categories())
        categories_.push_back(c.name);
    for (const auto& c : info_.extra_log_categories)
        categories_.push_back(c.name);
    enabled_.assign(categories_.size(), false);
}

instance::~instance() {
    tag_ = 0;
}

instance* instance::from(fmi2Component c) noexcept {
    auto* self = static_cast<instance*>(c);
    if (self == nullptr || self->tag_ != instance_tag)
        return nullptr;
    return self;
}

void instance::make_model() {
    model_context ctx;
    ctx.resource_dir = resource_dir_;
    ctx.log = [this](log_level level, std::string_view category, std::string_view text) {
        const fmi2Status s = level == log_level::error     ? fmi2Error
                             : level == log_level::warning ? fmi2Warning
                                                           : fmi2OK;
        log(s, category, text);
    };
    model_ = create_model(std::move(ctx));
    model_->variables().validate();
}

instance* instance::create(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resource_location,
                           const fmi2CallbackFunctions* functions, fmi2Boolean logging_on) noexcept {
    if (functions == nullptr || functions->logger == nullptr)
        return nullptr;
    const char* shown = (name != nullptr && *name != '\0') ? name : "?";
    auto complain = [&](const std::string& text) {
        functions->logger(functions->componentEnvironment, shown, fmi2Error, "logStatusError", "%s",
                          ("fmi2Instantiate: " + text).c_str());
    };
    try {
        model_info info = describe_model();
        if (name == nullptr || *name == '\0') {
            complain("instanceName is NULL or empty");
            return nullptr;
        }
        if (type != fmi2CoSimulation) {
            complain("fmuType " + std::to_string(static_cast<int>(type)) + " requested, but " +
                     info.model_identifier + " supports co-simulation (fmi2CoSimulation = 1) only");
            return nullptr;
        }
        auto self = std::unique_ptr<instance>(
            new instance(name, *functions, std::move(info), local_path_of_file_uri(resource_location)));
        // loggingOn sets every category; fmi2SetDebugLogging then changes them one by one.
        self->enabled_.assign(self->categories_.size(), logging_on != fmi2False);
        self->make_model();
        self->guid_ = interface_guid(self->info_, self->model_->variables());
        if (guid == nullptr || self->guid_ != guid) {
            complain(std::string("GUID ") + (guid ? guid : "(NULL)") + " does not match this binary's " +
                     self->guid_ + " (modelDescription.xml and binary from different builds?)");
            return nullptr;
        }
        return self.release();
    } catch (const std::exception& e) {
        complain(e.what());
    } catch (...) {
        complain("unknown exception");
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

void instance::log(fmi2Status status, std::string_view category, std::string_view text) noexcept {
    const bool always = status == fmi2Error || status == fmi2Fatal;
    if (!always && !category_enabled(category))
        return;
    try {
        const std::string cat(category);
        const std::string msg(text);
        // The text is an argument, never the format: a '%' in it arrives as written.
        logger_(env_, name_.c_str(), status, cat.c_str(), "%s", msg.c_str());
    } catch (...) {
        logger_(env_, name_.c_str(), status, "logStatusError", "%s", "(message lost: out of memory)");
    }
}

void instance::log_call(const char* fn) noexcept {
    if (category_enabled("logCalls"))
        log(fmi2OK, "logCalls", fn);
}

fmi2Status instance::refuse(const char* fn) noexcept {
    try {
        log(fmi2Error, "logStatusError",
            std::string(fn) + ": not allowed in state " + phase_name(phase_) + " (FMI 2.0 section 4.2.4)");
    } catch (...) {
    }
    if (phase_ != fatal_state)
        phase_ = error_state;
    return fmi2Error;
}

fmi2Status instance::fail(const char* fn, std::exception_ptr e) noexcept {
    fmi2Status status = fmi2Error;
    std::string what = "unknown exception";
    try {
        std::rethrow_exception(e);
    } catch (const fatal_error& x) {
        status = fmi2Fatal;
        what = x.what();
    } catch (const discard& x) {
        status = fmi2Discard;
        what = x.what();
    } catch (const std::bad_alloc&) {
        what = "out of memory";
    } catch (const std::exception& x) {
        what = x.what();
    } catch (...) {
    }
    switch (status) {
    case fmi2Fatal:
        phase_ = fatal_state;
        break;
    case fmi2Discard:
        phase_ = step_failed;
        break;
    default:
        phase_ = error_state;
        break;
    }
    try {
        const char* cat = status == fmi2Fatal     ? "logStatusFatal"
                          : status == fmi2Discard ? "logStatusWarning"
                                                  : "logStatusError";
        log(status == fmi2Discard ? fmi2Warning : status, cat, std::string(fn) + ": " + what);
    } catch (...) {
    }
    return status;
}

fmi2Status instance::set_debug_logging(fmi2Boolean on, size_t n, const fmi2String categories[]) {
    if (n > 0 && categories == nullptr)
        throw error("categories is NULL with nCategories = " + std::to_string(n));
    std::vector<bool> enabled = enabled_;
    if (n == 0) {
        enabled.assign(categories_.size(), on != fmi2False);
    } else {
        for (size_t i = 0; i < n; ++i) {
            if (categories[i] == nullptr)
                throw error("category " + std::to_string(i) + " is NULL");
            const auto it = std::find(categories_.begin(), categories_.end(), categories[i]);
            if (it == categories_.end()) {
                throw error(std::string("unknown log category '") + categories[i] +
                            "' (see <LogCategories> in modelDescription.xml)");
            }
            enabled[static_cast<std::size_t>(it - categories_.begin())] = on != fmi2False;
        }
    }
    enabled_ = std::move(enabled);
    return fmi2OK;
}

fmi2Status instance::setup_experiment(fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                                      fmi2Boolean stop_defined, fmi2Real stop) {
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
    return fmi2OK;
}

fmi2Status instance::enter_initialization_mode() {
    model_->initializing_ = true;
    model_->enter_initialization_mode();
    parameters_dirty_ = true;
    phase_ = initialization_mode;
    return fmi2OK;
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

fmi2Status instance::exit_initialization_mode() {
    refresh();
    model_->initializing_ = false;
    model_->exit_initialization_mode();
    outputs_dirty_ = true;
    refresh();
    time_ = start_time_;
    next_point_ = start_time_;
    phase_ = step_complete;
    return fmi2OK;
}

fmi2Status instance::terminate() {
    model_->terminate();
    phase_ = terminated;
    return fmi2OK;
}

fmi2Status instance::reset() {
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
    last_step_status_ = fmi2OK;
    return fmi2OK;
}

std::size_t instance::lookup(const char* fn, fmi2ValueReference vr, var_type expected) const {
    const auto& table = model_->variables();
    const std::size_t i = table.find(vr);
    if (i == variable_table::npos)
        throw error(std::string(fn) + ": unknown " + vr_text(vr));
    const auto& v = table.entries()[i];
    if (v.spec.type != expected) {
        throw error(std::string(fn) + ": " + vr_text(vr) + " ('" + v.spec.name + "') is of type " +
                    std::string(to_string(v.spec.type)) + ", not " + std::string(to_string(expected)));
    }
    return i;
}

void instance::check_settable(const char* fn, const variable& v) const {
    const auto& s = v.spec;
    const std::string who = std::string(fn) + ": '" + s.name + "' (" + std::string(to_string(s.causality)) +
                            ", " + std::string(to_string(s.variability)) + ")";
    if (s.causality == causality::input)
        return;
    if (s.causality == causality::parameter && s.variability != variability::constant) {
        if (s.variability == variability::tunable || phase_ != step_complete)
            return;
        throw error(who + " is a fixed parameter and cannot be set after initialisation");
    }
    throw error(who + " cannot be set: only inputs and parameters can");
}

template <class T, class Read>
fmi2Status instance::get_values(const char* fn, var_type type, const fmi2ValueReference vr[], size_t nvr,
                                T value[], Read read) {
    if (nvr == 0)
        return fmi2OK;
    if (vr == nullptr || value == nullptr) {
        throw error(std::string(fn) + ": vr or value is NULL with nvr = " + std::to_string(nvr));
    }
    refresh();
    const auto& entries = model_->variables().entries();
    for (size_t k = 0; k < nvr; ++k)
        value[k] = read(entries[lookup(fn, vr[k], type)].ref);
    return fmi2OK;
}

template <class T, class Check, class Write>
fmi2Status instance::set_values(const char* fn, var_type type, const fmi2ValueReference vr[], size_t nvr,
                                const T value[], Check check, Write write) {
    if (nvr == 0)
        return fmi2OK;
    if (vr == nullptr || value == nullptr) {
        throw error(std::string(fn) + ": vr or value is NULL with nvr = " + std::to_string(nvr));
    }
    auto& entries = model_->variables().entries();
    // Check every element before writing any, so a refused call changes nothing.
    for (size_t k = 0; k < nvr; ++k) {
        const auto& v = entries[lookup(fn, vr[k], type)];
        check_settable(fn, v);
        check(fn, v, value[k]);
    }
    for (size_t k = 0; k < nvr; ++k) {
        auto& v = entries[model_->variables().find(vr[k])];
        write(v.ref, value[k]);
        if (v.spec.causality == causality::parameter)
            parameters_dirty_ = true;
        outputs_dirty_ = true;
    }
    return fmi2OK;
}

fmi2Status instance::get_real(const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    return get_values("fmi2GetReal", var_type::real, vr, nvr, value,
                      [](const binding& b) { return *std::get<double*>(b); });
}
fmi2Status instance::get_integer(const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    return get_values("fmi2GetInteger", var_type::integer, vr, nvr, value,
                      [](const binding& b) { return *std::get<int*>(b); });
}
fmi2Status instance::get_boolean(const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    return get_values("fmi2GetBoolean", var_type::boolean, vr, nvr, value,
                      [](const binding& b) { return *std::get<bool*>(b) ? fmi2True : fmi2False; });
}
fmi2Status instance::get_string(const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    return get_values("fmi2GetString", var_type::string, vr, nvr, value,
                      [](const binding& b) { return std::get<std::string*>(b)->c_str(); });
}
fmi2Status instance::set_real(const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    return set_values(
        "fmi2SetReal", var_type::real, vr, nvr, value,
        [](const char* fn, const variable& v, double x) {
            if (!std::isfinite(x)) {
                throw error(std::string(fn) + ": '" + v.spec.name + "' = " + format_double(x) +
                            " is not finite");
            }
            if ((v.spec.min && x < *v.spec.min) || (v.spec.max && x > *v.spec.max)) {
                throw error(std::string(fn) + ": '" + v.spec.name + "' = " + format_double(x) +
                            " is outside [" + (v.spec.min ? format_double(*v.spec.min) : "-inf") + ", " +
                            (v.spec.max ? format_double(*v.spec.max) : "inf") + "]");
            }
        },
        [](binding& b, double x) { *std::get<double*>(b) = x; });
}
fmi2Status instance::set_integer(const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    return set_values(
        "fmi2SetInteger", var_type::integer, vr, nvr, value,
        [](const char* fn, const variable& v, int x) {
            if ((v.spec.min && x < *v.spec.min) || (v.spec.max && x > *v.spec.max)) {
                throw error(std::string(fn) + ": '" + v.spec.name + "' = " + std::to_string(x) +
                            " is out of range");
            }
        },
        [](binding& b, int x) { *std::get<int*>(b) = x; });
}
fmi2Status instance::set_boolean(const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    return set_values(
        "fmi2SetBoolean", var_type::boolean, vr, nvr, value,
        [](const char* fn, const variable& v, fmi2Boolean x) {
            if (x != fmi2True && x != fmi2False) {
                throw error(std::string(fn) + ": '" + v.spec.name + "' = " + std::to_string(x) +
                            " is neither fmi2True nor fmi2False");
            }
        },
        [](binding& b, fmi2Boolean x) { *std::get<bool*>(b) = x != fmi2False; });
}
fmi2Status instance::set_string(const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    return set_values(
        "fmi2SetString", var_type::string, vr, nvr, value,
        [](const char* fn, const variable& v, fmi2String x) {
            if (x == nullptr)
                throw error(std::string(fn) + ": '" + v.spec.name + "' is set to a NULL string");
        },
        [](binding& b, fmi2String x) { *std::get<std::string*>(b) = x; });
}

fmi2Status instance::do_step(fmi2Real t, fmi2Real h) {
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
    last_step_status_ = fmi2OK;
    return fmi2OK;
}

// ---- FMU state -------------------------------------------------------------------------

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

void instance::apply(const std::vector<char>& payload) {
    state_reader r(payload);
    const std::uint32_t p = r.get_u32();
    const phase_mask valid = allowed::all_but_fatal | fatal_state;
    if (p == 0 || (p & (p - 1)) != 0 || (p & valid) != p)
        throw error("FMU state holds an invalid call state");
    const double start = r.get_double();
    const bool has_stop = r.get_u32() != 0;
    const double stop = r.get_double();
    const bool has_tol = r.get_u32() != 0;
    const double tol = r.get_double();
    const double t = r.get_double();
    const double next = r.get_double();
    const std::uint32_t last = r.get_u32();
    if (last > static_cast<std::uint32_t>(fmi2Pending))
        throw error("FMU state holds an invalid step status");
    auto& entries = model_->variables().entries();
    if (r.get_u64() != entries.size())
        throw error("FMU state was saved by a model with other variables");
    for (auto& v : entries) {
        switch (v.ref.index()) {
        case 0:
            *std::get<double*>(v.ref) = r.get_double();
            break;
        case 1:
            *std::get<int*>(v.ref) = static_cast<int>(r.get_u32());
            break;
        case 2:
            *std::get<bool*>(v.ref) = r.get_u32() != 0;
            break;
        default:
            *std::get<std::string*>(v.ref) = r.get_string();
            break;
        }
    }
    model_->load_internal_state(r);
    if (r.remaining() != 0)
        throw error("FMU state has " + std::to_string(r.remaining()) + " unexpected trailing bytes");
    phase_ = static_cast<phase>(p);
    start_time_ = start;
    stop_time_ = has_stop ? std::optional<double>(stop) : std::nullopt;
    tolerance_ = has_tol ? std::optional<double>(tol) : std::nullopt;
    time_ = t;
    next_point_ = next;
    model_->initializing_ = phase_ == initialization_mode;
    // Calculated parameters and outputs are derived again from the restored values, so a
    // fresh instance that deserialises a state continues exactly like the one that saved it.
    parameters_dirty_ = true;
    outputs_dirty_ = true;
    last_step_status_ = static_cast<fmi2Status>(last);
}

saved_state* instance::owned(fmi2FMUstate state, const char* fn) const {
    for (const auto& s : states_) {
        if (s.get() == state)
            return s.get();
    }
    throw error(std::string(fn) + ": the FMU state was not created by this instance or was already freed");
}

saved_state* instance::adopt(fmi2FMUstate* state, const char* fn) {
    if (state == nullptr)
        throw error(std::string(fn) + ": FMUstate pointer is NULL");
    if (*state != nullptr)
        return owned(*state, fn); // reuse, as the standard allows
    states_.push_back(std::make_unique<saved_state>());
    *state = states_.back().get();
    return states_.back().get();
}

fmi2Status instance::get_fmu_state(fmi2FMUstate* state) {
    if (!info_.caps.can_get_and_set_fmu_state)
        throw error("fmi2GetFMUstate: canGetAndSetFMUstate is false");
    std::vector<char> payload = capture();
    adopt(state, "fmi2GetFMUstate")->payload = std::move(payload);
    model_->fmu_state_saved();
    return fmi2OK;
}

fmi2Status instance::set_fmu_state(fmi2FMUstate state) {
    if (!info_.caps.can_get_and_set_fmu_state)
        throw error("fmi2SetFMUstate: canGetAndSetFMUstate is false");
    const saved_state* s = owned(state, "fmi2SetFMUstate");
    const std::vector<char> before = capture();
    try {
        apply(s->payload);
    } catch (...) {
        apply(before); // leave the instance as it was
        throw;
    }
    model_->fmu_state_restored();
    return fmi2OK;
}

fmi2Status instance::free_fmu_state(fmi2FMUstate* state) {
    if (state == nullptr)
        throw error("fmi2FreeFMUstate: FMUstate pointer is NULL");
    if (*state == nullptr)
        return fmi2OK;
    const saved_state* s = owned(*state, "fmi2FreeFMUstate");
    states_.erase(std::find_if(states_.begin(), states_.end(), [s](const auto& p) { return p.get() == s; }));
    *state = nullptr;
    return fmi2OK;
}

namespace {
// Serialized form: magic, format version, GUID, payload size, payload (host byte order).
std::size_t header_size(const std::string& guid) {
    return 8 + 4 + 8 + guid.size() + 8;
}
} // namespace

fmi2Status instance::serialized_size(fmi2FMUstate state, size_t* size) {
    if (!info_.caps.can_serialize_fmu_state)
        throw error("canSerializeFMUstate is false");
    if (size == nullptr)
        throw error("fmi2SerializedFMUstateSize: size is NULL");
    *size = header_size(guid_) + owned(state, "fmi2SerializedFMUstateSize")->payload.size();
    return fmi2OK;
}

fmi2Status instance::serialize(fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    if (!info_.caps.can_serialize_fmu_state)
        throw error("canSerializeFMUstate is false");
    const saved_state* s = owned(state, "fmi2SerializeFMUstate");
    const std::size_t needed = header_size(guid_) + s->payload.size();
    if (bytes == nullptr)
        throw error("fmi2SerializeFMUstate: serializedState is NULL");
    if (size < needed) {
        throw error("fmi2SerializeFMUstate: buffer of " + std::to_string(size) +
                    " bytes is smaller than the " + std::to_string(needed) +
                    " that fmi2SerializedFMUstateSize gives");
    }
    state_writer w;
    w.put_u64(state_magic);
    w.put_u32(state_format_version);
    w.put_string(guid_);
    w.put_u64(s->payload.size());
    std::memcpy(bytes, w.bytes().data(), w.bytes().size());
    std::memcpy(bytes + w.bytes().size(), s->payload.data(), s->payload.size());
    return fmi2OK;
}

fmi2Status instance::deserialize(const fmi2Byte bytes[], size_t size, fmi2FMUstate* state) {
    if (!info_.caps.can_serialize_fmu_state)
        throw error("canSerializeFMUstate is false");
    if (bytes == nullptr)
        throw error("fmi2DeSerializeFMUstate: serializedState is NULL");
    state_reader r(std::span<const char>(bytes, size));
    if (r.get_u64() != state_magic)
        throw error("fmi2DeSerializeFMUstate: not an flm-fmu FMU state (bad magic)");
    const std::uint32_t version = r.get_u32();
    if (version != state_format_version) {
        throw error("fmi2DeSerializeFMUstate: state format version " + std::to_string(version) +
                    ", expected " + std::to_string(state_format_version));
    }
    if (r.get_string() != guid_) {
        throw error("fmi2DeSerializeFMUstate: the state was saved by a different FMU (GUID differs)");
    }
    const std::uint64_t payload_size = r.get_u64();
    if (payload_size != r.remaining()) {
        throw error("fmi2DeSerializeFMUstate: state declares " + std::to_string(payload_size) +
                    " payload bytes but " + std::to_string(r.remaining()) + " follow the header");
    }
    const std::size_t header = header_size(guid_);
    std::vector<char> payload(bytes + header, bytes + size);
    adopt(state, "fmi2DeSerializeFMUstate")->payload = std::move(payload);
    return fmi2OK;
}

// ---- status ------------------------------------------------------------------------------

fmi2Status instance::get_status(fmi2StatusKind kind, fmi2Status* value) {
    if (value == nullptr)
        throw error("fmi2GetStatus: value is NULL");
    if (kind != fmi2DoStepStatus) {
        throw error("fmi2GetStatus: status kind " + std::to_string(static_cast<int>(kind)) +
                    " is not provided (this FMU never returns fmi2Pending)");
    }
    *value = last_step_status_;
    return fmi2OK;
}

fmi2Status instance::get_real_status(fmi2StatusKind kind, fmi2Real* value) {
    if (value == nullptr)
        throw error("fmi2GetRealStatus: value is NULL");
    if (kind != fmi2LastSuccessfulTime) {
        throw error("fmi2GetRealStatus: only fmi2LastSuccessfulTime is provided, got kind " +
                    std::to_string(static_cast<int>(kind)));
    }
    *value = time_;
    return fmi2OK;
}

fmi2Status instance::get_boolean_status(fmi2StatusKind kind, fmi2Boolean* value) {
    if (value == nullptr)
        throw error("fmi2GetBooleanStatus: value is NULL");
    if (kind != fmi2Terminated) {
        throw error("fmi2GetBooleanStatus: only fmi2Terminated is provided, got kind " +
                    std::to_string(static_cast<int>(kind)));
    }
    *value = fmi2False; // the models never ask to end the simulation
    return fmi2OK;
}

} // namespace flm::fmu::detail
