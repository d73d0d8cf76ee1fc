#include "flm/fmu/model.hpp"

#include <string>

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

variable_group& variable_group::unit(const std::string& u) {
    for (auto& m : members_)
        m.unit(u);
    return *this;
}
variable_group& variable_group::display_unit(const std::string& u) {
    for (auto& m : members_)
        m.display_unit(u);
    return *this;
}
variable_group& variable_group::describe(const std::string& text) {
    for (auto& m : members_)
        m.describe(text);
    return *this;
}
variable_group& variable_group::min(double v) {
    for (auto& m : members_)
        m.min(v);
    return *this;
}
variable_group& variable_group::max(double v) {
    for (auto& m : members_)
        m.max(v);
    return *this;
}

namespace {

void require_entries(std::string_view name, const real_matrix& m) {
    if (m.data == nullptr || m.rows == 0 || m.cols == 0)
        throw declaration_error("indexed variable '" + std::string(name) + "' has no entries");
}

} // namespace

variable_builder model::declare(declared_as kind, std::string name, double* v) {
    switch (kind) {
    case declared_as::parameter:
        return parameter(std::move(name), v);
    case declared_as::calculated_parameter:
        return calculated_parameter(std::move(name), v);
    case declared_as::local:
        break;
    }
    return local(std::move(name), v);
}

variable_group model::matrix_variables(declared_as kind, std::string_view name, real_matrix m) {
    require_entries(name, m);
    variable_group g;
    for (std::size_t i = 0; i < m.rows; ++i)
        for (std::size_t j = 0; j < m.cols; ++j)
            g.members_.push_back(declare(
                kind, std::string(name) + "[" + std::to_string(i + 1) + "," + std::to_string(j + 1) + "]",
                m.at(i, j)));
    return g;
}

variable_group model::vector_variables(declared_as kind, std::string_view name, real_matrix v,
                                       index_style style) {
    require_entries(name, v);
    if (v.rows != 1 && v.cols != 1)
        throw declaration_error("indexed variable '" + std::string(name) + "' is a " +
                                std::to_string(v.rows) + "x" + std::to_string(v.cols) +
                                " matrix, not a vector");
    const bool column = v.cols == 1;
    const std::size_t n = column ? v.rows : v.cols;
    variable_group g;
    for (std::size_t k = 0; k < n; ++k) {
        const std::string index = std::to_string(k + 1);
        std::string entry =
            std::string(name) + (style == index_style::brackets ? "[" + index + "]" : "_" + index);
        g.members_.push_back(declare(kind, std::move(entry), column ? v.at(k, 0) : v.at(0, k)));
    }
    return g;
}

void model::log(log_level level, std::string_view category, std::string_view text) const {
    if (ctx_.log)
        ctx_.log(level, category, text);
}

} // namespace flm::fmu
