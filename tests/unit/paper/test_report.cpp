// report.md: the rebuilt tables pair every printed value with our run, and the report carries every table.
#include <stdexcept>

#include <gtest/gtest.h>

#include "flm/paper/report.hpp"

namespace flm::paper {
namespace {

run_result make(const std::string& controller, double L, bool dist, double rmse) {
    run_result r;
    r.run = {
        make_run_id(controller, L, dist), controller, controller_fmu_of(controller), L, length_tag(L), dist};
    r.metrics.run_id = r.run.run_id;
    r.metrics.controller = controller;
    r.metrics.L_m = L;
    r.metrics.disturbance = dist;
    r.metrics.Tr_s = 0.157;
    r.metrics.Ts_s = std::nullopt; // not settled
    r.metrics.RMSE_rad = rmse;
    if (dist)
        r.metrics.dist = disturbance_metrics{0.5, 0.3, 0.17, std::nullopt};
    r.coupling_continuous_rad = 1e-4;
    r.coupling_sampled_data_rad = 1e-9;
    return r;
}

const char* values_csv = "table,controller,condition,quantity,value,unit,note\n"
                         "3,LQR,L050,Tr_s,0.156,s,x\n"
                         "3,LQR,L050,Ts_s,0.332,s,x\n"
                         "12,LQR,L050_dist,RMSE_rad,0.1229,rad,x\n"
                         "19,LQR,L100_dist,dist_alpha_stable_s,,s,Not stable\n";

TEST(Report, ConditionsMapToRuns) {
    EXPECT_EQ(run_id_for_condition("LQR", "L075"), "LQR_L075_nodist");
    EXPECT_EQ(run_id_for_condition("PD-Hinf", "L050_dist"), "PD-Hinf_L050_dist");
    EXPECT_EQ(run_id_for_condition("LQR", "L100_nodist"), "LQR_L100_nodist");
    EXPECT_THROW((void)run_id_for_condition("LQR", "X050"), std::invalid_argument);
    EXPECT_THROW((void)run_id_for_condition("LQR", "L050_foo"), std::invalid_argument);
}

TEST(Report, MetricOf) {
    const auto r = make("LQR", 0.5, true, 0.12);
    EXPECT_EQ(metric_of(r.metrics, "Tr_s").value, 0.157);
    EXPECT_TRUE(metric_of(r.metrics, "Ts_s").applicable);
    EXPECT_FALSE(metric_of(r.metrics, "Ts_s").value.has_value());
    EXPECT_EQ(metric_text(metric_of(r.metrics, "Ts_s")), "not settled");
    EXPECT_FALSE(metric_of(r.metrics, "RI").applicable);
    EXPECT_EQ(metric_text(metric_of(r.metrics, "RI")), "");
    EXPECT_EQ(metric_of(r.metrics, "dist_max_deflection_rad").value, 0.5);
    EXPECT_FALSE(metric_of(make("LQR", 0.5, false, 0.1).metrics, "dist_resettle_s").applicable);
    EXPECT_THROW((void)metric_of(r.metrics, "nope"), std::invalid_argument);
}

TEST(Report, ComparisonRowsPairPaperAndOurs) {
    const auto values = paper_values::parse(values_csv, "test.csv");
    const std::vector<run_result> runs{make("LQR", 0.5, false, 0.106), make("LQR", 0.5, true, 0.1185),
                                       make("Hinf-designed", 0.5, false, 0.2)};
    const auto rows = comparison_rows(runs, values);
    // Table 3: 2 paper rows + 2 Hinf-designed + 2 PD; Table 12: 1 + 1 + 1; Table 19: 1 + 1 + 1.
    ASSERT_EQ(rows.size(), 12u);
    EXPECT_EQ(rows[0].run_id, "LQR_L050_nodist");
    EXPECT_NEAR(*rows[0].difference, 0.001, 1e-12);
    EXPECT_FALSE(rows[1].ours.value.has_value()); // not settled: no difference
    EXPECT_FALSE(rows[1].difference.has_value());
    EXPECT_EQ(rows[2].controller, "Hinf-designed");
    EXPECT_EQ(rows[2].run_id, "Hinf-designed_L050_nodist");
    EXPECT_EQ(rows[4].controller, "PD");
    EXPECT_TRUE(rows[4].run_id.empty()); // not part of the invocation
    EXPECT_EQ(rows[6].table, 12);
    EXPECT_NEAR(*rows[6].difference, 0.1185 - 0.1229, 1e-12);
    EXPECT_EQ(rows[9].paper_text, "Not stable");
    EXPECT_TRUE(rows[9].run_id.empty());
}

TEST(Report, ReportCarriesTablesNotesEigenvaluesAndCoupling) {
    const auto values = paper_values::parse(values_csv, "test.csv");
    report_inputs in;
    in.runs = {make("LQR", 0.5, false, 0.106), make("LQR", 0.5, true, 0.1185)};
    in.eigenvalues = {{"LQR", 0.5, {{-1.0, 6.0}, {-1.0, -6.0}, {-30.0, 0.0}}}};
    const std::string s = make_report(in, values);
    EXPECT_NE(s.find("### Table 3: Transient response, 50 cm"), std::string::npos);
    EXPECT_NE(s.find("### Table 12:"), std::string::npos);
    EXPECT_NE(s.find("| LQR | L050 | rise time Tr (s) | 0.156 | 0.157 | +0.001 (+0.6 %) |"),
              std::string::npos)
        << s;
    EXPECT_NE(s.find("| LQR | L050 | settling time Ts (s) | 0.332 | not settled |  |"), std::string::npos);
    EXPECT_NE(s.find("-1 +- 6j"), std::string::npos);
    EXPECT_NE(s.find("| LQR_L050_dist | 1.000e-04 | - | 1.000e-09 |"), std::string::npos);
    EXPECT_NE(s.find("Where we differ"), std::string::npos);
    const std::string summary = summary_table(in.runs);
    EXPECT_NE(summary.find("LQR_L050_dist"), std::string::npos);
}

} // namespace
} // namespace flm::paper
