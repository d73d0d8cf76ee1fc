// `flm-cosim sweep` and `flm-cosim merge` end to end on a small system of the project's FMUs:
// reference (flm_step, r_final) -> lag (flm_test_lag, T y' = K u - y). theta = lag.y, alpha = V_m =
// lag.e = u - y. For K = 1, y = r (1 - exp(-t/T)) exactly at the sampled points, so Ts = T ln 50 and
// RMSE are known; K = 0.9 never enters the +-2 % band (Ts nan). 0 to 1 s at h = 1 ms: small enough for
// the sanitizer tree.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>

#include <gtest/gtest.h>

#include "../master/test_support.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/number_format.hpp"
#include "flm/paper/csv.hpp"
#include "flm/sweep/sampling.hpp"

extern char** environ;

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

struct result {
    int code = -1;
    std::string err;
};

const char* const lag_system = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="lag_sweep"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:flm="https://flm-fmu.example/ssp">
  <ssd:System name="lag_sweep">
    <ssd:Elements>
      <ssd:Component name="reference" source="flm_step.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
            <ssv:Parameter name="r_final"><ssv:Real value="1"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="lag" source="LAG_FMU"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="reference" startConnector="r" endElement="lag" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1">
    <ssd:Annotations>
      <ssc:Annotation type="org.flm-fmu"><flm:Experiment stepSize="0.001"/></ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
)";

const std::string signals = " --signals r=reference.r,theta=lag.y,alpha=lag.e,V_m=lag.e";

class sweep_cli : public ::testing::Test {
protected:
    temp_dir dir_{"flm-sweep-test-"};

