#include "flm/fmu/number_format.hpp"

#include <charconv>
#include <cmath>

namespace flm::fmu {

std::string format_double(double v) {
    if (std::isnan(v))
        return "NaN";
    if (std::isinf(v))
        return v > 0 ? "INF" : "-INF"; // xs:double spellings
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
}

} // namespace flm::fmu
