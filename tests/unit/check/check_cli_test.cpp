// `flm-cosim check` on the command line (label e2e): exit codes, text and JSON reports.

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include "binary_fixtures.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using flm::master::test::read_file;
using flm::master::test::write_zip;

struct result {
    int code;
    std::string out;
};

result cosim(const std::string& args) {
    const std::string cmd = std::string(FLM_COSIM) + " " + args + " 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    if (p == nullptr)
        return {-1, ""};
    std::string out;
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0)
        out.append(buf.data(), n);
    const int status = ::pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

class check_cli : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("flm-check-cli-" + std::to_string(::getpid()));
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path make(const std::string& name, const std::string& xml, const std::string& lib) {
        const auto f = dir_ / name;
        write_zip(f, {{"modelDescription.xml", xml},
                      {"binaries/linux64/" + lib + ".so",
                       read_file(fs::path(FLM_CHECK_LIB_DIR) / (lib + ".so")), 0100755}});
        return f;
    }

    static std::string xml(const std::string& id, const std::string& version = "2.0") {
        return R"(<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion=")" +
               version + R"(" modelName="m" guid="{1}">
  <CoSimulation modelIdentifier=")" +
               id + R"("/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1" dependencies=""/></Outputs></ModelStructure>
</fmiModelDescription>
)";
    }

    fs::path dir_;
};

TEST_F(check_cli, clean_fmu_exits_0_with_a_summary) {
    const auto f = make("good.fmu", xml("check_good"), "check_good");
    const auto r = cosim("check " + f.string() + " --schema " FLM_SCHEMA_DIR);
    EXPECT_EQ(r.code, 0) << r.out;
    // One NOTE (the glibc the binary needs), then the summary.
    EXPECT_EQ(r.out.rfind("NOTE binaries/linux64/check_good.so needs GLIBC_", 0), 0u) << r.out;
    EXPECT_NE(r.out.find("\ngood.fmu: 0 errors, 0 warnings ("), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(" rules): clean\n"), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 2) << r.out;
}

TEST_F(check_cli, without_schema_a_note_says_the_xsd_rules_were_skipped) {
    const auto f = make("good.fmu", xml("check_good"), "check_good");
    auto r = cosim("check " + f.string());
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("NOTE XSD validation (XS-001) skipped: no --schema DIR\n"), std::string::npos)
        << r.out;
    r = cosim("check " + f.string() + " --format json");
    EXPECT_NE(r.out.find("\"notes\":[\"XSD validation (XS-001) skipped: no --schema DIR\","),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("\"run\":{\"completed\":true,\"ended\":\"stop time\",\"steps\":10,\"start_time\":0,"
                         "\"stop_time\":1,\"end_time\":1}"),
              std::string::npos)
        << r.out;
}

TEST_F(check_cli, limits_and_floors_on_the_command_line) {
    const auto f = make("good.fmu", xml("check_good"), "check_good");
    auto r = cosim("check " + f.string() + " --max-steps 4");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("NOTE run stage stopped by --max-steps 4 at t=0.4, before the stop time 1"),
              std::string::npos)
        << r.out;
    r = cosim("check " + f.string() + " --glibc-floor 2.0");
    EXPECT_EQ(r.code, 5) << r.out;
    EXPECT_NE(r.out.find("ERROR PL-004 binaries/linux64/check_good.so: needs GLIBC_"), std::string::npos)
        << r.out;
    EXPECT_EQ(cosim("check " + f.string() + " --glibc-floor 2.1000").code, 0);
}

TEST_F(check_cli, violations_exit_5_one_line_each) {
    const auto f = make("bad.fmu", xml("check_fail_step", "1.0"), "check_fail_step");
    const auto r = cosim("check " + f.string());
    EXPECT_EQ(r.code, 5) << r.out;
    EXPECT_EQ(
        r.out.rfind("ERROR MD-002 modelDescription.xml:2: fmiVersion is '1.0', not '2.0' or '3.0'\n", 0), 0u)
        << r.out;
    EXPECT_NE(r.out.find("bad.fmu: 1 error, 0 warnings"), std::string::npos) << r.out;
}

TEST_F(check_cli, runtime_failure_is_a_finding) {
    const auto f = make("step.fmu", xml("check_fail_step"), "check_fail_step");
    const auto r = cosim("check " + f.string() + " --stop-time 1 --step-size 0.05");
    EXPECT_EQ(r.code, 5) << r.out;
    EXPECT_NE(
        r.out.find("ERROR RT-003 fmi2DoStep: fmi2DoStep returned fmi2Error at t=0.25: step at t=0.25 fails"),
        std::string::npos)
        << r.out;
}

TEST_F(check_cli, json_format) {
    const auto f = make("bad.fmu", xml("check_good", "1.0"), "check_good");
    const auto r = cosim("check " + f.string() + " --format json");
    EXPECT_EQ(r.code, 5) << r.out;
    EXPECT_EQ(r.out.front(), '{') << r.out;
    EXPECT_NE(r.out.find("\"id\":\"MD-002\""), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\"clean\":false}"), std::string::npos) << r.out;
}

