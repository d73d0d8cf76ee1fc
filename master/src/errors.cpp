#include "flm/master/errors.hpp"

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
    }
    return "unknown";
}

std::string fmu_error::format_time(double t) {
    return format_real(t);
}

} // namespace flm::master
