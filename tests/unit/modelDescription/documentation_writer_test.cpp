// documentation/index.html: the model's own text comes first, as it is, then the variable table
// (escaped), so that each FMU's page says what the model is.

#include <string>

#include <gtest/gtest.h>

#include "model_description_writer.hpp"
#include "test_models.hpp"

namespace {

TEST(DocumentationWriter, TheModelsTextComesBeforeTheVariableTable) {
    flm_test::open_model m;
    (void)m.parameter("K_p", &m.r[0]).unit("V/rad").describe("gain <V per rad>");
    const flm::fmu::generation_info gen{"1.0", "flm-fmu 1.0", "", ""};
    const std::string fragment = "<h2>Equations</h2>\n<pre>V_m = K_p (r - theta)</pre>";
    const std::string html =
        flm::fmu::write_documentation(flm_test::small_info(), m.variables(), gen, fragment);
    const auto text = html.find(fragment);
    const auto table = html.find("<h2>Variables</h2>");
    ASSERT_NE(text, std::string::npos) << html; // inserted as it is, not escaped
    ASSERT_NE(table, std::string::npos) << html;
    EXPECT_LT(text, table);
    EXPECT_NE(html.find("gain &lt;V per rad&gt;"), std::string::npos) << html; // the table is escaped
    EXPECT_NE(html.find("<td>V/rad</td>"), std::string::npos) << html;
}

TEST(DocumentationWriter, WithoutTextThePageStillHasTheTable) {
    flm_test::open_model m;
    (void)m.parameter("K_p", &m.r[0]);
    const std::string html =
        flm::fmu::write_documentation(flm_test::small_info(), m.variables(), {"1.0", "flm-fmu 1.0", "", ""});
    EXPECT_NE(html.find("<td>K_p</td>"), std::string::npos) << html;
    EXPECT_EQ(html.find("<h2>Equations</h2>"), std::string::npos);
}

} // namespace
