#pragma once
// The GUID is a hash of the interface, so that it changes exactly when the interface does.

#include <string>

#include "flm/fmu/model.hpp"

namespace flm::fmu {

/// Canonical text of the interface: model facts, every variable attribute and start value.
[[nodiscard]] std::string canonical_interface(const model_info& info, const variable_table& table);

/// "{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}" from two FNV-1a 64-bit hashes of the canonical text.
[[nodiscard]] std::string interface_guid(const model_info& info, const variable_table& table);

} // namespace flm::fmu