    void SetUp() override {
        for (const char* f : {"flm_step.fmu", "flm_test_lag.fmu"})
            fs::copy_file(fs::path(FLM_FMU_DIR) / f, dir_.path() / f);
        write_system("lag.ssd", "flm_test_lag.fmu");
    }
    void write_system(const std::string& name, const std::string& lag_fmu) {
        std::string text = lag_system;
        text.replace(text.find("LAG_FMU"), 7, lag_fmu);
        write_file(dir_.path() / name, text);
    }
    result run(const std::string& args) {
        const std::string cmd =
            "cd '" + dir_.path().string() + "' && '" FLM_COSIM "' " + args + " 2> stderr.txt";
        const int status = std::system(cmd.c_str());
        result r;
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        r.err = read_file(dir_.path() / "stderr.txt");
        return r;
    }
    result sweep(const std::string& args) { return run("sweep lag.ssd" + signals + " " + args); }
    std::string text(const std::string& name) const { return read_file(dir_.path() / name); }
    // `flm-cosim args` started in the folder, in the background (stderr to bg.txt).
    pid_t start(const std::string& args) {
        fs::remove(dir_.path() / "bg.txt"); // not the last one's
        std::string cmd = "cd '"; // appended: GCC 12 warns falsely on "literal" + std::string&& at -O3
        cmd += dir_.path().string();
        cmd += "' && mkdir -p tmp && TMPDIR=\"$PWD/tmp\" exec '" FLM_COSIM "' ";
        cmd += args;
        cmd += " 2> bg.txt";
        std::string sh = "/bin/sh";
        std::string c = "-c";
        char* argv[] = {sh.data(), c.data(), cmd.data(), nullptr};
        pid_t pid = -1;
        EXPECT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, argv, environ), 0);
        return pid;
    }
    // Lines of a file now.
    std::size_t lines(const std::string& name) const {
        const std::string t = exists(name) ? text(name) : std::string();
        return static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
    }
    // Resident set size of a process now, KiB.
    static long long rss_kib(pid_t pid) {
        std::ifstream in("/proc/" + std::to_string(pid) + "/status");
        std::string line;
        while (std::getline(in, line))
            if (line.rfind("VmRSS:", 0) == 0)
                return std::stoll(line.substr(6));
        return -1;
    }
    // Starts the sweep, stops it with SIGTERM once `rows` rows are in its sweep.partial.csv, and waits.
    // `rss` gets the sweep's resident set size just before the signal.
    void interrupt(const std::string& args, const std::string& out, std::size_t rows,
                   long long* rss = nullptr, const std::string& started = " in parallel, results in ") {
        const pid_t pid = start("sweep lag.ssd" + signals + args + " --out " + out);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(100);
        // Until the sweep has started its runs (its first line on stderr) and written `rows` rows.
        while ((lines(out + "/sweep.partial.csv") < rows + 1 ||
                text("bg.txt").find(started) == std::string::npos) &&
               std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        if (rss != nullptr)
            *rss = rss_kib(pid);
        ::kill(pid, SIGTERM);
        int status = 0;
        ::waitpid(pid, &status, 0);
        ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
        ASSERT_NE(WEXITSTATUS(status), 0) << "the sweep ended before it was stopped";
        EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << text("bg.txt");
        ASSERT_FALSE(exists(out + "/sweep.csv"));
        const std::string partial = text(out + "/sweep.partial.csv");
        const auto last = partial.rfind('\n', partial.size() - 2);
        EXPECT_EQ(partial.substr(last + 1, 38), "# INCOMPLETE: interrupted by SIGTERM: ") << partial;
        EXPECT_NE(partial.find("runs done; continue with --resume\n", last), std::string::npos) << partial;
        for (const auto& e : fs::directory_iterator(dir_.path() / out)) // no temporaries left
            EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
        EXPECT_TRUE(fs::is_empty(dir_.path() / "tmp")) << "extracted FMUs left in TMPDIR";
    }
    bool exists(const std::string& name) const { return fs::exists(dir_.path() / name); }
    // sweep.csv as header -> column of fields.
    std::vector<std::map<std::string, std::string>> table(const std::string& name) const {
        std::istringstream in(text(name));
        std::string line;
        std::vector<std::string> header;
        std::vector<std::map<std::string, std::string>> rows;
        while (std::getline(in, line)) {
            if (line.empty() || line[0] == '#')
                continue;
            const auto f = flm::paper::split_csv_line(line);
            if (header.empty()) {
                header = f;
                continue;
            }
            std::map<std::string, std::string> row;
            for (std::size_t i = 0; i < f.size() && i < header.size(); ++i)
                row[header[i]] = f[i];
            rows.push_back(row);
        }
        return rows;
    }
    static double num(const std::string& s) {
        const auto x = parse_real(s);
        EXPECT_TRUE(x.has_value()) << "'" << s << "'";
        return x.value_or(NAN);
    }
};

const std::string grid = " --vary lag.T=0.05:0.2:4 --vary lag.K=0.9:1.1:3";

} // namespace

TEST_F(sweep_cli, grid_values_reach_each_run) {
    const auto r = sweep(grid + " --jobs 2 --out out");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = table("out/sweep.csv");
    ASSERT_EQ(rows.size(), 12u);
    EXPECT_EQ(text("out/sweep.csv").substr(0, 47), "run_index,lag.T,lag.K,status,Tr_s,Ts_s,OS_pct,e");
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto& row = rows[i];
        EXPECT_EQ(num(row.at("run_index")), static_cast<double>(i));
        const double T = num(row.at("lag.T"));
        const double K = num(row.at("lag.K"));
        EXPECT_NEAR(T, 0.05 + 0.05 * static_cast<double>(i / 3), 1e-15); // first --vary slowest
        EXPECT_NEAR(K, 0.9 + 0.1 * static_cast<double>(i % 3), 1e-15);
        if (K == 1.0) {
            // y = 1 - exp(-t/T) on the grid: the band |y - 1| <= 0.02 is entered at T ln 50.
            EXPECT_NEAR(num(row.at("Ts_s")), T * std::log(50.0), 2e-4) << i;
            EXPECT_NEAR(num(row.at("Tr_s")), T * std::log(9.0), 2e-4) << i;
            EXPECT_EQ(num(row.at("OS_pct")), 0.0);
        } else if (K < 1.0) {
            EXPECT_EQ(row.at("Ts_s"), "nan") << i; // y -> 0.9: never within 2 % of r = 1
        } else {
            EXPECT_GT(num(row.at("OS_pct")), 5.0) << i; // y -> 1.1
        }
        EXPECT_EQ(row.at("status"), "ok");
        EXPECT_EQ(row.at("RI"), "");              // no --nominal
        EXPECT_EQ(row.at("dist_resettle_s"), ""); // no disturbance variables in this system
    }
    EXPECT_NE(text("out/sweep.manifest").find("runs=12"), std::string::npos);
    EXPECT_FALSE(exists("out/series")); // time series only on request
}

