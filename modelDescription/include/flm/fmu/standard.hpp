#pragma once
// The FMI versions one binary of this framework serves at the same time.

#include <string_view>

namespace flm::fmu {

/// Which standard an artifact, a GUID or an instance follows.
enum class fmi_standard { fmi2, fmi3 };

/// "2.0" or "3.0", as fmi2GetVersion/fmi3GetVersion and the fmiVersion attribute write it.
[[nodiscard]] constexpr std::string_view version_text(fmi_standard s) {
    return s == fmi_standard::fmi2 ? "2.0" : "3.0";
}

} // namespace flm::fmu
