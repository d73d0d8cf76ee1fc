#pragma once
// The GUID (FMI 2.0) and the instantiationToken (FMI 3.0) are hashes of the interface, so that
// they change exactly when the interface does. The two standards give different values for the
// same table: an FMU state or an instance of one cannot pass for one of the other.

#include <cstdint>
#include <string>

#include "flm/fmu/model.hpp"
#include "flm/fmu/standard.hpp"

namespace flm::fmu {

/// Canonical text of the interface: the standard, model facts, every variable attribute and start value.
[[nodiscard]] std::string canonical_interface(const model_info& info, const variable_table& table,
                                              fmi_standard standard = fmi_standard::fmi2);

/// "{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}" from two FNV-1a 64-bit hashes of the canonical text.
[[nodiscard]] std::string interface_guid(const model_info& info, const variable_table& table,
                                         fmi_standard standard = fmi_standard::fmi2);

/// A non-zero 64-bit tag of a GUID: the first word of every instance, so that a handle of another
/// FMU (or of the other standard) is recognised as foreign.
[[nodiscard]] std::uint64_t instance_tag(const std::string& guid);

} // namespace flm::fmu