TEST_F(sweep_cli, jobs_do_not_change_the_result) {
    ASSERT_EQ(sweep(grid + " --jobs 1 --out j1").code, 0);
    ASSERT_EQ(sweep(grid + " --jobs 2 --out j2").code, 0);
    EXPECT_EQ(text("j1/sweep.csv"), text("j2/sweep.csv"));
    EXPECT_EQ(text("j1/sweep.manifest"), text("j2/sweep.manifest"));
}

TEST_F(sweep_cli, shards_merge_into_the_unsharded_sweep) {
    const std::string nominal = " --nominal lag.T=0.1,lag.K=1";
    ASSERT_EQ(sweep(grid + nominal + " --jobs 2 --out whole").code, 0);
    for (int i = 1; i <= 3; ++i) {
        std::string folder = "s"; // appended: GCC 12 warns falsely on "literal" + std::string&& at -O3
        folder += std::to_string(i);
        const auto r =
            sweep(grid + nominal + " --jobs 1 --shard " + std::to_string(i) + "/3 --out " + folder);
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(table(folder + "/sweep.csv").size(), 4u);
    }
    const auto whole = table("whole/sweep.csv");
    EXPECT_EQ(whole[4].at("RI"), "0"); // run 4 is T = 0.1, K = 1
    EXPECT_GT(num(whole[0].at("RI")), 0.0);
    EXPECT_EQ(table("s1/sweep.csv")[0].at("RI"), ""); // the nominal (run 4) ran in shard 2/3

    auto r = run("merge s3 s1 s2 --out merged");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(text("merged/sweep.csv"), text("whole/sweep.csv"));
    EXPECT_EQ(text("merged/sweep.manifest"), text("whole/sweep.manifest"));

    r = run("merge s1 s3 --out bad1");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("4 of 12 runs missing (1, 4, 7, 10)"), std::string::npos) << r.err;
    EXPECT_FALSE(exists("bad1/sweep.csv"));

    r = run("merge s1 s2 s3 s2 --out bad2");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("appears twice"), std::string::npos) << r.err;

    ASSERT_EQ(sweep(" --vary lag.T=0.05:0.2:5 --vary lag.K=0.9:1.1:3 --shard 2/3 --out other").code, 0);
    r = run("merge s1 other s3 --out bad3");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("not a shard of the same sweep"), std::string::npos) << r.err;

    EXPECT_EQ(run("merge --out bad4").code, 2);
    r = run("merge s1 nowhere --out bad5");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("nowhere: no sweep.csv"), std::string::npos) << r.err;
}

