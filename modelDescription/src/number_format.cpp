#include "flm/fmu/number_format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace flm::fmu {
namespace {

// Correctly rounded digits of |v| with `digits` significant digits: "d.ddd" and the decimal
// exponent, from printf's %e (exact in glibc).
struct decimal {
    std::string digits; ///< significant digits without a point, no trailing zeros removed
    int exponent = 0;   ///< v = 0.d1 d2 ... x 10^(exponent + 1), i.e. d1.d2... x 10^exponent
};

decimal nearest(double v, int digits) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*e", digits - 1, std::fabs(v));
    decimal d;
    const char* p = buf;
    for (; *p != 'e'; ++p) {
        if (*p != '.')
            d.digits += *p;
    }
    d.exponent = std::atoi(p + 1);
    return d;
}

double value_of(const decimal& d, bool negative) {
    const std::string text = (negative ? "-" : "") + d.digits + "e" +
                             std::to_string(d.exponent - (static_cast<int>(d.digits.size()) - 1));
    return std::strtod(text.c_str(), nullptr);
}

// The other neighbour of v among the decimals with as many digits as d: one unit in the last
// place up (when d lies below |v|) or down (when above), with the carry or borrow into the exponent.
decimal other_neighbour(const decimal& d, double v) {
    decimal o = d;
    const bool up = value_of(d, false) < std::fabs(v);
    auto& s = o.digits;
    if (up) {
        int i = static_cast<int>(s.size()) - 1;
        while (i >= 0 && s[static_cast<std::size_t>(i)] == '9')
            s[static_cast<std::size_t>(i--)] = '0';
        if (i < 0) {
            s.insert(s.begin(), '1');
            s.pop_back();
            ++o.exponent;
        } else {
            ++s[static_cast<std::size_t>(i)];
        }
    } else {
        int i = static_cast<int>(s.size()) - 1;
        while (i >= 0 && s[static_cast<std::size_t>(i)] == '0')
            s[static_cast<std::size_t>(i--)] = '9';
        if (i >= 0)
            --s[static_cast<std::size_t>(i)];
        if (s[0] == '0') { // 1000 -> 0999: one digit fewer in front, a 9 at the end
            s.erase(s.begin());
            s.push_back('9');
            --o.exponent;
        }
    }
    return o;
}

// The shortest digits that read back to v; among equally short ones the nearest to v.
decimal shortest(double v) {
    for (int n = 1; n <= 17; ++n) {
        decimal d = nearest(v, n);
        if (value_of(d, v < 0) == v)
            return d;
        // At a power of two the gap below v is half the gap above: the nearest decimal may fall
        // just outside while the second nearest (on the wider side) reads back.
        decimal o = other_neighbour(d, v);
        if (value_of(o, v < 0) == v)
            return o;
    }
    return nearest(v, 17); // 17 digits always read back
}

} // namespace

std::string format_double_portable(double v) {
    if (std::isnan(v))
        return "NaN";
    if (std::isinf(v))
        return v > 0 ? "INF" : "-INF";
    const std::string sign = std::signbit(v) ? "-" : "";
    if (v == 0.0)
        return sign + "0";
    decimal d = shortest(v);
    while (d.digits.size() > 1 && d.digits.back() == '0')
        d.digits.pop_back();
    const int n = static_cast<int>(d.digits.size());
    const int x = d.exponent;

    // std::to_chars without a format: fixed or scientific, whichever is shorter (fixed on a tie).
    std::string exp_text = std::to_string(std::abs(x));
    if (exp_text.size() < 2)
        exp_text.insert(exp_text.begin(), '0');
    const std::size_t sci_length = static_cast<std::size_t>(n) + (n > 1 ? 1 : 0) + 2 + exp_text.size();
    std::size_t fixed_length = 0;
    if (x < 0)
        fixed_length = 2 + static_cast<std::size_t>(-x - 1) + static_cast<std::size_t>(n);
    else
        fixed_length = static_cast<std::size_t>(std::max(n, x + 1)) + (n > x + 1 ? 1 : 0);

    std::string out = sign;
    if (fixed_length > sci_length) {
        out += d.digits[0];
        if (n > 1) {
            out += '.';
            out.append(d.digits, 1);
        }
        out += x < 0 ? "e-" : "e+";
        out += exp_text;
        return out;
    }
    if (x < 0) {
        out += "0.";
        out.append(static_cast<std::size_t>(-x - 1), '0');
        out += d.digits;
        return out;
    }
    if (n > x + 1) {
        out.append(d.digits, 0, static_cast<std::size_t>(x) + 1);
        out += '.';
        out.append(d.digits, static_cast<std::size_t>(x) + 1);
        return out;
    }
    if (n == x + 1)
        return out + d.digits;
    // A whole number written with zeros after its shortest digits: to_chars prints the double's
    // exact integer value here ("as if by printf"), which %.0f gives.
    char buf[320];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
}

std::string format_double(double v) {
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
    if (std::isnan(v))
        return "NaN";
    if (std::isinf(v))
        return v > 0 ? "INF" : "-INF"; // xs:double spellings
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
#else
    // libstdc++ before GCC 11 (the old-glibc build) has no floating-point std::to_chars.
    return format_double_portable(v);
#endif
}

} // namespace flm::fmu
