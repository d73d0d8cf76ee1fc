#pragma once
// Error type of the master above the slave layer (STYLE 6.4, after libcosim's cosim::error).
// Only slave.cpp sees fmi2Status; everything above it throws flm::master::error with a code.

#include <optional>
#include <stdexcept>
#include <string>

namespace flm::master {

/// What went wrong, coarse enough to choose an exit code.
enum class errc {
    usage,                 ///< bad command line
    bad_archive,           ///< unreadable or unsafe zip (.fmu / .ssp)
    bad_model_description, ///< modelDescription.xml is malformed or violates FMI 2.0
    bad_system,            ///< .ssd / .ssp content outside the subset or malformed
    bad_input_file,        ///< input CSV or other data file
    invalid_connection,    ///< a connection or parameter that cannot be made
    algebraic_loop,        ///< a direct-feedthrough cycle under Gauss-Seidel
    bad_scenario,          ///< inconsistent experiment (times, step sizes)
    dl_load_error,         ///< the FMU's shared library cannot be loaded or lacks functions
    model_error,           ///< the FMU returned fmi2Error/fmi2Fatal/fmi2Discard/fmi2Pending
    io_error,              ///< the master could not write its output
    timeout,               ///< wall-clock limit exceeded
    interrupted,           ///< SIGINT, SIGTERM or SIGHUP asked the run to stop (interrupted_error)
};

/// Process exit code for an error category: 2 usage, 3 bad input file, 4 FMU error, 6 timeout,
/// 130 interrupted (the exit_code(const error&) overload gives 128 + the actual signal), 1 anything
/// else (output could not be written).
int exit_code(errc code) noexcept;

/// Name of the code for messages ("bad_archive").
const char* to_string(errc code) noexcept;

class error : public std::runtime_error {
public:
    error(errc code, const std::string& message) : std::runtime_error(message), code_(code) {}
    errc code() const noexcept { return code_; }

private:
    errc code_;
};

/// An error raised by one FMU instance, with the fmi2 function and the simulation time, so that
/// the partial-result line can say `<instance> <fmi2 function> at t=<time>: <message>`.
class fmu_error : public error {
public:
    fmu_error(errc code, std::string instance, std::string function, double time, std::string message)
        : error(code, instance + ": " + function + " at t=" + format_time(time) + ": " + message),
          instance_(std::move(instance)), function_(std::move(function)), time_(time),
          detail_(std::move(message)) {}
    const std::string& instance() const noexcept { return instance_; }
    const std::string& function() const noexcept { return function_; }
    double time() const noexcept { return time_; }
    const std::string& detail() const noexcept { return detail_; }

private:
    static std::string format_time(double t);
    std::string instance_;
    std::string function_;
    double time_;
    std::string detail_;
};

/// A Real output or transferred value that became NaN or +-Inf (fixed_step_algorithm), named as
/// `instance.variable`; function() is the call that returned it ("fmi2GetReal", "fmi3GetFloat64",
/// "fmi3GetFloat32") or, for a value a connection's transformation made non-finite, the setter it
/// was meant for.
class nonfinite_error : public fmu_error {
public:
    nonfinite_error(std::string instance, std::string function, std::string variable, double time,
                    double value);
    /// `instance.variable`
    const std::string& variable() const noexcept { return variable_; }
    double value() const noexcept { return value_; }

private:
    std::string variable_;
    double value_;
};

/// A run stopped by a signal (interruption.hpp) at simulation time `time`. Its message is the
/// partial-result reason: "interrupted by SIGTERM at t=0.35".
class interrupted_error : public error {
public:
    interrupted_error(int signal, double time);
    int signal() const noexcept { return signal_; }
    double time() const noexcept { return time_; }

private:
    int signal_;
    double time_;
};

/// The exit code for `e`: 128 + signal for an interrupted_error, else exit_code(e.code()).
int exit_code(const error& e) noexcept;

} // namespace flm::master

/// Caller-mistake check that names the failed expression (libcosim's COSIM_INPUT_CHECK).
#define FLM_INPUT_CHECK(expr)                                                                                \
    do {                                                                                                     \
        if (!(expr))                                                                                         \
            throw ::flm::master::error(::flm::master::errc::usage, "input check failed: " #expr);            \
    } while (false)
