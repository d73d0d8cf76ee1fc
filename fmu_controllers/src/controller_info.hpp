#pragma once
// Every controller FMU's model_info (co-simulation, the paper's default experiment), apart from
// controller_model.hpp so that the FMUs without Eigen (flm_pd, flm_step) do not compile it.

#include <string>

#include "flm/fmu/model.hpp"

namespace flm::controllers {

/// Every controller's model_info: co-simulation, the paper's default experiment.
[[nodiscard]] fmu::model_info controller_info(const std::string& id, const std::string& description);

} // namespace flm::controllers
