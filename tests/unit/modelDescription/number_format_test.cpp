// format_double_portable (printf/strtod) against std::to_chars: the old-glibc build of every FMU
// formats numbers with it (its GUID and messages too), so the text must be byte-identical.

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flm/fmu/number_format.hpp"

namespace {

std::string reference(double v) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
}

void expect_same(double v) {
    if (!std::isfinite(v))
        return; // the special spellings are checked on their own
    ASSERT_EQ(flm::fmu::format_double_portable(v), reference(v))
        << "bits " << std::bit_cast<std::uint64_t>(v);
}

TEST(number_format, special_values_use_xs_double_spellings) {
    EXPECT_EQ(flm::fmu::format_double_portable(std::numeric_limits<double>::quiet_NaN()), "NaN");
    EXPECT_EQ(flm::fmu::format_double_portable(std::numeric_limits<double>::infinity()), "INF");
    EXPECT_EQ(flm::fmu::format_double_portable(-std::numeric_limits<double>::infinity()), "-INF");
    EXPECT_EQ(flm::fmu::format_double(std::numeric_limits<double>::quiet_NaN()), "NaN");
}

TEST(number_format, zeros_extremes_and_subnormals_match_to_chars) {
    using lim = std::numeric_limits<double>;
    for (const double v : {0.0,
                           -0.0,
                           lim::min(),
                           -lim::min(),
                           lim::max(),
                           -lim::max(),
                           lim::denorm_min(),
                           -lim::denorm_min(),
                           lim::epsilon(),
                           1.0,
                           -1.0,
                           0.1,
                           0.2,
                           0.3,
                           1e-4,
                           1e-5,
                           1e-7,
                           1e21,
                           1e22,
                           1e23,
                           123456789012345680000.0,
                           9007199254740993.0,
                           5e-324,
                           2.2250738585072009e-308,
                           4.9406564584124654e-324,
                           1.7976931348623157e308,
                           0.1 + 0.2,
                           1.0 / 3.0,
                           2.0 / 3.0}) {
        expect_same(v);
    }
    // Every subnormal exponent range: mantissas 1, 2, 3 ... and the largest ones.
    for (std::uint64_t m = 1; m < 5000; ++m) {
        expect_same(std::bit_cast<double>(m));
        expect_same(std::bit_cast<double>((std::uint64_t{1} << 52) - m));
    }
}

TEST(number_format, integers_and_powers_match_to_chars) {
    for (long long i = -20000; i <= 20000; ++i)
        expect_same(static_cast<double>(i));
    for (int e = -1074; e <= 1023; ++e) {
        const double p = std::ldexp(1.0, e);
        expect_same(p);
        expect_same(-p);
        expect_same(std::nextafter(p, 0.0));
        expect_same(std::nextafter(p, 2 * p));
    }
    for (int e = -323; e <= 308; ++e) {
        const double p = std::pow(10.0, e);
        expect_same(p);
        expect_same(std::nextafter(p, 0.0));
        expect_same(std::nextafter(p, 2 * p));
        expect_same(3 * p);
    }
    double big = 1.0;
    for (int i = 0; i < 70; ++i, big *= 3.0) // odd integers past 2^53, fixed and scientific
        expect_same(big);
}

TEST(number_format, random_doubles_match_to_chars) {
    std::mt19937_64 rng(20250520);
    int finite = 0;
    for (int i = 0; i < 100000; ++i) {
        const double v = std::bit_cast<double>(rng());
        if (!std::isfinite(v))
            continue;
        expect_same(v);
        ++finite;
    }
    // Values of the size the FMUs print: parameters, times and steps.
    std::uniform_real_distribution<double> small(-1e3, 1e3);
    for (int i = 0; i < 40000; ++i) {
        const double v = small(rng);
        expect_same(v);
        expect_same(v * 1e-6);
        expect_same(std::round(v * 1e4) / 1e4);
    }
    EXPECT_GT(finite, 99000);
}

} // namespace
