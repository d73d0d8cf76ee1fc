// The paper's run list: 4 controllers x 3 lengths x 2 = 24 runs, ids, selection.
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "flm/paper/scenarios.hpp"

namespace flm::paper {
namespace {

TEST(Scenarios, TwentyFourRunsWithTheIssuesIds) {
    const auto runs = paper_runs();
    ASSERT_EQ(runs.size(), 24u);
    std::set<std::string> ids;
    for (const auto& r : runs)
        ids.insert(r.run_id);
    EXPECT_EQ(ids.size(), 24u);
    EXPECT_TRUE(ids.count("LQR_L050_nodist"));
    EXPECT_TRUE(ids.count("PD-Hinf_L100_dist"));
    EXPECT_TRUE(ids.count("Hinf-designed_L075_dist"));
    EXPECT_TRUE(ids.count("PD_L100_nodist"));
    EXPECT_EQ(runs.front().controller_fmu, "flm_lqr");
    EXPECT_EQ(runs.front().L_tag, "L050");
    EXPECT_FALSE(runs.front().disturbance);
    EXPECT_TRUE(runs[1].disturbance);
}

TEST(Scenarios, ControllerFmus) {
    EXPECT_EQ(controller_fmu_of("LQR"), "flm_lqr");
    EXPECT_EQ(controller_fmu_of("PD-Hinf"), "flm_pd_hinf");
    EXPECT_EQ(controller_fmu_of("Hinf-designed"), "flm_hinf_designed");
    EXPECT_EQ(controller_fmu_of("PD"), "flm_pd");
    EXPECT_THROW((void)controller_fmu_of("lqr"), std::invalid_argument);
}

TEST(Scenarios, Selection) {
    const auto all = paper_runs();
    EXPECT_EQ(select_runs(all, {}, {}).size(), 24u);
    EXPECT_EQ(select_runs(all, {}, {0.75}).size(), 8u);
    const auto lqr50 = select_runs(all, {"LQR"}, {0.5});
    ASSERT_EQ(lqr50.size(), 2u);
    EXPECT_EQ(lqr50[0].run_id, "LQR_L050_nodist");
    EXPECT_EQ(lqr50[1].run_id, "LQR_L050_dist");
    EXPECT_THROW((void)select_runs(all, {"XYZ"}, {}), std::invalid_argument);
    EXPECT_THROW((void)select_runs(all, {}, {0.6}), std::invalid_argument);
    EXPECT_EQ(length_tag(1.0), "L100");
    EXPECT_EQ(make_run_id("PD", 0.75, true), "PD_L075_dist");
}

} // namespace
} // namespace flm::paper