TEST_F(sweep_cli, samples_are_the_specified_draws_in_every_shard) {
    const std::string spec = " --samples 6 --seed 12345 --vary lag.T=0.05:0.2 --vary lag.K=0.5:1.5";
    ASSERT_EQ(sweep(spec + " --jobs 2 --out all").code, 0);
    ASSERT_EQ(sweep(spec + " --jobs 1 --shard 2/2 --out half").code, 0);
    const auto all = table("all/sweep.csv");
    ASSERT_EQ(all.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
        // Independent evaluation of the help's formula: k = 2i + j + 1 (two ranges).
        for (std::size_t j = 0; j < 2; ++j) {
            std::uint64_t z = 12345ULL + (2 * i + j + 1) * 0x9E3779B97F4A7C15ULL;
            z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
            z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
            z ^= z >> 31;
            const double u = static_cast<double>(z >> 11) / 9007199254740992.0;
            const double expected = j == 0 ? 0.05 + (0.2 - 0.05) * u : 0.5 + (1.5 - 0.5) * u;
            EXPECT_EQ(num(all[i].at(j == 0 ? "lag.T" : "lag.K")), expected) << i << " " << j;
        }
    }
    const auto half = table("half/sweep.csv");
    ASSERT_EQ(half.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k)
        EXPECT_EQ(half[k], all[2 * k + 1]); // run_index 1, 3, 5: same values and same metrics
}

TEST_F(sweep_cli, a_failed_run_is_not_passed_off_as_complete) {
    ASSERT_EQ(sweep(grid + " --out out").code, 0); // an older complete result in the same folder
    // r = 10 and K = 1e308: K u overflows, the lag's output is not finite, its fmi2DoStep fails.
    const auto r = sweep(" --set reference.r_final=10 --vary lag.K=1:1e308:2 --overwrite --out out");
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_NE(r.err.find("1 of 2 runs failed"), std::string::npos) << r.err;
    EXPECT_FALSE(exists("out/sweep.csv")); // also the older one is gone
    const std::string partial = text("out/sweep.partial.csv");
    EXPECT_NE(partial.find("\n0,1,ok,"), std::string::npos) << partial;
    EXPECT_NE(partial.find("\n1,1e+308,failed,,,,,,,,,,,,,\n# FAILED: run 1: lag: fmi2DoStep"),
              std::string::npos)
        << partial;
    EXPECT_NE(partial.find("\n# INCOMPLETE: 1 of 2 runs failed\n"), std::string::npos) << partial;
    const auto m = run("merge out --out merged");
    EXPECT_EQ(m.code, 3);
    EXPECT_NE(m.err.find("did not complete"), std::string::npos) << m.err;
}

// A run that crosses a stability boundary is a result: status diverged, empty metrics, exit 0.
TEST_F(sweep_cli, divergence_is_a_result) {
    // K = 1e7: y -> 1e7 passes the default bound of 1e6; K = 1 settles.
    auto r = sweep(" --vary lag.K=1:1e7:2 --out out");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = table("out/sweep.csv");
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].at("status"), "ok");
    EXPECT_EQ(rows[1].at("status"), "diverged");
    EXPECT_NE(text("out/sweep.csv").find("\n1,1e+07,diverged,,,,,,,,,,,,,\n"), std::string::npos)
        << text("out/sweep.csv");
    EXPECT_NE(r.err.find("run 1 diverged: theta = "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("(beyond the divergence bound 1e+06)"), std::string::npos) << r.err;
    // The bound is an option: at 1.05, K = 1.1 (y -> 1.1) diverges as well.
    r = sweep(" --vary lag.K=0.9:1.1:3 --divergence-bound 1.05 --out bound");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto b = table("bound/sweep.csv");
    ASSERT_EQ(b.size(), 3u);
    EXPECT_EQ(b[0].at("status"), "ok");
    EXPECT_EQ(b[1].at("status"), "ok");
    EXPECT_EQ(b[2].at("status"), "diverged");
    EXPECT_EQ(b[2].at("RMSE_rad"), "");
    EXPECT_NE(text("bound/sweep.manifest").find("\ndivergence_bound=1.05\n"), std::string::npos);
    EXPECT_EQ(sweep(" --vary lag.K=0.9:1.1:3 --divergence-bound 0 --out zero").code, 2);
}

