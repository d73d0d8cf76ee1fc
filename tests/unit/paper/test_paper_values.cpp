// The committed examples/paper/paper_values.csv (Tables 3-19) and the strict loader.
#include <cmath>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "flm/paper/csv.hpp"
#include "flm/paper/metrics.hpp"
#include "flm/paper/paper_values.hpp"
#include "temp_dir.hpp"

namespace flm::paper {
namespace {

const paper_values& committed() {
    static const paper_values v = paper_values::load(FLM_PAPER_VALUES_CSV);
    return v;
}

TEST(PaperValues, CommittedFileSpotChecks) {
    const auto& v = committed();
    EXPECT_EQ(v.entries().size(), 90u); // 3 x 8 transient + 3 x 4 vibration + 5 x 6 robustness + 6 x 4
    EXPECT_EQ(v.at(6, "LQR", "L075", "RMSE_rad").value, 0.1246);
    EXPECT_EQ(v.at(3, "LQR", "L050", "Ts_s").value, 0.332);
    EXPECT_EQ(v.at(5, "LQR", "L075", "OS_pct").printed, "23.80");
    EXPECT_EQ(v.at(9, "LQR", "L100", "RI").value, 0.4552);
    EXPECT_EQ(v.at(17, "LQR", "L100_dist", "dist_max_deflection_rad").value, 0.4545);
    EXPECT_EQ(v.at(12, "LQR", "L050_dist", "RMSE_rad").value, 0.1229);
    const auto& no_stable = v.at(10, "LQR", "L100", "vib_stable_s");
    EXPECT_FALSE(no_stable.value.has_value());
    EXPECT_EQ(no_stable.note, "No Stable");
    EXPECT_EQ(v.at(8, "LQR", "L100", "ess_rad").note, "--");
    EXPECT_EQ(v.at(19, "LQR", "L100_dist", "dist_alpha_stable_s").note, "Not stable");
    EXPECT_EQ(v.find(3, "LQR", "L075", "Tr_s"), nullptr);
    EXPECT_THROW((void)v.at(3, "LQR", "L075", "Tr_s"), std::out_of_range);
}

TEST(PaperValues, CommittedFileIsConsistent) {
    const auto& v = committed();
    const auto columns = split_csv_line(metrics_csv_header);
    const std::set<std::string> ids(columns.begin(), columns.end());
    std::set<int> tables;
    for (const auto& e : v.entries()) {
        EXPECT_TRUE(ids.count(e.quantity)) << e.quantity << " is not a metrics.csv column";
        tables.insert(e.table);
        if (e.quantity == "RI") {
            // Eq. 19 on the printed RMSEs (4 decimals, +-5e-5 each): |dRI| <= 5e-5 (1 + var/nom) / nom.
            const bool dist = e.condition.ends_with("_dist");
            const std::string var = e.condition;
            const std::string nom = dist ? e.condition.substr(0, 4) + "_nodist" : std::string("L050");
            const double a = *v.at(e.table, e.controller, nom, "RMSE_rad").value;
            const double b = *v.at(e.table, e.controller, var, "RMSE_rad").value;
            const double tol = 5e-5 * (1.0 + b / a) / a + 5e-5;
            EXPECT_NEAR(*e.value, std::abs(a - b) / a, tol) << "table " << e.table << " " << e.controller;
        }
    }
    EXPECT_EQ(tables.size(), 17u);
    EXPECT_EQ(*tables.begin(), 3);
    EXPECT_EQ(*tables.rbegin(), 19);
}

std::string write(const test::temp_dir& dir, const std::string& name, const std::string& text) {
    const auto p = dir.path() / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
}

void expect_error(const std::string& file, const std::string& where, const std::string& reason) {
    try {
        (void)paper_values::load(file);
        FAIL() << "expected paper_values_error for " << where;
    } catch (const paper_values_error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(file + where), std::string::npos) << msg;
        EXPECT_NE(msg.find(reason), std::string::npos) << msg;
    }
}

TEST(PaperValues, MalformedFilesNameFileAndLine) {
    const test::temp_dir dir("values");
    const std::string header = "table,controller,condition,quantity,value,unit,note\n";
    const std::string good = "3,LQR,L050,Tr_s,0.156,s,ok\n";
    expect_error(write(dir, "columns.csv", header + good + "3,LQR,L050,Ts_s,0.332,s\n"),
                 ":3:", "expected 7 columns, got 6");
    expect_error(write(dir, "number.csv", header + "3,LQR,L050,Tr_s,0.1x,s,\n"),
                 ":2:", "'0.1x' is not a finite number");
    expect_error(write(dir, "header.csv", "table,controller\n" + good), ":1:", "header must be");
    expect_error(write(dir, "blank.csv", header + "\n" + good), ":2:", "blank line");
    expect_error(write(dir, "dup.csv", header + good + good), ":3:", "duplicate entry");
    expect_error(write(dir, "table.csv", header + "2,LQR,L050,Tr_s,1,s,\n"),
                 ":2:", "not an integer in 3..19");
    expect_error(write(dir, "ctrl.csv", header + "3,PID,L050,Tr_s,1,s,\n"), ":2:", "controller 'PID'");
    expect_error(write(dir, "cond.csv", header + "3,LQR,L50,Tr_s,1,s,\n"), ":2:", "condition 'L50'");
    expect_error(write(dir, "note.csv", header + "3,LQR,L050,Tr_s,,s,\n"), ":2:", "needs the printed text");
    expect_error(write(dir, "inf.csv", header + "3,LQR,L050,Tr_s,inf,s,\n"), ":2:", "not a finite number");
    expect_error(write(dir, "quote.csv", header + "3,LQR,L050,Tr_s,1,s,\"open\n"), ":2:", "unterminated");
    expect_error(write(dir, "empty.csv", ""), ":1:", "empty file");
    try {
        (void)paper_values::load(dir.path() / "missing.csv");
        FAIL() << "expected paper_values_error";
    } catch (const paper_values_error& e) {
        EXPECT_NE(std::string(e.what()).find("missing.csv: cannot open"), std::string::npos) << e.what();
    }
    // Quoted notes, CRLF line ends and a header-only file are fine.
    const auto ok = paper_values::load(
        write(dir, "ok.csv", header + "4,PD-Hinf,L075_dist,x_y,,s,\"No, \"\"Stable\"\"\"\r\n"));
    ASSERT_EQ(ok.entries().size(), 1u);
    EXPECT_EQ(ok.entries()[0].note, "No, \"Stable\"");
    EXPECT_TRUE(paper_values::load(write(dir, "only.csv", header)).entries().empty());
}

} // namespace
} // namespace flm::paper
