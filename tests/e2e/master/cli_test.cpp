// End-to-end: flm-cosim on the foreign fixture FMUs; exit codes, files and messages.

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include "cli_support.hpp"
#include "flm/master/number_format.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

TEST_F(cli, help_and_usage_errors) {
    auto r = run("--help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("simulate"), std::string::npos);
    for (const char* cmd : {"run", "simulate", "info"}) {
        r = run(std::string(cmd) + " --help");
        EXPECT_EQ(r.code, 0) << cmd;
        EXPECT_NE(r.out.find("usage: flm-cosim"), std::string::npos) << cmd;
    }
    r = run("simulate " + fx("foreign_gain.fmu") + " --no-such-option");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--no-such-option"), std::string::npos);
    EXPECT_EQ(run("frobnicate").code, 2);
    EXPECT_EQ(run("").code, 2);
}

TEST_F(cli, info_prints_attributes_capabilities_variables) {
    const auto r = run("info " + fx("foreign_gain.fmu"));
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* s :
         {"ForeignGain", "modelIdentifier", "foreign_gain", "canHandleVariableCommunicationStepSize",
          "Enumeration(Mode)", "scale=1, negate=2", "stepSize", "0.1", "mode", "parameter"})
        EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
    EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST_F(cli, simulate_with_input_file_and_set) {
    write_file(path("in.csv"), "time,u\n0,1\n0.25,2\n# comment\n0.5,-1\n");
    auto r = run("simulate " + fx("foreign_gain.fmu") +
                 " --input-file in.csv --input-interpolation hold --set k=3 --set mode=scale --stop-time 0.7"
                 " --step-size 0.1 --output-file out.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    auto rows = csv("out.csv");
    ASSERT_EQ(rows.size(), 9u);
    EXPECT_EQ(rows[0], (std::vector<std::string>{"time", "y", "active", "count"}));
    // Zero-order hold: u = 1 on [0, 0.25), 2 on [0.25, 0.5), -1 after; y = 3u.
    const std::vector<std::string> y = {"3", "3", "3", "6", "6", "-3", "-3", "-3"};
    for (std::size_t k = 0; k < y.size(); ++k)
        EXPECT_EQ(rows[k + 1][1], y[k]) << "row " << k + 1;
    // The default, linear interpolation between rows: u(0.1) = 1.4, u(0.3) = 2 - 3*0.05/0.25 = 1.4, ...
    r = run("simulate " + fx("foreign_gain.fmu") +
            " --input-file in.csv --set k=3 --stop-time 0.7 --step-size 0.1 --output-file lin.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    rows = csv("lin.csv");
    ASSERT_EQ(rows.size(), 9u);
    const std::vector<double> u = {1.0,  1.4,  1.8, 2.0 - 3.0 * 0.05 / 0.25, 2.0 - 3.0 * 0.15 / 0.25,
                                   -1.0, -1.0, -1.0};
    for (std::size_t k = 0; k < u.size(); ++k)
        EXPECT_NEAR(std::stod(rows[k + 1][1]), 3.0 * u[k], 1e-14) << "row " << k + 1;
    EXPECT_EQ(rows[1][0], "0");
    EXPECT_EQ(rows[4][0], "0.3");
    EXPECT_EQ(rows[8][3], "7");
}

TEST_F(cli, simulate_default_output_name_and_output_options) {
    auto r = run("simulate " + fx("foreign_integrator.fmu") + " --set der_x=2 --output-interval 0.5");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = csv("foreign_integrator_out.csv");
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[0], (std::vector<std::string>{"time", "x"}));
    EXPECT_EQ(rows[3][0], "1");
    EXPECT_NEAR(std::stod(rows[3][1]), 3.0, 1e-12);
    r = run("simulate " + fx("foreign_integrator.fmu") +
            " --output-variables x_alias,der_x --output-file o.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(csv("o.csv")[0], (std::vector<std::string>{"time", "x_alias", "der_x"}));
}

TEST_F(cli, stop_time_off_the_grid) {
    // Fixed-step FMU: refused, no output.
    auto r =
        run("simulate " + fx("foreign_gain.fmu") + " --stop-time 0.25 --step-size 0.1 --output-file o.csv");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("canHandleVariableCommunicationStepSize"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("o.csv")));
    // Variable-step FMU: the last step is shortened to hit 0.25.
    r = run("simulate " + fx("foreign_integrator.fmu") +
            " --stop-time 0.25 --step-size 0.1 --output-file o.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(csv("o.csv").back()[0], "0.25");
}

TEST_F(cli, run_ssd_gauss_seidel_result) {
    const auto r = run("run " + fx("feedback.ssd") + " --output-file out.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = csv("out.csv");
    ASSERT_EQ(rows.size(), 12u);
    EXPECT_EQ(rows[0][0], "time");
    EXPECT_EQ(rows[0][1], "integrator.x");
    // x_{k+1} = x_k + h*(-x_k) (no delay along the gain's feedthrough): x(1) = 0.9^10.
    EXPECT_NEAR(std::stod(rows[11][1]), std::pow(0.9, 10), 1e-12);
    EXPECT_NE(r.err.find("notice: ignoring <ssd:ElementGeometry>"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
}

TEST_F(cli, run_ssp_matches_ssd) {
    ASSERT_EQ(run("run " + fx("feedback.ssd") + " --output-file a.csv").code, 0);
    const auto r = run("run " + fx("feedback.ssp") + " --output-file b.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(read_file(path("a.csv")), read_file(path("b.csv")));
}

TEST_F(cli, run_with_set_and_step_size_override) {
    const auto r = run("run " + fx("feedback.ssd") + " --set gain.k=-2 --step-size 0.05 --output-file o.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = csv("o.csv");
    EXPECT_NEAR(std::stod(rows.back()[1]), std::pow(0.9, 20), 1e-12);
    EXPECT_EQ(run("run " + fx("feedback.ssd") + " --set gain.nope=1").code, 2);
}

TEST_F(cli, algebraic_loop_is_an_error_unless_jacobi) {
    auto r = run("run " + fx("algebraic_loop.ssd") + " --step-size 0.1 --output-file o.csv");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("algebraic loop"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("a.y"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("algebraic_loop.ssd"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("o.csv")));
    r = run("run " + fx("algebraic_loop.ssd") + " --jacobi --output-file o.csv");
    EXPECT_EQ(r.code, 0) << r.err; // step size from the FMUs' DefaultExperiment (both 0.1)
    EXPECT_EQ(csv("o.csv").size(), 7u);
}

TEST_F(cli, failure_mid_run_writes_only_the_partial_file) {
    const auto r =
        run("run " + fx("feedback.ssd") + " --set integrator.fail_time=0.35 --output-file out.csv");
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_FALSE(fs::exists(path("out.csv")));
    ASSERT_TRUE(fs::exists(path("out.csv.partial.csv")));
    const auto rows = csv("out.csv.partial.csv");
    ASSERT_GE(rows.size(), 2u);
    const std::string text = read_file(path("out.csv.partial.csv"));
    const auto last = text.substr(text.rfind('\n', text.size() - 2) + 1);
    EXPECT_EQ(
        last.rfind(
            "# INCOMPLETE: integrator fmi2DoStep at t=0.3: returned fmi2Error: step from t=0.3 failed:", 0),
        0u)
        << last;
    EXPECT_NE(r.err.find("fail_time=0.35 reached (50% of nothing)"), std::string::npos) << r.err;
}

TEST_F(cli, corrupt_fmu_gives_bad_input_and_no_output) {
    write_file(path("bad.fmu"), "not a zip");
    const auto r = run("simulate bad.fmu --output-file o.csv");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("bad.fmu"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("o.csv")));
    EXPECT_FALSE(fs::exists(path("o.csv.partial.csv")));
}

TEST_F(cli, missing_required_function_is_an_fmu_error) {
    const auto r = run("simulate " + fx("missing_dostep.fmu") + " --output-file o.csv");
    EXPECT_EQ(r.code, 4);
    EXPECT_NE(r.err.find("fmi2DoStep"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("o.csv")));
}

TEST_F(cli, trace_fmi_prints_calls_on_stdout) {
    const auto r =
        run("simulate " + fx("foreign_gain.fmu") + " --trace-fmi --stop-time 0.2 --output-file o.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("[fmi2] foreign_gain: fmi2Instantiate(instanceName=\"foreign_gain\""),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("fmi2DoStep(currentCommunicationPoint=0.1, communicationStepSize=0.1"),
              std::string::npos);
    EXPECT_NE(r.out.find("fmi2GetReal(vr=[42], nvr=1) -> fmi2OK value=[0]"), std::string::npos);
    EXPECT_NE(r.out.find("fmi2FreeInstance()"), std::string::npos);
}

TEST_F(cli, log_level_info_shows_printf_style_fmu_messages) {
    const auto r =
        run("simulate " + fx("foreign_gain.fmu") + " --log-level info --stop-time 0.2 --output-file o.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(
        r.err.find("foreign_gain [fmi2OK] logStatusInfo: instantiated foreign_gain with k=2 (100% foreign)"),
        std::string::npos)
        << r.err;
}

} // namespace
