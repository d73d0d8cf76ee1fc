// flm-cosim run/simulate end to end on the run loop's fixtures: the CSV bytes against files written
// by the previous CSV writer (golden/), a model asking to stop (stair_stop), non-finite values
// (dahlquist), and the FMI 2.0 call sequences on cleanup (strict_fmu) seen through --trace-fmi.

#include <algorithm>
#include <sstream>

#include <gtest/gtest.h>

#include "../../unit/master/test_support.hpp"
#include "cli_process.hpp"
#include "flm/master/fmu_archive.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

class run_core : public ::testing::Test {
protected:
    temp_dir dir_{"flm-run-core-test-"};
    fs::path cwd() const { return dir_.path() / "cwd"; }
    fs::path path(const std::string& name) const { return cwd() / name; }

    void SetUp() override {
        fs::create_directory(cwd());
        fs::create_directory(dir_.path() / "logs");
    }
    process_result run(std::vector<std::string> args) {
        args.insert(args.begin(), FLM_COSIM);
        return run_process(args, cwd(), dir_.path() / "logs");
    }
    std::vector<std::string> lines(const std::string& name) const {
        std::vector<std::string> out;
        std::istringstream in(read_file(path(name)));
        for (std::string line; std::getline(in, line);)
            out.push_back(line);
        return out;
    }
};

std::string fx(const std::string& name) {
    return fixture(name).string();
}

int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1))
        ++n;
    return n;
}

// The same runs as the files in golden/, which the writer before the buffer formatter produced:
// the bytes must not have changed (reals, negative times, integers, booleans, quoted strings).
TEST_F(run_core, csv_bytes_are_those_of_the_previous_writer) {
    const std::string golden = FLM_GOLDEN_DIR;
    ASSERT_EQ(run({"run", fx("feedback.ssd"), "--step-size", "0.002", "--stop-time", "1", "--output-file",
                   "feedback_run.csv"})
                  .code,
              0);
    // The golden file was written when inputs were held between rows: --input-interpolation hold.
    ASSERT_EQ(run({"simulate", fx("foreign_gain.fmu"), "--input-file", golden + "/gain_input.csv",
                   "--input-interpolation", "hold", "--set", "k=0.3", "--set", "label=a \"quoted\", label",
                   "--output-variables", "y,active,count,label,mode,k,u", "--stop-time", "1", "--output-file",
                   "gain_simulate.csv"})
                  .code,
              0);
    ASSERT_EQ(run({"simulate", fx("foreign_integrator.fmu"), "--set", "der_x=-0.7", "--start-time", "-1",
                   "--stop-time", "1", "--step-size", "0.004", "--output-file", "integrator_simulate.csv"})
                  .code,
              0);
    ASSERT_EQ(run({"simulate", fx("null_fmu.fmu"), "--step-size", "0.003", "--stop-time", "1.5",
                   "--output-file", "null_simulate.csv"})
                  .code,
              0);
    for (const char* name :
         {"feedback_run.csv", "gain_simulate.csv", "integrator_simulate.csv", "null_simulate.csv"}) {
        const std::string want = read_file(fs::path(golden) / name);
        ASSERT_FALSE(want.empty()) << name;
        EXPECT_TRUE(read_file(path(name)) == want) << name << " differs from golden/" << name;
    }
}

// FMI 2.0 stop semantics (as fmusim and FMPy): fmi2Discard with fmi2Terminated = true at t = 9 of a
// 10 s experiment ends the run there, complete, with a notice and exit 0.
TEST_F(run_core, model_asking_to_stop_ends_the_run_cleanly) {
    for (const bool isolate : {false, true}) {
        const std::string out = isolate ? "isolated.csv" : "out.csv";
        std::vector<std::string> args = {"simulate", fx("stair_stop.fmu"), "--output-file", out};
        if (isolate)
            args.push_back("--isolate");
        const auto r = run(args);
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_NE(r.err.find("notice: stair_stop asked to stop the simulation at t=9"), std::string::npos)
            << r.err;
        const auto rows = lines(out);
        ASSERT_EQ(rows.size(), 1u + 46u); // header, t = 0, 0.2, ..., 9
        EXPECT_EQ(rows.front(), "time,counter,time_reached");
        EXPECT_EQ(rows.back(), "9,9,9");
        EXPECT_FALSE(fs::exists(path(out + ".partial.csv")));
    }
    EXPECT_EQ(read_file(path("out.csv")), read_file(path("isolated.csv")));
}

