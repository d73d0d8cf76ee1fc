#pragma once
// One FMU instance: the model, the call-sequence state, time, logging and saved FMU states.
// The fmi2 entry points are thin calls into this class through instance::call().

#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmi2/fmi2Functions.h>

#include "call_state.hpp"
#include "flm/fmu/model.hpp"

namespace flm::fmu::detail {

struct saved_state {
    std::vector<char> payload;
};

class instance {
public:
    /// Returns nullptr (after logging through `functions->logger` where possible) on failure.
    static instance* create(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resource_location,
                            const fmi2CallbackFunctions* functions, fmi2Boolean logging_on) noexcept;
    /// The instance behind a component handle, or nullptr for NULL or a foreign pointer.
    static instance* from(fmi2Component c) noexcept;
    ~instance();
    instance(const instance&) = delete;
    instance& operator=(const instance&) = delete;

    /// Runs `body` if the current phase allows it, turning every exception into a status.
    template <class Body> fmi2Status call(const char* fn, phase_mask allowed_phases, Body&& body) noexcept {
        if ((phase_ & allowed_phases) == 0U)
            return refuse(fn);
        try {
            log_call(fn);
            const fmi2Status s = body();
            if (s == fmi2Error)
                phase_ = error_state;
            return s;
        } catch (...) {
            return fail(fn, std::current_exception());
        }
    }

    // fmi2 functions; each throws flm::fmu::error on bad arguments.
    fmi2Status set_debug_logging(fmi2Boolean on, size_t n, const fmi2String categories[]);
    fmi2Status setup_experiment(fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                                fmi2Boolean stop_defined, fmi2Real stop);
    fmi2Status enter_initialization_mode();
    fmi2Status exit_initialization_mode();
    fmi2Status terminate();
    fmi2Status reset();
    fmi2Status get_real(const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]);
    fmi2Status get_integer(const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]);
    fmi2Status get_boolean(const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]);
    fmi2Status get_string(const fmi2ValueReference vr[], size_t nvr, fmi2String value[]);
    fmi2Status set_real(const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]);
    fmi2Status set_integer(const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]);
    fmi2Status set_boolean(const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]);
    fmi2Status set_string(const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]);
    fmi2Status do_step(fmi2Real t, fmi2Real h);
    fmi2Status get_fmu_state(fmi2FMUstate* state);
    fmi2Status set_fmu_state(fmi2FMUstate state);
    fmi2Status free_fmu_state(fmi2FMUstate* state);
    fmi2Status serialized_size(fmi2FMUstate state, size_t* size);
    fmi2Status serialize(fmi2FMUstate state, fmi2Byte bytes[], size_t size);
    fmi2Status deserialize(const fmi2Byte bytes[], size_t size, fmi2FMUstate* state);
    fmi2Status get_status(fmi2StatusKind kind, fmi2Status* value);
    fmi2Status get_real_status(fmi2StatusKind kind, fmi2Real* value);
    fmi2Status get_boolean_status(fmi2StatusKind kind, fmi2Boolean* value);

    /// Logs through the importer's callback; errors and fatals always, the rest when enabled.
    void log(fmi2Status status, std::string_view category, std::string_view text) noexcept;

private:
    instance(std::string name, const fmi2CallbackFunctions& functions, model_info info,
             std::string resource_dir);
    fmi2Status refuse(const char* fn) noexcept;
    fmi2Status fail(const char* fn, std::exception_ptr e) noexcept;
    void log_call(const char* fn) noexcept;
    [[nodiscard]] bool category_enabled(std::string_view category) const noexcept;
    void make_model();
    void refresh();
    [[nodiscard]] std::size_t lookup(const char* fn, fmi2ValueReference vr, var_type expected) const;
    void check_settable(const char* fn, const variable& v) const;
    template <class T, class Read>
    fmi2Status get_values(const char* fn, var_type type, const fmi2ValueReference vr[], size_t nvr, T value[],
                          Read read);
    template <class T, class Check, class Write>
    fmi2Status set_values(const char* fn, var_type type, const fmi2ValueReference vr[], size_t nvr,
                          const T value[], Check check, Write write);
    [[nodiscard]] std::vector<char> capture() const;
    void apply(const std::vector<char>& payload);
    saved_state* owned(fmi2FMUstate state, const char* fn) const;
    saved_state* adopt(fmi2FMUstate* state, const char* fn);

    std::uint64_t tag_;
    std::string name_;
    fmi2CallbackLogger logger_;
    fmi2ComponentEnvironment env_;
    model_info info_;
    std::string guid_;
    std::string resource_dir_;
    std::unique_ptr<model> model_;

    std::vector<std::string> categories_;
    std::vector<bool> enabled_; ///< per category of categories_: debug logging on or off

    phase phase_ = instantiated;
    double start_time_ = 0.0;
    std::optional<double> stop_time_;
    std::optional<double> tolerance_;
    double time_ = 0.0;
    double next_point_ = 0.0;
    bool parameters_dirty_ = true;
    bool outputs_dirty_ = true;
    fmi2Status last_step_status_ = fmi2OK;

    std::vector<std::unique_ptr<saved_state>> states_;
};

} // namespace flm::fmu::detail
