// Units (FMI 2.0 / SSP 1.0 BaseUnit) and the transforms connections apply.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/units.hpp"
#include "flm/master/value_transform.hpp"

using namespace flm::master;

namespace {

unit make(const std::string& name, std::array<int, 8> exponents, double factor = 1.0, double offset = 0.0) {
    unit u;
    u.name = name;
    u.exponents = exponents;
    u.factor = factor;
    u.offset = offset;
    return u;
}

const unit rad = make("rad", {0, 0, 0, 0, 0, 0, 0, 1});
const unit deg = make("deg", {0, 0, 0, 0, 0, 0, 0, 1}, std::numbers::pi / 180);
const unit kelvin = make("K", {0, 0, 0, 0, 1, 0, 0, 0});
const unit celsius = make("degC", {0, 0, 0, 0, 1, 0, 0, 0}, 1.0, 273.15);
const unit fahrenheit = make("degF", {0, 0, 0, 0, 1, 0, 0, 0}, 5.0 / 9.0, 273.15 - 32.0 * 5.0 / 9.0);
const unit metre = make("m", {0, 1, 0, 0, 0, 0, 0, 0});

TEST(units, conversion_by_factor_and_by_offset) {
    EXPECT_NEAR(unit_conversion(deg, rad)(90.0), std::numbers::pi / 2, 1e-15);
    EXPECT_NEAR(unit_conversion(rad, deg)(std::numbers::pi), 180.0, 1e-12);
    EXPECT_DOUBLE_EQ(unit_conversion(celsius, kelvin)(25.0), 298.15);
    EXPECT_DOUBLE_EQ(unit_conversion(kelvin, celsius)(0.0), -273.15);
    // Both with offsets: 100 degC = 212 degF, -40 = -40 (to round-off of the factors 5/9).
    EXPECT_NEAR(unit_conversion(celsius, fahrenheit)(100.0), 212.0, 1e-12);
    EXPECT_NEAR(unit_conversion(celsius, fahrenheit)(-40.0), -40.0, 1e-12);
    EXPECT_TRUE(unit_conversion(rad, rad).is_identity());
}

TEST(units, different_base_units_are_refused_naming_both) {
    try {
        (void)unit_conversion(metre, rad);
        FAIL();
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::invalid_connection);
        EXPECT_STREQ(e.what(), "cannot convert from unit 'm' (m) to 'rad' (rad): their base units differ");
    }
    unit none = make("thing", {});
    none.has_base_unit = false;
    EXPECT_THROW((void)unit_conversion(none, rad), error);
    EXPECT_THROW((void)unit_conversion(rad, make("zero", {0, 0, 0, 0, 0, 0, 0, 1}, 0.0)), error);
    EXPECT_EQ(base_unit_text(make("V", {1, 2, -3, -1, 0, 0, 0, 0})), "kg.m2.s-3.A-1");
    EXPECT_EQ(base_unit_text(celsius), "K + 273.15");
}

TEST(units, fmi_unit_definitions) {
    const unit u = unit_from({"degC", {{"K", 1}, {"offset", 273.15}}});
    EXPECT_EQ(u.exponents, kelvin.exponents);
    EXPECT_EQ(u.offset, 273.15);
    EXPECT_FALSE(unit_from({"thing", {}}).has_base_unit);
    const std::vector<unit> first = {deg};
    const std::vector<unit> second = {make("deg", {0, 0, 0, 0, 0, 0, 0, 1}, 2.0), rad};
    EXPECT_EQ(find_unit("deg", {&first, &second})->factor, deg.factor); // the first table wins
    EXPECT_EQ(find_unit("rad", {&first, &second})->name, "rad");
    EXPECT_FALSE(find_unit("m", {&first, nullptr, &second}));
}

TEST(value_transform, linear_maps_compose_into_one) {
    const auto t = value_transform::linear({2.0, 1.0}).then(value_transform::linear({3.0, -1.0}));
    EXPECT_EQ(t.type(), value_transform::kind::affine);
    EXPECT_EQ(std::get<double>(t.apply(value{4.0})), 3.0 * (2.0 * 4.0 + 1.0) - 1.0);
    EXPECT_TRUE(value_transform::linear({1.0, 0.0}).is_identity());
    EXPECT_TRUE(value_transform::linear({2.0, 0.0}).then(value_transform::linear({0.5, 0.0})).is_identity());
    EXPECT_EQ(value_transform{}.then(t).describe(), "y = 6*x + 2");
    // A value of another type passes unchanged.
    EXPECT_EQ(std::get<int>(t.apply(value{4})), 4);
}

TEST(value_transform, mappings_compose_and_pass_unmapped_values) {
    const auto a = value_transform::integers({{1, 2}, {2, 3}});
    const auto b = value_transform::integers({{3, 4}, {5, 6}});
    const auto ab = a.then(b); // 1 -> 2, 2 -> 3 -> 4, 5 -> 6, others unchanged
    EXPECT_EQ(std::get<int>(ab.apply(value{1})), 2);
    EXPECT_EQ(std::get<int>(ab.apply(value{2})), 4);
    EXPECT_EQ(std::get<int>(ab.apply(value{3})), 4);
    EXPECT_EQ(std::get<int>(ab.apply(value{5})), 6);
    EXPECT_EQ(std::get<int>(ab.apply(value{9})), 9);
    EXPECT_THROW(value_transform::integers({{1, 2}, {1, 3}}), error);
    const auto nots = value_transform::booleans({{true, false}, {false, true}});
    EXPECT_EQ(std::get<bool>(nots.apply(value{true})), false);
    const auto twice = nots.then(nots);
    EXPECT_EQ(std::get<bool>(twice.apply(value{true})), true);
    EXPECT_EQ(std::get<bool>(twice.apply(value{false})), false);
    EXPECT_THROW(value_transform::booleans({{true, false}, {true, true}}), error);
    EXPECT_EQ(nots.describe(), "{true->false, false->true}");
    EXPECT_EQ(a.describe(), "{1->2, 2->3}");
}

} // namespace