TEST_F(run_core, discard_without_terminated_stays_an_error) {
    const auto r =
        run({"simulate", fx("stair_stop.fmu"), "--set", "terminate=false", "--output-file", "out.csv"});
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_FALSE(fs::exists(path("out.csv")));
    const auto rows = lines("out.csv.partial.csv");
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(rows.back().rfind("# INCOMPLETE: stair_stop fmi2DoStep at t=9: returned fmi2Discard", 0), 0u)
        << rows.back();
}

// NaN results were written with exit 0 and no warning.
TEST_F(run_core, non_finite_output_stops_with_exit_4_naming_it) {
    auto r = run({"simulate", fx("dahlquist.fmu"), "--set", "k=nan", "--output-file", "out.csv"});
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_NE(r.err.find("dahlquist: fmi2GetReal at t=0.1: dahlquist.x = nan: a non-finite value"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(path("out.csv")));
    EXPECT_EQ(lines("out.csv.partial.csv"),
              (std::vector<std::string>{"time,x", "0,1",
                                        "# INCOMPLETE: dahlquist fmi2GetReal at t=0.1: dahlquist.x = nan: a "
                                        "non-finite value"}));
    // Growing without bound (explicit Euler with k h = 3: x_n = (-2)^n) ends in an overflow to -inf
    // after about 1020 steps.
    r = run({"simulate", fx("dahlquist.fmu"), "--set", "k=30", "--stop-time", "200", "--output-file",
             "grow.csv"});
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_NE(r.err.find("dahlquist.x = -inf: a non-finite value"), std::string::npos) << r.err;
}

TEST_F(run_core, non_finite_transferred_value_stops_naming_its_source) {
    const auto r = run({"run", fx("nonfinite_transfer.ssd"), "--set", "dahlquist.k=nan", "--output-variables",
                        "gain.count", "--output-file", "out.csv"});
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_NE(r.err.find("dahlquist: fmi2GetReal at t=0.1: dahlquist.x = nan"), std::string::npos) << r.err;
    const auto rows = lines("out.csv.partial.csv");
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(rows.back(),
              "# INCOMPLETE: dahlquist fmi2GetReal at t=0.1: dahlquist.x = nan: a non-finite value");
}

TEST_F(run_core, allow_nonfinite_goes_on_and_says_so_once) {
    const auto r = run(
        {"simulate", fx("dahlquist.fmu"), "--set", "k=nan", "--allow-nonfinite", "--output-file", "out.csv"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(count(r.err, "a non-finite value"), 1) << r.err;
    EXPECT_NE(r.err.find("dahlquist.x = nan at t=0.1"), std::string::npos) << r.err;
    const auto rows = lines("out.csv");
    ASSERT_EQ(rows.size(), 102u);
    EXPECT_EQ(rows.back(), "10,nan");
}

// Cleanup after a failed initialisation: instance a fails fmi2ExitInitializationMode while b is still
// in Initialization Mode, where fmi2Terminate is not allowed; strict_fmu refuses it and says so.
TEST_F(run_core, failed_initialisation_frees_instances_without_terminating_them) {
    const auto r = run({"run", fx("strict_pair.ssd"), "--set", "a.fail_exit_init=1", "--trace-fmi",
                        "--output-file", "out.csv"});
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_NE(r.err.find("a: fmi2ExitInitializationMode at t=0"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("fmi2Terminate"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("[fmi2] a: fmi2FreeInstance()"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("[fmi2] b: fmi2FreeInstance()"), std::string::npos) << r.out;
    EXPECT_EQ(r.err.find("not allowed in state"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("out.csv")));
    EXPECT_FALSE(fs::exists(path("out.csv.partial.csv")));
}

TEST_F(run_core, completed_run_terminates_then_frees_every_instance) {
    const auto r = run({"run", fx("strict_pair.ssd"), "--trace-fmi", "--output-file", "out.csv"});
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* inst : {"a", "b"}) {
        const auto term = r.out.find(std::string("[fmi2] ") + inst + ": fmi2Terminate() -> fmi2OK");
        const auto free = r.out.find(std::string("[fmi2] ") + inst + ": fmi2FreeInstance()");
        ASSERT_NE(term, std::string::npos) << inst << "\n" << r.out;
        EXPECT_LT(term, free) << inst;
    }
    EXPECT_EQ(r.err.find("not allowed in state"), std::string::npos) << r.err;
}

TEST_F(run_core, error_logged_under_ok_is_named_by_its_call) {
    const auto r =
        run({"simulate", fx("strict_fmu.fmu"), "--set", "label=sloppy", "--output-file", "out.csv"});
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_NE(r.err.find("flm-cosim: error: strict_fmu: fmi2SetString at t=0: logged an error"),
              std::string::npos)
        << r.err;
}

} // namespace
