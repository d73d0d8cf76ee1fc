#pragma once
// One FMU instance: the model, the call-sequence state, time, logging and saved FMU states. The
// class follows neither C API: the fmi2 and fmi3 entry points are thin calls into it through
// instance::call(), and only they see the standards' C types and status enums.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "call_state.hpp"
#include "flm/fmu/model.hpp"
#include "flm/fmu/standard.hpp"

namespace flm::fmu::detail {

/// The outcome of a call; its values equal fmi2Status and fmi3Status from OK to Fatal.
enum class status : int { ok = 0, warning = 1, discard = 2, error = 3, fatal = 4 };

/// Hands one finished message to the importer's callback. Must not throw.
using log_function = std::function<void(status, const char* category, const char* message)>;

/// What an fmi2Instantiate or fmi3InstantiateCoSimulation call asks for, in neutral types.
struct instance_request {
    fmi_standard standard = fmi_standard::fmi2;
    const char* function = "";   ///< the instantiating function, named in messages
    const char* name = nullptr;  ///< instanceName
    const char* token = nullptr; ///< the GUID (FMI 2.0) or the instantiationToken (FMI 3.0)
    std::string resource_dir;    ///< a local folder; empty when none was given
    log_function log;            ///< empty when the importer gave no callback (FMI 3.0 allows it)
    bool logging_on = false;
};

struct saved_state {
    std::vector<char> payload;
};

class instance {
public:
    /// Returns nullptr (after logging through `request.log` where possible) on failure.
    static instance* create(const instance_request& request) noexcept;
    /// Logs why an instantiation is refused before an instance exists.
    static void refuse_instantiation(const instance_request& request, const std::string& why) noexcept;
    /// The instance behind a handle of `standard`, or nullptr for NULL, a foreign pointer, an
    /// instance of another FMU or an instance made through the other standard.
    static instance* from(void* handle, fmi_standard standard) noexcept;
    ~instance();
    instance(const instance&) = delete;
    instance& operator=(const instance&) = delete;

    /// Runs `body` if the current phase allows it, turning every exception into a status.
    template <class Body> status call(const char* fn, phase_mask allowed_phases, Body&& body) noexcept {
        if ((phase_ & allowed_phases) == 0U)
            return refuse(fn);
        try {
            log_call(fn);
            const status s = body();
            if (s == status::error)
                phase_ = error_state;
            return s;
        } catch (...) {
            return fail(fn, std::current_exception());
        }
    }

    // Each throws flm::fmu::error on bad arguments; `fn` names the C function in messages.
    status set_debug_logging(bool on, std::size_t n, const char* const categories[]);
    status setup_experiment(bool tol_defined, double tol, double start, bool stop_defined, double stop);
    status enter_initialization_mode();
    status exit_initialization_mode();
    status terminate();
    status reset();

    status get_real(const char* fn, const unsigned vr[], std::size_t nvr, double value[]);
    status get_integer(const char* fn, const unsigned vr[], std::size_t nvr, int value[]);
    status get_boolean(const char* fn, const unsigned vr[], std::size_t nvr, int value[]);  ///< fmi2Boolean
    status get_boolean(const char* fn, const unsigned vr[], std::size_t nvr, bool value[]); ///< fmi3Boolean
    status get_string(const char* fn, const unsigned vr[], std::size_t nvr, const char* value[]);
    status set_real(const char* fn, const unsigned vr[], std::size_t nvr, const double value[]);
    status set_integer(const char* fn, const unsigned vr[], std::size_t nvr, const int value[]);
    status set_boolean(const char* fn, const unsigned vr[], std::size_t nvr, const int value[]);
    status set_boolean(const char* fn, const unsigned vr[], std::size_t nvr, const bool value[]);
    status set_string(const char* fn, const unsigned vr[], std::size_t nvr, const char* const value[]);
    /// A getter or setter of a type no variable has (FMI 3.0 Float32, Int8, Binary, ...): OK for
    /// nvr == 0, otherwise an error naming the first value reference and its real type.
    status no_variable_of_type(const char* fn, const unsigned vr[], std::size_t nvr, std::string_view type);
    status do_step(double t, double h);

    status get_fmu_state(const char* fn, void** state);
    status set_fmu_state(const char* fn, void* state);
    status free_fmu_state(const char* fn, void** state);
    status serialized_size(const char* fn, void* state, std::size_t* size);
    status serialize(const char* fn, void* state, void* bytes, std::size_t size);
    status deserialize(const char* fn, const void* bytes, std::size_t size, void** state);

    /// End of the last successful step (the start time before the first).
    [[nodiscard]] double time() const { return time_; }
    [[nodiscard]] status last_step_status() const { return last_step_status_; }

    /// Logs through the importer's callback; errors and fatals always, the rest when enabled.
    void log(status s, std::string_view category, std::string_view text) noexcept;

private:
    instance(instance_request request, model_info info);
    status refuse(const char* fn) noexcept;
    status fail(const char* fn, const std::exception_ptr& e) noexcept;
    void log_call(const char* fn) noexcept;
    [[nodiscard]] bool category_enabled(std::string_view category) const noexcept;
    [[nodiscard]] std::string_view type_name(var_type t) const;
    void make_model();
    void refresh();
    [[nodiscard]] const variable* find_variable(unsigned vr) const;
    [[nodiscard]] const variable& lookup(const char* fn, unsigned vr, var_type expected) const;
    void check_settable(const char* fn, const variable& v) const;
    template <class T, class Read>
    status get_values(const char* fn, var_type type, const unsigned vr[], std::size_t nvr, T value[],
                      Read read);
    template <class T, class Check, class Write>
    status set_values(const char* fn, var_type type, const unsigned vr[], std::size_t nvr, const T value[],
                      Check check, Write write);
    [[nodiscard]] std::vector<char> capture() const;
    void apply(const std::vector<char>& payload, bool trusted);
    saved_state* owned(void* state, const char* fn) const;
    saved_state* adopt(void** state, const char* fn);

    std::uint64_t tag_; ///< first member: instance::from reads it before trusting the handle
    fmi_standard standard_;
    std::string name_;
    log_function log_;
    model_info info_;
    std::string guid_;
    std::string resource_dir_;
    std::unique_ptr<model> model_;
    std::optional<variable> time_variable_; ///< FMI 3.0's independent variable, bound to time_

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
    status last_step_status_ = status::ok;

    std::vector<std::unique_ptr<saved_state>> states_;
};

} // namespace flm::fmu::detail
