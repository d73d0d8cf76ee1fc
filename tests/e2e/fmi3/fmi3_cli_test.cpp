// flm-cosim on FMI 3.0 FMUs: the FMI 3.0 twins of our FMUs (build/fmus/fmi3) give the same CSV as
// the FMI 2.0 ones in simulate and run, in-process and isolated; mixed FMI 2.0 / 3.0 systems give
// the all-FMI 2.0 result; an FMI 3.0 model that asks to stop (terminateSimulation) ends the run as
// fmi2Discard + fmi2Terminated does; check says that it has no FMI 3.0 rules; `paper --fmi 3`
// writes the same files as `paper`, byte for byte.

#include <fstream>
#include <regex>

#include "../master/cli_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

const std::string fmus = FLM_FMU_DIR;
const std::vector<std::string> models = {"flm_plant",   "flm_lqr",           "flm_pd",
                                         "flm_pd_hinf", "flm_hinf_designed", "flm_step"};

std::string fmu2(const std::string& id) {
    return "'" + fmus + "/" + id + ".fmu'";
}
std::string fmu3(const std::string& id) {
    return "'" + fmus + "/fmi3/" + id + ".fmu'";
}

class fmi3_cli : public cli {
protected:
    // The paper's LQR system (examples/paper/LQR_L050_nodist.ssd) with each FMU taken from the FMI
    // 2.0 or the FMI 3.0 folder: `fmi3` lists the components (reference, controller, plant) that
    // use their FMI 3.0 twin.
    std::string system(const std::string& name, const std::set<std::string>& fmi3) {
        std::string ssd = read_file(FLM_PAPER_EXAMPLE_SSD);
        for (const auto& [component, id] : std::vector<std::pair<std::string, std::string>>{
                 {"reference", "flm_step"}, {"controller", "flm_lqr"}, {"plant", "flm_plant"}}) {
            const std::string from = "source=\"../../build/fmus/" + id + ".fmu\"";
            const auto pos = ssd.find(from);
            EXPECT_NE(pos, std::string::npos) << from;
            if (pos == std::string::npos)
                return {};
            // Sources are relative to the .ssd: copies of the FMUs beside it.
            const std::string source =
                std::string(fmi3.count(component) != 0 ? "fmus/fmi3/" : "fmus/") + id + ".fmu";
            if (!fs::exists(path(source))) {
                fs::create_directories(path(source).parent_path());
                fs::copy_file(fmus + "/" + source.substr(5), path(source));
            }
            ssd.replace(pos, from.size(), "source=\"" + source + "\"");
        }
        write_file(path(name), ssd);
        return name;
    }
};

TEST_F(fmi3_cli, simulate_gives_the_fmi2_twins_csv_byte_for_byte) {
    for (const auto& id : models) {
        SCOPED_TRACE(id);
        const auto a = run("simulate " + fmu2(id) + " --stop-time 0.3 --output-file fmi2.csv");
        ASSERT_EQ(a.code, 0) << a.err;
        const auto b = run("simulate " + fmu3(id) + " --stop-time 0.3 --output-file fmi3.csv");
        ASSERT_EQ(b.code, 0) << b.err;
        EXPECT_EQ(b.err, a.err);
        EXPECT_EQ(read_file(path("fmi3.csv")), read_file(path("fmi2.csv")));
        EXPECT_GT(csv("fmi3.csv").size(), 100u);
    }
}

TEST_F(fmi3_cli, simulate_sets_parameters_and_isolates) {
    // A parameter set by --set reaches the FMU through fmi3SetFloat64 (the plant's L), in-process
    // and in an isolated child, with the FMI 2.0 twin's result.
    const std::string args = " --stop-time 0.2 --set L=0.75 --set theta_0=0.1";
    ASSERT_EQ(run("simulate " + fmu2("flm_plant") + args + " --output-file a.csv").code, 0);
    const auto in_process = run("simulate " + fmu3("flm_plant") + args + " --output-file b.csv");
    ASSERT_EQ(in_process.code, 0) << in_process.err;
    const auto isolated = run("simulate " + fmu3("flm_plant") + args + " --isolate --output-file c.csv");
    ASSERT_EQ(isolated.code, 0) << isolated.err;
    EXPECT_EQ(read_file(path("b.csv")), read_file(path("a.csv")));
    EXPECT_EQ(read_file(path("c.csv")), read_file(path("a.csv")));
    // And it matters: another initial angle gives other numbers.
    ASSERT_EQ(run("simulate " + fmu3("flm_plant") +
                  " --stop-time 0.2 --set L=0.75 --set theta_0=0.2 "
                  "--output-file d.csv")
                  .code,
              0);
    EXPECT_TRUE(read_file(path("d.csv")) != read_file(path("b.csv")));
    EXPECT_EQ(csv("d.csv")[1][1], "0.2");
}

