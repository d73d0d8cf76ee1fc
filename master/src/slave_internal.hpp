#pragma once
// What the FMI 2.0 and FMI 3.0 slaves share inside the slave layer: the process-wide register of
// canBeInstantiatedOnlyOncePerProcess instances, the logger's context, and the FMI 3.0 factory.

#include <algorithm>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "flm/master/errors.hpp"
#include "flm/master/slave.hpp"

namespace flm::master::detail {

/// Registers a live instance of the FMU `guid` (guid or instantiationToken); false if one lives.
bool register_only_instance(const std::string& guid);
/// Ends that registration.
void release_only_instance(const std::string& guid);

/// Where an FMU's log messages go, and what the slave remembers of its errors.
struct log_context {
    std::string instance;
    log_level threshold = log_level::warning;
    std::function<void(log_level, const std::string&)> sink;
    std::string last_error; // the FMU's last error message, quoted in exceptions
    const char* call = "";  // the fmi function being called, set before each call
    // The first call during which the FMU logged an error (Error or Fatal) and its message: an FMU
    // that logs an error but returns OK fails later in another call, and the message must name the
    // call that failed first.
    std::string first_error_call;
    std::string first_error;
};

/// What an FMU's log callback does with one message of `status` (named `status_name`; `level` is
/// its level, `error_status` whether it is Error or Fatal): remembered as the last error, or as the
/// first one, and written to the sink when the threshold lets it through. Never throws.
void log_message(log_context& ctx, log_level level, bool error_status, const char* status_name,
                 const char* instance_name, const char* category, const std::string& text) noexcept;

/// What the FMI 2.0 and the FMI 3.0 slave share: the instance's names and sinks, the logger's
/// context, the once-per-process registration, the checks of values and the one place where a
/// failed call becomes an exception.
class slave_common : public slave {
public:
    const std::string& name() const override { return name_; }
    const model_description& description() const override { return md_; }
    slave_common(const slave_common&) = delete;
    slave_common& operator=(const slave_common&) = delete;

protected:
    /// `fmi` is "fmi2" or "fmi3": the prefix of trace lines and of status names in messages.
    /// Throws fmu_error (from `instantiate_fn`) for a second live instance of an FMU that declares
    /// canBeInstantiatedOnlyOncePerProcess.
    slave_common(std::shared_ptr<const fmu> f, std::string instance_name, const slave_options& options,
                 const char* fmi, const char* instantiate_fn);
    ~slave_common() override { release_once(); }

    void release_once();
    void trace(const std::string& call) const {
        std::string line = "["; // appended: GCC 12 warns falsely on "literal" + std::string&& at -O3
        line.append(fmi_).append("] ").append(name_).append(": ").append(call);
        trace_sink_(line);
    }
    /// A usage error when `x` is not a T (`v`'s type).
    template <class T> const T& expect(const value& x, const scalar_variable& v) const {
        if (!std::holds_alternative<T>(x))
            throw error(errc::usage, name_ + "." + v.name + ": value '" + to_string(x) + "' is not of type " +
                                         to_string(v.type));
        return std::get<T>(x);
    }
    /// A Real variable's value as a double: a double, or an int, a float (FMI 3.0 Float32, widened
    /// exactly) or a 64-bit integer; a usage error otherwise.
    double expect_real(const value& x, const scalar_variable& v) const {
        if (const auto* r = std::get_if<double>(&x))
            return *r;
        if (const auto* i = std::get_if<int>(&x))
            return *i;
        if (const auto* f = std::get_if<float>(&x))
            return *f;
        if (const auto* s = std::get_if<std::int64_t>(&x))
            return static_cast<double>(*s);
        if (const auto* u = std::get_if<std::uint64_t>(&x))
            return static_cast<double>(*u);
        return expect<double>(x, v); // throws
    }
    /// An integer variable's value as its type's value (integer_as): an int, std::int64_t or
    /// std::uint64_t within the range of the variable's width. A value out of that range (from a
    /// connection between integer types of different widths, or --set) is an error, never a wrap.
    value expect_integer(const value& x, const scalar_variable& v) const {
        if (std::holds_alternative<int>(x) && v.number == number_type::native)
            return x;
        if (auto in = integer_as(x, v.number))
            return *std::move(in);
        if (std::holds_alternative<int>(x) || std::holds_alternative<std::int64_t>(x) ||
            std::holds_alternative<std::uint64_t>(x))
            throw error(errc::invalid_connection,
                        name_ + "." + v.name + ": value " + to_string(x) + " is outside the range of " +
                            (md_.is_fmi3() ? fmi3_type_name(v.type, v.number) : to_string(v.type)) + " " +
                            integer_range(v.number) + " (it is not wrapped)");
        return expect<int>(x, v); // throws
    }
    /// Throws for the failed call `fn`. When the FMU had logged an error during an earlier call that
    /// it reported as successful, that call is the one named: it is where things went wrong first.
    [[noreturn]] void fail(const char* fn, const std::string& what);
    /// True when not tracing and every variable is a Real (a scalar Float64 for FMI 3.0); then vr_scratch_
    /// holds their value references. (Out-of-range indices are refused by the one-at-a-time path.)
    bool gather_reals(std::span<const std::size_t> indices) {
        if (trace_)
            return false;
        // Decided once per call: an FMI 2.0 FMU (no widths) runs the loop without the width test.
        return has_widths_ ? gather_reals_of<true>(indices) : gather_reals_of<false>(indices);
    }
    template <bool Widths> bool gather_reals_of(std::span<const std::size_t> indices) {
        vr_scratch_.resize(indices.size());
        for (std::size_t k = 0; k < indices.size(); ++k) {
            if (indices[k] >= md_.variables.size() || md_.variables[indices[k]].type != var_type::real ||
                (Widths && (md_.variables[indices[k]].number != number_type::native ||
                            !md_.variables[indices[k]].dimensions.empty())))
                return false;
            vr_scratch_[k] = md_.variables[indices[k]].vr;
        }
        return true;
    }

    /// True when every value is a Real; then real_scratch_ holds them, in order, for one batched set.
    bool gather_real_values(std::span<const value> values) {
        real_scratch_.resize(values.size());
        for (std::size_t k = 0; k < values.size(); ++k) {
            const auto* r = std::get_if<double>(&values[k]);
            if (r == nullptr)
                return false;
            real_scratch_[k] = *r;
        }
        return true;
    }

    std::shared_ptr<const fmu> fmu_;
    const model_description& md_;
    std::string name_;
    const char* fmi_;
    bool trace_;
    std::function<void(const std::string&)> trace_sink_;
    log_context log_;
    bool once_registered_ = false;
    /// Some variable is an FMI 3.0 Float32, Int8..UInt64 or array element (not batched with the
    /// scalar Float64s).
    bool has_widths_ = std::any_of(md_.variables.begin(), md_.variables.end(), [](const scalar_variable& v) {
        return v.number != number_type::native || !v.dimensions.empty();
    });
    double time_ = 0.0;
    std::vector<value_reference> vr_scratch_; ///< reused by get/set: a transfer sweep allocates nothing
    std::vector<double>
        real_scratch_; ///< the Real values of a batched get/set (fmi2Real = fmi3Float64 = double)
};

/// The FMI 3.0 co-simulation slave (fmi3_slave.cpp): the only code that sees fmi3Status.
std::unique_ptr<slave> make_fmi3_slave(std::shared_ptr<const fmu> f, const std::string& instance_name,
                                       const slave_options& options);

} // namespace flm::master::detail
