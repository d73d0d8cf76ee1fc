#pragma once
// What the FMI 2.0 and FMI 3.0 slaves share inside the slave layer: the process-wide register of
// canBeInstantiatedOnlyOncePerProcess instances, the logger's context, and the FMI 3.0 factory.

#include <functional>
#include <memory>
#include <string>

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

/// The FMI 3.0 co-simulation slave (fmi3_slave.cpp): the only code that sees fmi3Status.
std::unique_ptr<slave> make_fmi3_slave(std::shared_ptr<const fmu> f, const std::string& instance_name,
                                       const slave_options& options);

} // namespace flm::master::detail