// --out must be absent or empty unless --resume or --overwrite: no older result beside a new one.
TEST_F(sweep_cli, a_used_output_folder_needs_resume_or_overwrite) {
    ASSERT_EQ(sweep(" --vary lag.T=0.1:0.2:4 --save-series --out out").code, 0);
    const std::string before = text("out/sweep.csv");
    auto r = sweep(" --vary lag.T=0.1:0.2:2 --out out");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("is not empty"), std::string::npos) << r.err;
    EXPECT_EQ(text("out/sweep.csv"), before); // untouched
    EXPECT_EQ(sweep(" --vary lag.T=0.1:0.2:2 --resume --overwrite --out out").code, 2);
    // A folder with anything in it counts (a stale series file of an earlier sweep, say).
    write_file(dir_.path() / "other" / "series" / "run_7.csv", "time\n");
    EXPECT_EQ(sweep(" --vary lag.T=0.1:0.2:2 --out other").code, 2);
    // --overwrite removes the old results and series first: no stale run_2.csv, run_3.csv beside the new
    // sweep.
    r = sweep(" --vary lag.T=0.1:0.2:2 --overwrite --out out");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(table("out/sweep.csv").size(), 2u);
    EXPECT_FALSE(exists("out/series"));
    write_file(dir_.path() / "out" / "notes.txt", "mine"); // not ours: kept
    ASSERT_EQ(sweep(" --vary lag.T=0.1:0.2:2 --overwrite --out out").code, 0);
    EXPECT_EQ(text("out/notes.txt"), "mine");
}

// Every name and type the command line gives is checked before the first run (exit 2, no folder made).
TEST_F(sweep_cli, options_are_checked_before_any_run) {
    for (const char* bad : {" --vary lag.T=0.1:0.2:2 --signals V_m=lag.label", // a String
                            " --vary lag.T=0.1:0.2:2 --signals V_m=lag.exact", // a Boolean
                            " --vary lag.T=0.1:0.2:2 --signals theta=lag.y,theta=lag.e",
                            " --vary lag.T=0.1:0.2:2 --disturbance lag.label,lag.T",
                            " --vary lag.T=0.1:0.2:2 --disturbance lag.K,lag.nope"}) {
        const auto r = run(std::string("sweep lag.ssd") + bad + " --out o");
        EXPECT_EQ(r.code, 2) << bad << "\n" << r.err;
        EXPECT_EQ(r.err.find("run 0"), std::string::npos) << bad << ": a run started\n" << r.err;
        EXPECT_FALSE(exists("o")) << bad;
    }
    const auto r = run("sweep lag.ssd --vary lag.T=0.1:0.2:2 --signals theta=lag.y,theta=lag.e --out o");
    EXPECT_NE(r.err.find("the role theta is given twice"), std::string::npos) << r.err;
}

