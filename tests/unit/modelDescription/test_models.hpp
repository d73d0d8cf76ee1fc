#pragma once
// A model whose declarations the tests make from outside: the protected declaration calls of
// flm::fmu::model are made public here, and the bound members are plain arrays.

#include <array>
#include <string>

#include "flm/fmu/model.hpp"

namespace flm_test {

class open_model final : public flm::fmu::model {
public:
    open_model() : model(flm::fmu::model_context{}) {}
    using model::calculated_parameter;
    using model::input;
    using model::local;
    using model::output;
    using model::parameter;
    using model::tunable_parameter;
    void do_step(double /*t*/, double /*h*/) override {}

    std::array<double, 16> r{};
    std::array<int, 4> i{};
    std::array<bool, 4> b{};
    std::array<std::string, 4> s{};
};

inline flm::fmu::model_info small_info(std::string id = "flm_unit_model") {
    flm::fmu::model_info info;
    info.model_identifier = id;
    info.model_name = id;
    info.description = "unit-test model";
    return info;
}

} // namespace flm_test
