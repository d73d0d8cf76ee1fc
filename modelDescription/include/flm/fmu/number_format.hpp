#pragma once

#include <string>

namespace flm::fmu {

/// Shortest decimal text that reads back to exactly the same double (std::to_chars).
/// NaN, INF and -INF are written in the xs:double spellings.
[[nodiscard]] std::string format_double(double v);

/// The same text as format_double, computed with printf/strtod only: what format_double uses where
/// the C++ library has no floating-point std::to_chars (libstdc++ before GCC 11, the old-glibc build).
[[nodiscard]] std::string format_double_portable(double v);

} // namespace flm::fmu
