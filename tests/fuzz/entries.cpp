#include "entries.hpp"

namespace flm::fuzz {

entry_fn entry_named(std::string_view name) {
    if (name == "model_description")
        return &model_description;
    if (name == "archive")
        return &archive;
    if (name == "ssp")
        return &ssp;
    if (name == "input_csv")
        return &input_csv;
    if (name == "fmu_state")
        return &fmu_state;
    return nullptr;
}

} // namespace flm::fuzz