TEST_F(check_cli, usage_and_input_errors) {
    EXPECT_EQ(cosim("check").code, 2);
    EXPECT_EQ(cosim("check a.fmu b.fmu").code, 2);
    EXPECT_EQ(cosim("check x.fmu --format xml").code, 2);
    EXPECT_EQ(cosim("check x.fmu --step-size -1").code, 2);
    EXPECT_EQ(cosim("check x.fmu --max-steps 0").code, 2);
    EXPECT_EQ(cosim("check x.fmu --max-steps 1.5").code, 2);
    EXPECT_EQ(cosim("check x.fmu --timeout 0").code, 2);
    EXPECT_EQ(cosim("check x.fmu --glibc-floor latest").code, 2);
    const auto f = make("good.fmu", xml("check_good"), "check_good");
    EXPECT_EQ(cosim("check " + f.string() + " --schema " + dir_.string()).code, 2);
    EXPECT_EQ(cosim("check " + (dir_ / "missing.fmu").string()).code, 3);
    const auto stop = cosim("check " + f.string() + " --stop-time -1");
    EXPECT_EQ(stop.code, 2) << stop.out;
    EXPECT_NE(stop.out.find("--stop-time -1 is not after the experiment's start time 0"), std::string::npos)
        << stop.out;
    const auto help = cosim("check --help");
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.out.find("usage: flm-cosim check MODEL.fmu"), std::string::npos) << help.out;
    const auto list = cosim("check --list-rules");
    EXPECT_EQ(list.code, 0);
    EXPECT_NE(list.out.find("| `MD-012` | error |"), std::string::npos) << list.out;
    EXPECT_NE(list.out.find("| `AR-308` | warning |"), std::string::npos) << list.out; // FMI 3.0
}

TEST_F(check_cli, an_fmi3_fmu_gets_the_fmi3_rules_and_exits_0) {
    const fs::path file = fs::path(FLM_FMU_DIR) / "fmi3" / "flm_plant.fmu";
    if (!fs::exists(file))
        GTEST_SKIP() << "no " << file;
    const auto r = cosim("check " + file.string() + " --schema " FLM_SCHEMA3_DIR " --format json");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("\"findings\":[]"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\"completed\":true"), std::string::npos) << r.out;
    const auto fmi2_schema = cosim("check " + file.string() + " --schema " FLM_SCHEMA_DIR);
    EXPECT_EQ(fmi2_schema.code, 2) << fmi2_schema.out;
    EXPECT_NE(fmi2_schema.out.find("has no fmi3ModelDescription.xsd"), std::string::npos) << fmi2_schema.out;
}

TEST_F(check_cli, info_lists_the_platforms_an_fmu_carries) {
    const auto f = dir_ / "two.fmu";
    write_zip(f, {{"modelDescription.xml", xml("check_good")},
                  {"binaries/linux64/check_good.so", read_file(fs::path(FLM_CHECK_LIB_DIR) / "check_good.so"),
                   0100755},
                  {"binaries/win64/check_good.dll",
                   flm::check::test::pe_dll(true, 0x8664, flm::check::test::fmi2_functions())},
                  {"binaries/win32/readme.txt", "no binary here"}});
    const auto r = cosim("info " + f.string());
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("platforms (3)\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("binaries/linux64/check_good.so: ELF64 x86-64 shared object, needs GLIBC_"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("binaries/win32/: no check_good.dll, 1 other file"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("binaries/win64/check_good.dll: PE32+ AMD64 DLL, 34 fmi2 functions exported"),
              std::string::npos)
        << r.out;
}

/// FLM_CHECK_FMU_DIR from the environment (e.g. build-dist/fmus), else this build's FMUs; with
/// FLM_CHECK_GLIBC_FLOOR, also --glibc-floor.
TEST_F(check_cli, our_fmus_exit_0) {
    const char* env_dir = std::getenv("FLM_CHECK_FMU_DIR");
    const fs::path fmus = env_dir != nullptr && *env_dir != '\0' ? fs::path(env_dir) : fs::path(FLM_FMU_DIR);
    const char* floor = std::getenv("FLM_CHECK_GLIBC_FLOOR");
    const std::string floor_option =
        floor != nullptr && *floor != '\0' ? std::string(" --glibc-floor ") + floor : "";
    std::stringstream in(FLM_CHECK_FMUS);
    std::string id;
    std::size_t n = 0;
    while (std::getline(in, id, ',')) {
        const fs::path file = fmus / (id + ".fmu");
        if (!fs::exists(file))
            continue;
        ++n;
        const auto r = cosim("check " + file.string() + " --schema " FLM_SCHEMA_DIR + floor_option);
        EXPECT_EQ(r.code, 0) << id << ": " << r.out;
    }
    if (n == 0) {
        if (env_dir != nullptr)
            FAIL() << "no FMUs in FLM_CHECK_FMU_DIR=" << fmus;
        GTEST_SKIP() << "no FMUs built";
    }
}

} // namespace
