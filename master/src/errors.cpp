#include "flm/master/errors.hpp"

#include "flm/master/interruption.hpp"
#include "flm/master/number_format.hpp"

namespace flm::master {

int exit_code(errc code) noexcept {
    switch (code) {
    case errc::usage:
        return 2;
    case errc::bad_archive:
    case errc::bad_model_description:
    case errc::bad_system:
    case errc::bad_input_file:
    case errc::invalid_connection:
    case errc::algebraic_loop:
    case errc::bad_scenario:
        return 3;
    case errc::dl_load_error:
    case errc::model_error:
        return 4;
    case errc::timeout:
        return 6;
    case errc::interrupted:
        return 128 + SIGINT;
    case errc::io_error:
        return 1;
    }
    return 1;
}

const char* to_string(errc code) noexcept {
    switch (code) {
    case errc::usage:
        return "usage";
    case errc::bad_archive:
        return "bad_archive";
    case errc::bad_model_description:
        return "bad_model_description";
    case errc::bad_system:
        return "bad_system";
    case errc::bad_input_file:
        return "bad_input_file";
    case errc::invalid_connection:
        return "invalid_connection";
    case errc::algebraic_loop:
        return "algebraic_loop";
    case errc::bad_scenario:
        return "bad_scenario";
    case errc::dl_load_error:
        return "dl_load_error";
    case errc::model_error:
        return "model_error";
    case errc::io_error:
        return "io_error";
    case errc::timeout:
        return "timeout";
    case errc::interrupted:
        return "interrupted";
    }
    return "unknown";
}

std::string fmu_error::format_time(double t) {
    return format_real(t);
}

nonfinite_error::nonfinite_error(std::string instance, std::string function, std::string variable,
                                 double time, double value)
    : fmu_error(errc::model_error, std::move(instance), std::move(function), time,
                variable + " = " + format_real(value) + ": a non-finite value"),
      variable_(std::move(variable)), value_(value) {}

interrupted_error::interrupted_error(int signal, double time)
    : error(errc::interrupted,
            "interrupted by " + interruption::signal_name(signal) + " at t=" + format_real(time)),
      signal_(signal), time_(time) {}

int exit_code(const error& e) noexcept {
    if (const auto* i = dynamic_cast<const interrupted_error*>(&e))
        return 128 + i->signal();
    return exit_code(e.code());
}

} // namespace flm::master