// Streaming and --resume: a sweep stopped by SIGTERM midway keeps its finished rows in sweep.partial.csv, and
// --resume runs the rest: the final sweep.csv equals the uninterrupted one byte for byte, also per shard.
TEST_F(sweep_cli, a_sweep_stopped_midway_resumes_to_the_uninterrupted_result) {
    const std::string spec = " --vary lag.T=0.05:0.2:4 --vary lag.K=0.9:1.1:3 --vary lag.y_0=0:0.1:5"
                             " --nominal lag.T=0.1,lag.K=1,lag.y_0=0 --step-size 1e-4 --jobs 2";
    ASSERT_EQ(sweep(spec + " --out whole").code, 0);
    ASSERT_EQ(table("whole/sweep.csv").size(), 60u);

    interrupt(spec, "cut", 10);
    const std::size_t kept = table("cut/sweep.partial.csv").size();
    EXPECT_GE(kept, 10u);
    EXPECT_LT(kept, 60u);
    // A resume stopped at once loses nothing the interrupted sweep kept (it writes beside the old file).
    interrupt(spec + " --resume", "cut", kept);
    EXPECT_GE(table("cut/sweep.partial.csv").size(), kept);
    const std::size_t before = table("cut/sweep.partial.csv").size();
    auto r = sweep(spec + " --resume --out cut");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find(std::to_string(60 - before) + " of 60 runs (shard 1/1, resumed)"), std::string::npos)
        << r.err; // only what was missing ran
    EXPECT_EQ(text("cut/sweep.csv"), text("whole/sweep.csv"));
    EXPECT_FALSE(exists("cut/sweep.partial.csv"));
    r = sweep(spec + " --resume --out cut");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.err.find("complete already"), std::string::npos) << r.err;

    // Per shard: shard 2/3 stopped and resumed, merged with the others.
    ASSERT_EQ(sweep(spec + " --shard 1/3 --out s1").code, 0);
    ASSERT_EQ(sweep(spec + " --shard 3/3 --out s3").code, 0);
    interrupt(spec + " --shard 2/3", "s2", 5);
    EXPECT_EQ(run("merge s1 s2 s3 --out merged").code, 3); // not complete yet
    ASSERT_EQ(sweep(spec + " --shard 2/3 --resume --out s2").code, 0);
    r = run("merge s1 s2 s3 --out merged");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(text("merged/sweep.csv"), text("whole/sweep.csv"));

    // --resume refuses another sweep's folder.
    r = sweep(" --vary lag.T=0.05:0.2:4 --step-size 1e-4 --resume --out cut");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("holds another sweep"), std::string::npos) << r.err;
    EXPECT_EQ(sweep(spec + " --shard 1/3 --resume --out cut").code, 2);
}

// A grid of 10^8 points (the largest allowed) starts at once and streams its rows with little memory: nothing
// is allocated per run up front (it used to allocate every row first and end in "out of memory").
TEST_F(sweep_cli, a_huge_grid_streams_with_little_memory) {
    long long rss = 0;
    interrupt(" --vary lag.T=0.1:0.2:100000000 --stop-time 0.01", "huge", 20, &rss);
    EXPECT_GT(rss, 0);
    // Two FMUs and a few runs' buffers; under a sanitizer its shadow memory and allocator take about
    // 120 MiB more. A row allocated per point up front would take gigabytes either way.
    const long long bound_kib = FLM_SWEEP_SANITIZED ? 512 * 1024 : 64 * 1024;
    EXPECT_LT(rss, bound_kib) << "KiB resident after 20 runs";
    EXPECT_GE(table("huge/sweep.partial.csv").size(), 20u);
    EXPECT_NE(text("huge/sweep.manifest").find("\nruns=100000000\n"), std::string::npos);
}

