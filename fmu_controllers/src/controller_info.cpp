#include "controller_info.hpp"

namespace flm::controllers {

fmu::model_info controller_info(const std::string& id, const std::string& description) {
    fmu::model_info info;
    info.model_identifier = id;
    info.model_name = id;
    info.description = description;
    info.experiment = {0.0, 5.0, std::nullopt, 1e-4};
    return info;
}

} // namespace flm::controllers
