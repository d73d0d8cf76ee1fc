#include "flm/fmu/model.hpp"

namespace flm::fmu {

const std::vector<log_category>& framework_log_categories() {
    static const std::vector<log_category> categories = {
        {"logStatusWarning", "Warnings"},
        {"logStatusError", "Errors (always logged)"},
        {"logStatusFatal", "Fatal errors (always logged)"},
        {"logCalls", "Every FMI function call (fmi2* or fmi3*)"},
    };
    return categories;
}

variable_builder model::parameter(std::string name, double* v) {
    return table_.add(std::move(name), v, causality::parameter, variability::fixed);
}
variable_builder model::parameter(std::string name, int* v) {
    return table_.add(std::move(name), v, causality::parameter, variability::fixed);
}
variable_builder model::parameter(std::string name, bool* v) {
    return table_.add(std::move(name), v, causality::parameter, variability::fixed);
}
variable_builder model::parameter(std::string name, std::string* v) {
    return table_.add(std::move(name), v, causality::parameter, variability::fixed);
}
variable_builder model::tunable_parameter(std::string name, double* v) {
    return table_.add(std::move(name), v, causality::parameter, variability::tunable);
}
variable_builder model::calculated_parameter(std::string name, double* v) {
    return table_.add(std::move(name), v, causality::calculated_parameter, variability::fixed);
}
variable_builder model::input(std::string name, double* v) {
    return table_.add(std::move(name), v, causality::input, variability::continuous);
}
variable_builder model::output(std::string name, double* v) {
    return table_.add(std::move(name), v, causality::output, variability::continuous);
}
variable_builder model::local(std::string name, double* v) {
    return table_.add(std::move(name), v, causality::local, variability::continuous);
}

void model::log(log_level level, std::string_view category, std::string_view text) const {
    if (ctx_.log)
        ctx_.log(level, category, text);
}

} // namespace flm::fmu
