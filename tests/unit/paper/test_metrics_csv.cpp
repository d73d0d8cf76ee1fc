// metrics.csv: exact header, %.6g numbers, nan for not settled, empty where not applicable.
#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "flm/paper/csv.hpp"
#include "flm/paper/metrics.hpp"

namespace flm::paper {
namespace {

TEST(MetricsCsv, HeaderIsExact) {
    EXPECT_EQ(
        metrics_csv_header,
        "run_id,controller,L_m,disturbance,Tr_s,Ts_s,OS_pct,ess_rad,RMSE_rad,RI,vib_p2p_rad,vib_stable_s,"
        "dist_max_deflection_rad,dist_resettle_s,dist_max_alpha_rad,dist_alpha_stable_s,V_peak_V");
    EXPECT_EQ(std::count(metrics_csv_header.begin(), metrics_csv_header.end(), '\n'), 0);
    EXPECT_EQ(split_csv_line(metrics_csv_header).size(), 17u);
}

TEST(MetricsCsv, DisturbanceRowWithNotSettled) {
    run_metrics m;
    m.run_id = "lqr_L075_dist";
    m.controller = "LQR";
    m.L_m = 0.75;
    m.disturbance = true;
    m.Tr_s = 0.224123456;
    m.OS_pct = 23.8;
    m.RMSE_rad = 0.139;
    m.RI = 0.1156;
    m.vib_p2p_rad = 0.68;
    m.dist = disturbance_metrics{0.5, std::nullopt, 0.1315, 1.4};
    m.V_peak_V = 12.5;
    const auto row = format_metrics_row(m);
    EXPECT_EQ(row,
              "lqr_L075_dist,LQR,0.75,1,0.224123,nan,23.8,nan,0.139,0.1156,0.68,nan,0.5,nan,0.1315,1.4,12.5");
    EXPECT_EQ(split_csv_line(row).size(), 17u);
}

TEST(MetricsCsv, LengthRowWithEmpties) {
    run_metrics m;
    m.run_id = "pd, 100";
    m.controller = "PD-Hinf";
    m.L_m = 1.0;
    m.Tr_s = 1.23456789e-7;
    m.Ts_s = 0.0;
    m.ess_rad = -0.0;
    m.OS_pct = 0.0;
    m.RMSE_rad = 123456789.0;
    m.vib_p2p_rad = 0.0530000001;
    m.vib_stable_s = 1.9;
    m.V_peak_V = 10.0;
    const auto row = format_metrics_row(m);
    EXPECT_EQ(row, "\"pd, 100\",PD-Hinf,1.00,0,1.23457e-07,0,0,0,1.23457e+08,,0.053,1.9,,,,,10");
    EXPECT_EQ(split_csv_line(row).size(), 17u);
    m.L_m = 0.5;
    EXPECT_EQ(split_csv_line(format_metrics_row(m))[2], "0.50");
}

TEST(MetricsCsv, SplitAndQuote) {
    EXPECT_EQ(csv_quote("plain"), "plain");
    EXPECT_EQ(csv_quote("a\"b,c"), "\"a\"\"b,c\"");
    const auto f = split_csv_line("a,\"b,\"\"c\"\"\",,d\r");
    ASSERT_EQ(f.size(), 4u);
    EXPECT_EQ(f[1], "b,\"c\"");
    EXPECT_EQ(f[2], "");
    EXPECT_EQ(f[3], "d");
    EXPECT_THROW((void)split_csv_line("\"open"), std::invalid_argument);
    EXPECT_THROW((void)split_csv_line("\"a\"b"), std::invalid_argument);
}

} // namespace
} // namespace flm::paper
