// state_space() against paper Eq. (3) at Table 1, with the readings of docs/paper-notes.md.
// Paper indices are 1-based (A(3,2)); Eigen's are 0-based (A(2, 1)).

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "flm/plant/state_space.hpp"

namespace {

using flm::plant::plant_parameters;
using flm::plant::state_space;

TEST(PlantStateSpace, MatchesEquation3AtDefaultParameters) {
    const auto m = state_space(plant_parameters{});
    // Eq. (3) prints 673.07; K_s / J_eq = 1.4 / 0.00208 = 673.0769...
    EXPECT_NEAR(m.A(2, 1), 673.07, 0.01);
    EXPECT_NEAR(m.A(2, 1), 1.4 / 0.00208, 1e-12);
    // B(3) = 61.7325 with K_t = 0.00768 (docs/paper-notes.md), to Eq. (3)'s printed precision.
    EXPECT_NEAR(m.B(2), 61.7325, 5e-5);
    EXPECT_DOUBLE_EQ(m.B(3), -m.B(2));
    // Structure: kinematic rows and the tip output, Eq. (1)-(2).
    EXPECT_EQ(m.A(0, 2), 1.0);
    EXPECT_EQ(m.A(1, 3), 1.0);
    EXPECT_EQ(m.A(3, 2), -m.A(2, 2));
    EXPECT_EQ(m.C, Eigen::RowVector4d(1.0, 1.0, 0.0, 0.0));
}

TEST(PlantStateSpace, DampingIsThePhysicalValueNotEquation3s) {
    const auto m = state_space(plant_parameters{});
    // Table 1 gives -35.1105; Eq. (3) prints -35.1667, 0.16 % away. docs/paper-notes.md: keep the physical
    // formula.
    EXPECT_NEAR(m.A(2, 2), -35.1105, 1e-4);
    const double relative = std::abs(m.A(2, 2) - (-35.1667)) / 35.1667;
    EXPECT_GT(relative, 0.0015);
    EXPECT_LT(relative, 0.0017);
}

TEST(PlantStateSpace, LinkStiffnessRowExplainedByRoundedLinkInertia) {
    const plant_parameters p;
    const auto m = state_space(p);
    // J_link = M L^3 / 3 = 0.0022875 at L = 0.5 m.
    EXPECT_NEAR(p.J_link(), 0.0022875, 1e-15);
    const double expected = -1.4 * (0.00208 + 0.0022875) / (0.00208 * 0.0022875);
    EXPECT_NEAR(m.A(3, 1), expected, 1e-9);
    EXPECT_NEAR(m.A(3, 1), -1285.0988, 1e-4);
    // Eq. (3) prints -1281.77: that is the same formula with J_link rounded to 0.0023 (docs/paper-notes.md).
    // M = 0.0023 * 3 / 0.5^3 gives J_link = 0.0023 exactly.
    plant_parameters rounded;
    rounded.M = 0.0023 * 3.0 / (0.5 * 0.5 * 0.5);
    EXPECT_NEAR(rounded.J_link(), 0.0023, 1e-15);
    EXPECT_NEAR(state_space(rounded).A(3, 1), -1281.77, 0.01);
    // So the gap to the paper is the rounding, about 3.33 (0.26 %).
    EXPECT_NEAR(m.A(3, 1) - (-1281.77), -3.33, 0.01);
}

TEST(PlantStateSpace, LinkLengthScalesOnlyTheLinkInertia) {
    const auto base = state_space(plant_parameters{});
    for (const double L : {0.75, 1.0}) {
        plant_parameters p;
        p.L = L;
        const double J_link = 0.0549 * L * L * L / 3.0;
        EXPECT_NEAR(p.J_link(), J_link, 1e-15) << "L = " << L;
        const auto m = state_space(p);
        EXPECT_NEAR(m.A(3, 1), -1.4 * (0.00208 + J_link) / (0.00208 * J_link), 1e-9) << "L = " << L;
        EXPECT_NEAR(m.E(3), 1.0 / J_link, 1e-9) << "L = " << L;
        // Motor terms and the hub row are length independent (docs/paper-notes.md).
        EXPECT_EQ(m.A(2, 1), base.A(2, 1));
        EXPECT_EQ(m.A(2, 2), base.A(2, 2));
        EXPECT_EQ(m.B, base.B);
    }
    plant_parameters p100;
    p100.L = 1.0;
    EXPECT_NEAR(p100.J_link(), 0.0183, 1e-15);
}

TEST(PlantStateSpace, InvalidParametersThrow) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    auto with = [](auto set) {
        plant_parameters p;
        set(p);
        return p;
    };
    EXPECT_THROW((void)state_space(with([](plant_parameters& p) { p.L = 0.0; })), std::invalid_argument);
    EXPECT_THROW((void)state_space(with([](plant_parameters& p) { p.L = -0.5; })), std::invalid_argument);
    EXPECT_THROW((void)state_space(with([&](plant_parameters& p) { p.K_s = nan; })), std::invalid_argument);
    EXPECT_THROW((void)state_space(with([&](plant_parameters& p) { p.J_eq = inf; })), std::invalid_argument);
    EXPECT_THROW((void)state_space(with([](plant_parameters& p) { p.R_m = 0.0; })), std::invalid_argument);
    EXPECT_THROW((void)state_space(with([](plant_parameters& p) { p.B_eq = -1e-3; })), std::invalid_argument);
    EXPECT_NO_THROW((void)state_space(with([](plant_parameters& p) { p.B_eq = 0.0; })));
    try {
        (void)state_space(with([](plant_parameters& p) { p.M = -1.0; }));
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("M"), std::string::npos) << e.what();
    }
}

} // namespace
