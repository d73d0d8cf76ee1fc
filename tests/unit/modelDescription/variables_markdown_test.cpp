// docs/variables.md's section of one model (write_variables_markdown): one table row per variable,
// the same cells as documentation/index.html, escaped so that no description can break the table.

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "model_description_writer.hpp"
#include "test_models.hpp"

namespace {

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    return lines;
}

/// The cells of a table row, split at the '|' that are not backslash-escaped (GitHub's rule).
std::vector<std::string> cells_of(const std::string& row) {
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < row.size(); ++i) { // row[0] is the leading '|'
        if (row[i] == '\\' && i + 1 < row.size()) {
            cell += row.substr(i, 2);
            ++i;
        } else if (row[i] == '|') {
            cells.push_back(cell.size() >= 2 ? cell.substr(1, cell.size() - 2) : cell); // " x " -> "x"
            cell.clear();
        } else {
            cell += row[i];
        }
    }
    return cells;
}

/// The table's rows after the header and the delimiter row.
std::vector<std::vector<std::string>> rows_of(const std::string& md) {
    std::vector<std::vector<std::string>> rows;
    const auto lines = lines_of(md);
    std::size_t i = 0;
    while (i < lines.size() && lines[i].rfind("| name |", 0) != 0)
        ++i;
    for (i += 2; i < lines.size() && !lines[i].empty() && lines[i][0] == '|'; ++i)
        rows.push_back(cells_of(lines[i]));
    return rows;
}

TEST(VariablesMarkdown, OneRowPerVariableWithEveryColumn) {
    flm_test::open_model m;
    m.r[0] = 100.0;
    (void)m.parameter("K_p", &m.r[0]).unit("V/rad").min(0.0).max(1000.0).describe("Proportional gain");
    (void)m.input("theta", &m.r[1]).unit("rad").describe("Measured hub angle");
    (void)m.output("V_m", &m.r[2]).unit("V").describe("Motor voltage");
    const std::string md = flm::fmu::write_variables_markdown(flm_test::small_info("flm_md"), m.variables());

    const auto lines = lines_of(md);
    ASSERT_GE(lines.size(), 3U) << md;
    EXPECT_EQ(lines[0], "## `flm_md`");
    EXPECT_NE(md.find("| name | valueReference | causality | variability | type | unit | start | min | max | "
                      "description |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"),
              std::string::npos)
        << md;
    const auto rows = rows_of(md);
    ASSERT_EQ(rows.size(), 3U) << md;
    EXPECT_EQ(rows[0], (std::vector<std::string>{"`K_p`", "0", "parameter", "fixed", "Real", "V/rad", "100",
                                                 "0", "1000", "Proportional gain"}));
    EXPECT_EQ(rows[1][0], "`theta`");
    EXPECT_EQ(rows[1][2], "input");
    EXPECT_EQ(rows[1][6], "0"); // an input has a start value
    EXPECT_EQ(rows[2][0], "`V_m`");
    EXPECT_EQ(rows[2][6], ""); // an output with initial=calculated has none, as in the XML
    EXPECT_EQ(rows[2][7], "");
    EXPECT_EQ(rows[2][8], "");
}

TEST(VariablesMarkdown, PipesAndLineBreaksInADescriptionStayInsideTheCell) {
    flm_test::open_model m;
    (void)m.parameter("V_max", &m.r[0]).unit("V").describe("saturation |V_m| <= V_max\nsecond line\r\nthird");
    const auto rows = rows_of(flm::fmu::write_variables_markdown(flm_test::small_info(), m.variables()));
    ASSERT_EQ(rows.size(), 1U);
    ASSERT_EQ(rows[0].size(), 10U) << "a '|' or a line break split the row";
    EXPECT_EQ(rows[0][9], "saturation \\|V_m\\| \\<= V_max<br>second line<br>third");
}

TEST(VariablesMarkdown, InlineMarkupCharactersAreEscaped) {
    flm_test::open_model m;
    (void)m.parameter("label", &m.s[0]).describe("lag <&> *not bold* `not code` [not a link] ~x~ a\\b _x_");
    const auto rows = rows_of(flm::fmu::write_variables_markdown(flm_test::small_info(), m.variables()));
    ASSERT_EQ(rows.size(), 1U);
    EXPECT_EQ(rows[0][9],
              "lag \\<\\&\\> \\*not bold\\* \\`not code\\` \\[not a link\\] \\~x\\~ a\\\\b \\_x\\_");
    EXPECT_EQ(rows[0][4], "String");
}

TEST(VariablesMarkdown, UnderscoresInsideAWordAreKept) {
    flm_test::open_model m;
    (void)m.output("theta_dot", &m.r[0]).describe("K_p (r - theta) - K_d theta_dot");
    const auto rows = rows_of(flm::fmu::write_variables_markdown(flm_test::small_info(), m.variables()));
    ASSERT_EQ(rows.size(), 1U);
    EXPECT_EQ(rows[0][9], "K_p (r - theta) - K_d theta_dot");
}

TEST(VariablesMarkdown, NamesAreCodeSpansThatHoldAnyCharacter) {
    flm_test::open_model m;
    (void)m.parameter("A_k[1,2]", &m.r[0]);
    (void)m.parameter("a|b", &m.r[1]);
    (void)m.parameter("`tick", &m.r[2]);
    (void)m.parameter("x``y", &m.r[3]);
    const auto rows = rows_of(flm::fmu::write_variables_markdown(flm_test::small_info(), m.variables()));
    ASSERT_EQ(rows.size(), 4U);
    EXPECT_EQ(rows[0][0], "`A_k[1,2]`");
    EXPECT_EQ(rows[1][0], "`a\\|b`");     // GitHub's table rule applies inside code spans too
    EXPECT_EQ(rows[2][0], "`` `tick ``"); // a longer fence, padded
    EXPECT_EQ(rows[3][0], "```x``y```");
}

TEST(VariablesMarkdown, HeadingCarriesTheModelsNameAndDescription) {
    flm_test::open_model m;
    (void)m.parameter("T", &m.r[0]);
    flm::fmu::model_info info = flm_test::small_info("flm_lag");
    info.model_name = "First-order lag";
    info.description = "y' = (K u - y) / T | test model";
    const auto lines = lines_of(flm::fmu::write_variables_markdown(info, m.variables()));
    ASSERT_GE(lines.size(), 3U);
    EXPECT_EQ(lines[0], "## `flm_lag`");
    EXPECT_EQ(lines[1], "");
    EXPECT_EQ(lines[2], "First-order lag: y' = (K u - y) / T \\| test model");
}

TEST(VariablesMarkdown, TheHtmlPageHasTheSameColumns) {
    flm_test::open_model m;
    (void)m.parameter("K_p", &m.r[0]).min(-1.5).describe("gain");
    const std::string html =
        flm::fmu::write_documentation(flm_test::small_info(), m.variables(), {"1.0", "flm-fmu 1.0", "", ""});
    EXPECT_NE(
        html.find(
            "<tr><th>name</th><th>valueReference</th><th>causality</th><th>variability</th>"
            "<th>type</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>"),
        std::string::npos)
        << html;
    EXPECT_NE(html.find("<td>-1.5</td><td></td><td>gain</td>"), std::string::npos) << html;
}

} // namespace