TEST_F(fmi3_cli, run_all_fmi3_and_mixed_systems_match_the_all_fmi2_system) {
    const auto all2 = system("all2.ssd", {});
    ASSERT_EQ(run("run " + all2 + " --stop-time 0.5 --output-file all2.csv").code, 0);
    const auto reference = read_file(path("all2.csv"));
    ASSERT_GT(csv("all2.csv").size(), 100u);
    const std::vector<std::set<std::string>> mixes = {
        {"reference", "controller", "plant"}, {"plant"}, {"controller"}, {"reference", "plant"}};
    int k = 0;
    for (const auto& mix : mixes) {
        const std::string name = "mix" + std::to_string(k++);
        SCOPED_TRACE(name);
        const auto ssd = system(name + ".ssd", mix);
        const auto r = run("run " + ssd + " --stop-time 0.5 --output-file " + name + ".csv");
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(read_file(path(name + ".csv")), reference);
    }
    // Isolated: the FMI 3.0 plant and the FMI 2.0 controller in children.
    const auto r =
        run("run " + system("iso.ssd", {"plant"}) + " --stop-time 0.5 --isolate --output-file iso.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(read_file(path("iso.csv")), reference);
}

TEST_F(fmi3_cli, sweep_on_the_fmi3_systems_gives_the_fmi2_table) {
    const std::string ssp = "LQR_L050_dist.ssp";
    const std::string args = " --vary plant.L=0.5:0.7:3 --jobs 2 --stop-time 2.5";
    const auto a = run("sweep '" FLM_PAPER_SSP_DIR "/" + ssp + "'" + args + " --out s2");
    ASSERT_EQ(a.code, 0) << a.err;
    const auto b = run("sweep '" FLM_PAPER_SSP_DIR "/fmi3/" + ssp + "'" + args + " --out s3");
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_EQ(csv("s3/sweep.csv").size(), 4u); // header and three runs
    EXPECT_EQ(read_file(path("s3/sweep.csv")), read_file(path("s2/sweep.csv")));
}

TEST_F(fmi3_cli, trace_shows_the_fmi3_calls) {
    const auto r = run("simulate " + fmu3("flm_step") +
                       " --stop-time 0.002 --step-size 0.001 --trace-fmi "
                       "--output-file t.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* call :
         {"[fmi3] flm_step: fmi3InstantiateCoSimulation(", "eventModeUsed=fmi3False",
          "fmi3EnterInitializationMode(toleranceDefined=", "fmi3ExitInitializationMode() -> fmi3OK",
          "fmi3DoStep(currentCommunicationPoint=0.001", "terminateSimulation=fmi3False",
          "fmi3Terminate() -> fmi3OK", "fmi3FreeInstance()"})
        EXPECT_NE(r.out.find(call), std::string::npos) << call << " not in:\n" << r.out;
    EXPECT_EQ(r.out.find("[fmi2]"), std::string::npos) << r.out;
}

TEST_F(fmi3_cli, a_model_that_asks_to_stop_ends_the_run_like_its_fmi2_twin) {
    const std::string stair3 = "'" FLM_FMI3_FIXTURE_DIR "/stair_stop3.fmu'";
    ASSERT_EQ(run("simulate " + fx("stair_stop.fmu") + " --output-file fmi2.csv").code, 0);
    for (const char* isolate : {"", " --isolate"}) {
        SCOPED_TRACE(isolate);
        const auto r = run("simulate " + stair3 + isolate +
                           " --output-variables counter,time_reached --output-file fmi3.csv");
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_NE(r.err.find("notice: stair_stop3 asked to stop the simulation at t=9"), std::string::npos)
            << r.err;
        EXPECT_EQ(read_file(path("fmi3.csv")), read_file(path("fmi2.csv")));
        EXPECT_FALSE(fs::exists(path("fmi3.csv.partial.csv")));
    }
    // fmi3Discard without terminateSimulation is a failed step.
    const auto r = run("simulate " + stair3 + " --set terminate=false --output-file d.csv");
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_NE(r.err.find("fmi3DoStep"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("returned fmi3Discard: stop_at reached"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("d.csv")));
    // Int32, Boolean and String variables: read, set and recorded.
    const auto s = run("simulate " + stair3 + " --stop-time 1 --set label=steps --output-file s.csv");
    ASSERT_EQ(s.code, 0) << s.err;
    const auto rows = csv("s.csv");
    ASSERT_EQ(rows.front(), (std::vector<std::string>{"time", "counter", "time_reached", "label_out"}));
    EXPECT_EQ(rows.back(), (std::vector<std::string>{"1", "1", "1", "\"steps\""}));
}

TEST_F(fmi3_cli, info_names_the_fmi3_attributes_and_platform) {
    const auto r = run("info " + fmu3("flm_plant"));
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* text :
         {"fmiVersion                              3.0", "instantiationToken", "canGetAndSetFMUState",
          "x86_64-linux                            binaries/x86_64-linux/flm_plant.so: ELF64 x86-64",
          " Float64 ", "independent"})
        EXPECT_NE(r.out.find(text), std::string::npos) << text << " not in:\n" << r.out;
    EXPECT_EQ(r.out.find("not an FMI"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("canRunAsynchronuously"), std::string::npos) << r.out; // FMI 2.0 only
}

TEST_F(fmi3_cli, check_applies_its_fmi3_rules) {
    const auto r = run("check " + fmu3("flm_lqr"));
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(r.out.find("MD-002"), std::string::npos) << r.out; // once: "fmiVersion is '3.0', not '2.0'"
    EXPECT_EQ(r.out.find("not an FMI 2.0 platform folder"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("flm_lqr.fmu: 0 errors, 0 warnings"), std::string::npos) << r.out;
}

TEST_F(fmi3_cli, paper_on_fmi3_writes_the_same_files_byte_for_byte) {
    const auto a = run("paper --jobs 2 --no-figures --out fmi2");
    ASSERT_EQ(a.code, 0) << a.err;
    const auto b = run("paper --fmi 3 --jobs 2 --no-figures --out fmi3");
    ASSERT_EQ(b.code, 0) << b.err;
    std::size_t compared = 0;
    for (const auto& e : fs::directory_iterator(path("fmi2"))) {
        SCOPED_TRACE(e.path().filename().string());
        ASSERT_TRUE(fs::is_regular_file(path("fmi3") / e.path().filename()));
        EXPECT_EQ(read_file(path("fmi3") / e.path().filename()), read_file(e.path()));
        ++compared;
    }
    // metrics.csv, coupling.csv, eigenvalues.csv, report.md and the 24 <run_id>.csv.
    EXPECT_EQ(compared, 28u);
    EXPECT_EQ(std::distance(fs::directory_iterator(path("fmi3")), fs::directory_iterator()), 28);
    EXPECT_FALSE(read_file(path("fmi3/metrics.csv")).empty());
    EXPECT_FALSE(read_file(path("fmi3/LQR_L075_dist.csv")).empty());
}

TEST_F(fmi3_cli, paper_fmi_option_is_checked) {
    const auto r = run("paper --fmi 4 --out x");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--fmi: expected 2 or 3, not '4'"), std::string::npos) << r.err;
    const auto s = run("paper --fmi 3 --ssp-dir . --out x");
    EXPECT_EQ(s.code, 2) << s.err;
    EXPECT_NE(s.err.find("--fmi 3 selects the default --ssp-dir's fmi3 folder"), std::string::npos) << s.err;
    EXPECT_FALSE(fs::exists(path("x")));
}

} // namespace
