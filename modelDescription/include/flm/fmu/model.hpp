#pragma once
// The base class a model author subclasses: declare variables in the constructor, write the
// equations in update_parameters/update_outputs/do_step. The framework does everything else.

#include <concepts>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flm/fmu/errors.hpp"
#include "flm/fmu/state_io.hpp"
#include "flm/fmu/variable_table.hpp"

namespace flm::fmu {
namespace detail {
class instance;
}

enum class log_level { info, warning, error };

/// A dense matrix (or vector) of doubles in a model's memory: entry (i, j) (0-based) is at
/// data[i * row_stride + j * col_stride]. Eigen types convert through real_matrix_of; the framework
/// itself needs no Eigen.
struct real_matrix {
    double* data = nullptr;
    std::size_t rows = 0;
    std::size_t cols = 0;
    std::ptrdiff_t row_stride = 1;
    std::ptrdiff_t col_stride = 1;
    [[nodiscard]] double* at(std::size_t i, std::size_t j) const {
        return data + static_cast<std::ptrdiff_t>(i) * row_stride +
               static_cast<std::ptrdiff_t>(j) * col_stride;
    }
};

/// Any dense type with data(), rows(), cols(), rowStride() and colStride() (Eigen's matrices, vectors,
/// maps and blocks of them).
template <class M>
concept dense_matrix = requires(M& m) {
    { m.data() } -> std::convertible_to<double*>;
    m.rows();
    m.cols();
    m.rowStride();
    m.colStride();
};

template <dense_matrix M> [[nodiscard]] real_matrix real_matrix_of(M& m) {
    return {m.data(), static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols()),
            static_cast<std::ptrdiff_t>(m.rowStride()), static_cast<std::ptrdiff_t>(m.colStride())};
}

/// How the indexed declarations name entry i (1-based): "name[i]" (FMI's structured naming, the
/// default) or "name_i" (a subscript, e.g. the LQR gains K_1 ... K_4).
enum class index_style { brackets, subscript };

/// What each entry of an indexed declaration is (the model's declaration of the same name).
enum class declared_as { parameter, calculated_parameter, local };

/// The variables of one indexed declaration, in declaration order; each call applies to all of them.
class variable_group {
public:
    variable_group& unit(const std::string& u);
    variable_group& display_unit(const std::string& u);
    variable_group& describe(const std::string& text);
    variable_group& min(double v);
    variable_group& max(double v);
    [[nodiscard]] std::size_t size() const { return members_.size(); }

private:
    friend class model;
    std::vector<variable_builder> members_;
};

/// What an instance hands its model: a noexcept log sink and where the resources are.
struct model_context {
    std::function<void(log_level, std::string_view category, std::string_view text)> log;
    std::string resource_dir; ///< local path from fmuResourceLocation; may be empty
};

struct default_experiment {
    double start_time = 0.0;
    double stop_time = 1.0;
    std::optional<double> tolerance;
    double step_size = 1e-3;
};

struct capabilities {
    bool can_handle_variable_step = true;
    bool can_interpolate_inputs = false;
    unsigned max_output_derivative_order = 0;
    bool can_get_and_set_fmu_state = true;
    bool can_serialize_fmu_state = true;
};

struct log_category {
    std::string name;
    std::string description;
};

/// The categories every FMU of this framework declares, before the model's own.
[[nodiscard]] const std::vector<log_category>& framework_log_categories();

/// Static facts about a model: everything in modelDescription.xml that is not a variable.
struct model_info {
    std::string model_identifier;
    std::string model_name;
    std::string description;
    default_experiment experiment;
    capabilities caps;
    /// Model-specific log categories, added to the framework's own.
    std::vector<log_category> extra_log_categories;
};

class model {
public:
    explicit model(model_context ctx) : ctx_(std::move(ctx)) {}
    virtual ~model() = default;
    model(const model&) = delete;
    model& operator=(const model&) = delete;