// --resume keeps the complete rows (ok and diverged) and runs only missing, failed and cut-off ones.
TEST_F(sweep_cli, resume_runs_only_what_is_not_done) {
    const std::string spec = " --vary lag.K=1:1e7:2 --vary lag.T=0.1:0.2:3 --nominal 0"; // runs 3-5 diverge
    ASSERT_EQ(sweep(spec + " --out whole").code, 0);
    const std::string whole = text("whole/sweep.csv");
    EXPECT_NE(whole.find(",diverged,"), std::string::npos) << whole;
    // A partial file as an interrupted sweep leaves it: run 1 missing, run 3 failed, run 5's row cut short.
    std::vector<std::string> rows;
    {
        std::istringstream in(whole);
        std::string line;
        while (std::getline(in, line))
            rows.push_back(line);
    }
    ASSERT_EQ(rows.size(), 7u);
    const std::string failed = rows[4].substr(0, rows[4].find(",diverged,")) + ",failed,,,,,,,,,,,,,";
    std::string partial = rows[0] + "\n" + rows[1] + "\n" + rows[3] + "\n" + failed +
                          "\n# FAILED: run 3: lag: it broke\n" + rows[5] + "\n" + rows[6].substr(0, 10);
    fs::create_directories(dir_.path() / "part");
    fs::copy_file(dir_.path() / "whole" / "sweep.manifest", dir_.path() / "part" / "sweep.manifest");
    write_file(dir_.path() / "part" / "sweep.partial.csv", partial);
    const auto r = sweep(spec + " --resume --out part");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("3 of 6 runs (shard 1/1, resumed)"), std::string::npos) << r.err;
    for (const char* done : {"run 0 ", "run 2 ", "run 4 "}) // kept, the diverged run 4 too
        EXPECT_EQ(r.err.find(done), std::string::npos) << done << r.err;
    EXPECT_EQ(text("part/sweep.csv"), whole);

    // A row that is not this sweep's is refused with its line and column.
    write_file(dir_.path() / "bad" / "sweep.partial.csv", rows[0] + "\n" + rows[1] + "\n");
    fs::copy_file(dir_.path() / "whole" / "sweep.manifest", dir_.path() / "bad" / "sweep.manifest");
    std::string edited = text("bad/sweep.partial.csv");
    edited.replace(edited.find("\n0,1,"), 5, "\n0,2,");
    write_file(dir_.path() / "bad" / "sweep.partial.csv", edited);
    const auto b = sweep(spec + " --resume --out bad");
    EXPECT_EQ(b.code, 3) << b.err;
    EXPECT_NE(b.err.find("sweep.partial.csv:2: column lag.K: '2' is not the sweep's value 1 for run 0"),
              std::string::npos)
        << b.err;
}

TEST_F(sweep_cli, series_on_request) {
    const auto r = sweep(" --vary lag.T=0.1:0.2:2 --save-series --output-interval 0.01 --out out");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string s = text("out/series/run_1.csv");
    EXPECT_EQ(s.substr(0, s.find('\n')), "time,r,theta,alpha,V_m");
    EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 102); // header + t = 0, 0.01, ..., 1
}

TEST_F(sweep_cli, usage_errors_exit_2) {
    for (const char* bad : {"--vary lag.T=0.1:0.2 --out o",
                            "--vary lag.T=0.1:0.2:0 --out o",
                            "--vary lag.T=0.1:0.2:x --out o",
                            "--vary lag.T=0.1:0.2:3",
                            "--out o",
                            "--vary lag.nope=1:2:2 --out o",
                            "--vary nobody.T=1:2:2 --out o",
                            "--vary lag.y=1:2:2 --out o",
                            "--vary lag.substeps=1:2:3 --out o",
                            "--vary lag.T=0.1:0.2:2 --vary lag.T=1:2:2 --out o",
                            "--samples 3 --vary lag.T=0.1:0.2 --out o",
                            "--seed 3 --vary lag.T=0.1:0.2:2 --out o",
                            "--samples 3 --seed -1 --vary lag.T=0.1:0.2 --out o",
                            "--vary lag.T=0.1:0.2:2 --shard 3/2 --out o",
                            "--vary lag.T=0.1:0.2:2 --jobs 0 --out o",
                            "--vary lag.T=0.1:0.2:2 --nominal 2 --out o",
                            "--vary lag.T=0.1:0.2:2 --nominal lag.T=0.15 --out o",
                            "--vary lag.T=0.1:0.2:2 --set lag.T=1 --out o",
                            "--vary lag.T=0.1:0.2:2 --disturbance lag.K --out o",
                            "--vary lag.T=0.1:0.2:2 --step-size -1 --out o"}) {
        const auto r = sweep(bad);
        EXPECT_EQ(r.code, 2) << bad << "\n" << r.err;
    }
    EXPECT_EQ(run("sweep lag.ssd --vary lag.T=0.1:0.2:2 --signals theta=lag.nope --out o").code, 2);
    EXPECT_EQ(run("sweep lag.ssd --vary lag.T=0.1:0.2:2 --signals speed=lag.y --out o").code, 2);
    EXPECT_EQ(run("sweep missing.ssd --vary lag.T=0.1:0.2:2 --out o").code, 3);
    EXPECT_EQ(run("sweep --help").code, 0);
    EXPECT_EQ(run("merge --help").code, 0);
    EXPECT_FALSE(exists("o/sweep.csv"));
}

