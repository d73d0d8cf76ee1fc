// The plant's two solvers on the whole paper study, through the `flm-cosim paper` command line: the
// shipped default (`exact_hold`, FLM_PAPER_RESULTS) against `--set plant.solver=cvode`
// (FLM_PAPER_CVODE_RESULTS), every scenario (24 in the release tree, the 0.75 m subset in the sanitizer
// tree). Every sample of every recorded signal agrees to SIGNAL_BOUND of that signal's scale in the run,
// and every metric to the golden file's tolerance.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flm/paper/csv.hpp"

namespace {

namespace fs = std::filesystem;

constexpr bool subset = FLM_PAPER_SUBSET != 0;

// Each solver is within 1e-9 of the exact held-input solution's scale over a trajectory at the ends of
// the admitted ranges (tests/unit/plant/plant_accuracy_test.cpp); over a 5 s closed loop of 50,000
// steps the differences feed back through the controller, so the bound allows ten times that.
constexpr double signal_bound = 1e-8;

std::vector<std::vector<std::string>> read_csv(const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    while (std::getline(in, line))
        if (!line.empty() && line[0] != '#')
            rows.push_back(flm::paper::split_csv_line(line));
    return rows;
}

std::map<std::string, std::map<std::string, std::string>> metrics(const fs::path& dir) {
    const auto rows = read_csv(dir / "metrics.csv");
    std::map<std::string, std::map<std::string, std::string>> out;
    if (rows.empty())
        return out;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        auto& r = out[rows[i].at(0)];
        for (std::size_t k = 0; k < rows[0].size() && k < rows[i].size(); ++k)
            r[rows[0][k]] = rows[i][k];
    }
    return out;
}

const fs::path exact_dir = FLM_PAPER_RESULTS;
const fs::path cvode_dir = FLM_PAPER_CVODE_RESULTS;

TEST(PaperSolvers, BothSolversRanEveryScenario) {
    const auto a = metrics(exact_dir), b = metrics(cvode_dir);
    EXPECT_EQ(a.size(), subset ? 8U : 24U) << exact_dir;
    EXPECT_EQ(b.size(), a.size()) << cvode_dir;
    for (const auto& [id, row] : a)
        EXPECT_EQ(b.count(id), 1U) << id << " missing from " << cvode_dir;
}

TEST(PaperSolvers, EverySampleAgreesWithinTheBound) {
    double worst = 0.0;
    std::string where;
    int runs = 0;
    for (const auto& [id, row] : metrics(exact_dir)) {
        const auto a = read_csv(exact_dir / (id + ".csv"));
        const auto b = read_csv(cvode_dir / (id + ".csv"));
        ASSERT_GT(a.size(), 1U) << id;
        ASSERT_EQ(a.size(), b.size()) << id;
        ASSERT_EQ(a[0], b[0]) << id;
        ++runs;
        for (std::size_t c = 1; c < a[0].size(); ++c) {
            double scale = 0.0;
            for (std::size_t i = 1; i < a.size(); ++i)
                scale = std::max(scale, std::fabs(std::stod(a[i].at(c))));
            for (std::size_t i = 1; i < a.size(); ++i) {
                ASSERT_EQ(a[i].at(0), b[i].at(0)) << id << " line " << i + 1; // same times
                const double d = std::fabs(std::stod(a[i].at(c)) - std::stod(b[i].at(c)));
                const double rel = scale > 0.0 ? d / scale : d;
                if (rel > worst) {
                    worst = rel;
                    where = id + " " + a[0][c] + " at t = " + a[i].at(0);
                }
            }
        }
    }
    EXPECT_GT(runs, 0);
    EXPECT_LE(worst, signal_bound) << where;
    char text[32];
    std::snprintf(text, sizeof text, "%.3e", worst);
    RecordProperty("worst_relative_difference", std::string(text) + " (" + where + ")");
}

// The golden file's tolerance (paper_e2e_test.cpp): 1e-6 relative plus 1e-9 absolute.
TEST(PaperSolvers, EveryMetricAgreesWithinTheGoldenTolerance) {
    const auto a = metrics(exact_dir), b = metrics(cvode_dir);
    int compared = 0;
    for (const auto& [id, row] : a) {
        const auto it = b.find(id);
        if (it == b.end())
            continue;
        for (const auto& [col, text] : row) {
            const std::string& other = it->second.at(col);
            if (text.empty() || text == "nan" || col == "run_id" || col == "controller") {
                EXPECT_EQ(text, other) << id << " " << col;
                continue;
            }
            char* end = nullptr;
            const double x = std::strtod(text.c_str(), &end);
            if (end == text.c_str()) {
                EXPECT_EQ(text, other) << id << " " << col;
                continue;
            }
            const double y = std::stod(other);
            EXPECT_NEAR(x, y, 1e-6 * std::fabs(y) + 1e-9) << id << " " << col;
            ++compared;
        }
    }
    EXPECT_GT(compared, 0);
}

} // namespace
