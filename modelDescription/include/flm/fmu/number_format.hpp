#pragma once

#include <string>

namespace flm::fmu {

/// Shortest decimal text that reads back to exactly the same double (std::to_chars).
[[nodiscard]] std::string format_double(double v);

} // namespace flm::fmu