// An FMU that declares canBeInstantiatedOnlyOncePerProcess: refused with --jobs 2, run with --jobs 1.
TEST_F(sweep_cli, once_per_process_fmus_need_jobs_1) {
    extracted_archive lag(dir_.path() / "flm_test_lag.fmu", "modelDescription.xml");
    std::vector<zip_entry> entries;
    for (const auto& e : fs::recursive_directory_iterator(lag.root())) {
        if (!e.is_regular_file())
            continue;
        std::string data = read_file(e.path());
        const std::string name = fs::relative(e.path(), lag.root()).generic_string();
        if (name == "modelDescription.xml") {
            const std::string from = "canBeInstantiatedOnlyOncePerProcess=\"false\"";
            const auto at = data.find(from);
            ASSERT_NE(at, std::string::npos);
            data.replace(at, from.size(), "canBeInstantiatedOnlyOncePerProcess=\"true\"");
        }
        entries.push_back({name, data});
    }
    write_zip(dir_.path() / "once.fmu", entries);
    write_system("once.ssd", "once.fmu");
    auto r = run("sweep once.ssd" + signals + " --vary lag.T=0.1:0.2:3 --jobs 2 --out o2");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("canBeInstantiatedOnlyOncePerProcess"), std::string::npos) << r.err;
    r = run("sweep once.ssd" + signals + " --vary lag.T=0.1:0.2:3 --jobs 1 --out o1");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(table("o1/sweep.csv").size(), 3u);
}

#if FLM_SWEEP_PAPER_CHECK
// The default --signals fit the paper's systems, and a sweep over plant.L of the paper's LQR system gives
// the paper study's own metrics (examples/paper/golden/metrics.csv, %.6g) at 50, 75 and 100 cm.
TEST_F(sweep_cli, paper_system_reproduces_the_golden_metrics) {
    const auto r = run("sweep '" FLM_PAPER_SSP_DIR "/LQR_L050_nodist.ssp' --vary plant.L=0.5:1:3 "
                       "--nominal 0 --output-interval 0.002 --jobs 2 --out paper");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = table("paper/sweep.csv");
    ASSERT_EQ(rows.size(), 3u);
    std::map<std::string, std::map<std::string, std::string>> golden;
    {
        std::istringstream in(read_file(FLM_PAPER_GOLDEN_CSV));
        std::string line;
        std::getline(in, line);
        const auto header = flm::paper::split_csv_line(line);
        while (std::getline(in, line)) {
            const auto f = flm::paper::split_csv_line(line);
            for (std::size_t i = 0; i < f.size(); ++i)
                golden[f[0]][header[i]] = f[i];
        }
    }
    const char* const ids[] = {"LQR_L050_nodist", "LQR_L075_nodist", "LQR_L100_nodist"};
    for (std::size_t i = 0; i < 3; ++i) {
        const auto& g = golden.at(ids[i]);
        // ess is r - theta(5 s), a difference of nearly equal numbers: compared to 1e-9 rad, not to 6 digits.
        EXPECT_NEAR(num(rows[i].at("ess_rad")), num(g.at("ess_rad")), 1e-9) << ids[i];
        for (const char* c :
             {"Tr_s", "Ts_s", "OS_pct", "RMSE_rad", "vib_p2p_rad", "vib_stable_s", "V_peak_V"}) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.6g", num(rows[i].at(c)));
            EXPECT_EQ(std::string(buf), g.at(c)) << ids[i] << " " << c;
        }
        if (i > 0) { // RI against 50 cm, as the paper's Tables 6 and 9
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.6g", num(rows[i].at("RI")));
            EXPECT_EQ(std::string(buf), g.at("RI")) << ids[i];
        }
    }
}
#endif