    /// fmi2SetupExperiment's arguments (tolerance and stop time when defined).
    virtual void setup_experiment(double start_time, std::optional<double> stop_time,
                                  std::optional<double> tolerance) {
        (void)start_time;
        (void)stop_time;
        (void)tolerance;
    }
    virtual void enter_initialization_mode() {}
    /// Called after update_parameters/update_outputs, when initial values are final.
    virtual void exit_initialization_mode() {}
    /// Recompute calculated parameters after a parameter changed (lazy: before the next
    /// fmi2Get*, fmi2ExitInitializationMode or fmi2DoStep).
    virtual void update_parameters() {}
    /// Recompute outputs with direct feedthrough after an input or parameter changed.
    virtual void update_outputs() {}
    /// Advance from t to t + h. Inputs hold their last set values.
    virtual void do_step(double t, double h) = 0;
    virtual void terminate() {}

    /// Internals beyond the declared variables (integrator state, controller state, ...).
    virtual void save_internal_state(state_writer& w) const { (void)w; }
    virtual void load_internal_state(state_reader& r) { (void)r; }
    /// FMU-state contract: after a save or a restore the model continues from exactly the
    /// saved state (e.g. an integrator is re-initialised at the next step).
    virtual void fmu_state_saved() {}
    virtual void fmu_state_restored() {}

    [[nodiscard]] const variable_table& variables() const { return table_; }
    [[nodiscard]] variable_table& variables() { return table_; }

protected:
    // Declarations. Each binds one member; its constructed value is the start value.
    variable_builder parameter(std::string name, double* v); ///< fixed, exact
    variable_builder parameter(std::string name, int* v);
    variable_builder parameter(std::string name, bool* v);
    variable_builder parameter(std::string name, std::string* v);
    variable_builder tunable_parameter(std::string name, double* v);
    variable_builder calculated_parameter(std::string name, double* v); ///< fixed, calculated
    variable_builder input(std::string name, double* v);                ///< continuous
    variable_builder output(std::string name, double* v);               ///< continuous, calculated
    variable_builder local(std::string name, double* v);

    /// One variable per entry of a matrix, named name[i,j] (1-based), declared row by row.
    /// @throws declaration_error for an empty matrix or a name already declared.
    variable_group matrix_variables(declared_as kind, std::string_view name, real_matrix m);
    /// One variable per entry of a row or column vector, named name[i] (or name_i).
    /// @throws declaration_error unless m has one row or one column (and is not empty).
    variable_group vector_variables(declared_as kind, std::string_view name, real_matrix v,
                                    index_style style = index_style::brackets);
    template <dense_matrix M> variable_group matrix_variables(declared_as kind, std::string_view name, M& m) {
        return matrix_variables(kind, name, real_matrix_of(m));
    }
    template <dense_matrix V>
    variable_group vector_variables(declared_as kind, std::string_view name, V& v,
                                    index_style style = index_style::brackets) {
        return vector_variables(kind, name, real_matrix_of(v), style);
    }
    /// Fixed parameters name[i,j] bound to the entries of m, e.g. matrix_parameter("A_k", A).
    template <dense_matrix M> variable_group matrix_parameter(std::string_view name, M& m) {
        return matrix_variables(declared_as::parameter, name, real_matrix_of(m));
    }
    /// Fixed parameters name[i] bound to the entries of a vector, e.g. vector_parameter("B_k", B).
    template <dense_matrix V> variable_group vector_parameter(std::string_view name, V& v) {
        return vector_variables(declared_as::parameter, name, real_matrix_of(v));
    }

    void log(log_level level, std::string_view category, std::string_view text) const;
    /// True between fmi2EnterInitializationMode and fmi2ExitInitializationMode: initial
    /// states follow their parameters only then.
    [[nodiscard]] bool initializing() const { return initializing_; }

private:
    friend class detail::instance;
    variable_builder declare(declared_as kind, std::string name, double* v);
    bool initializing_ = false;
    model_context ctx_;
    variable_table table_;
};

// Each FMU's model file defines these two (one model per binary).
[[nodiscard]] model_info describe_model();
[[nodiscard]] std::unique_ptr<model> create_model(model_context ctx);

} // namespace flm::fmu
