// flm-cosim run/simulate --isolate: bit-identical results to in-process runs, and the fault-injection
// FMU (tests/fixtures/fault_fmu): fmi2Error and fmi2Discard end with exit 4 and a partial CSV naming
// instance, call and time; a hang under --timeout ends with exit 6 in about the timeout; a SIGSEGV
// ends with exit 4 naming the signal; no child process outlives the master.

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <iostream>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>

#include "../master/test_support.hpp"
#include "flm/master/fmu_archive.hpp"
#include "process_support.hpp"

extern char** environ;

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;
using namespace std::chrono_literals;

namespace {

#ifdef __SANITIZE_ADDRESS__
constexpr bool slow_build = true; // every child starts the sanitizer runtime
#else
constexpr bool slow_build = false;
#endif

struct result {
    int code = -1;   ///< exit status, or -1 when killed by a signal
    int signal = 0;  ///< the signal that ended it
    std::string out; ///< stdout
    std::string err; ///< stderr
    std::chrono::duration<double> took{};
};

class isolation_cli : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        // Orphans of flm-cosim (a child it failed to reap) become ours, so a leak is visible below.
        ::prctl(PR_SET_CHILD_SUBREAPER, 1);
        let_sigsegv_through();
    }

    temp_dir dir_{"flm-isolation-test-"};

    void SetUp() override {
        for (const char* f : {"foreign_gain.fmu", "foreign_integrator.fmu", "fault_fmu.fmu",
                              "fault_system.ssd", "feedback.ssd"})
            fs::copy_file(fixture(f), dir_.path() / f);
    }

    void TearDown() override {
        // Anything left is an orphaned child of flm-cosim (a leak), running or a zombie.
        std::this_thread::sleep_for(100ms); // PR_SET_PDEATHSIG and reparenting are asynchronous
        const auto left = children_of(::getpid());
        for (pid_t p : left) {
            ::kill(p, SIGKILL);
            ::waitpid(p, nullptr, 0);
        }
        EXPECT_TRUE(left.empty()) << left.size() << " process(es) outlived flm-cosim";
    }

    // Runs flm-cosim in the test folder with stdout/stderr captured.
    result run(const std::vector<std::string>& args) {
        std::vector<std::string> argv_s{FLM_COSIM};
        argv_s.insert(argv_s.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (auto& a : argv_s)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        const std::string out = (dir_.path() / "stdout.txt").string();
        const std::string err = (dir_.path() / "stderr.txt").string();
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addchdir_np(&fa, dir_.path().c_str());
        posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        // A known fd 3 (not a socket), whatever this process has there.
        posix_spawn_file_actions_addopen(&fa, 3, "/dev/null", O_RDONLY, 0);
        result r;
        pid_t pid = -1;
        const auto t0 = std::chrono::steady_clock::now();
        const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&fa);
        EXPECT_EQ(rc, 0);
        int status = 0;
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        r.took = std::chrono::steady_clock::now() - t0;
        if (WIFEXITED(status))
            r.code = WEXITSTATUS(status);
        else if (WIFSIGNALED(status))
            r.signal = WTERMSIG(status);
        r.out = read_file(out);
        r.err = read_file(err);
        fs::remove(out);
        fs::remove(err);
        return r;
    }

    fs::path path(const std::string& name) const { return dir_.path() / name; }
    std::string file(const std::string& name) const { return read_file(path(name)); }

    static std::string last_line(const std::string& text) {
        const auto end = text.find_last_not_of('\n');
        if (end == std::string::npos)
            return "";
        const auto newline = text.rfind('\n', end);
        const auto begin = newline == std::string::npos ? 0 : newline + 1;
        return text.substr(begin, end + 1 - begin);
    }
};

} // namespace

TEST_F(isolation_cli, run_isolated_is_bit_identical_to_in_process) {
    const auto a = run({"run", "feedback.ssd", "--output-file", "a.csv", "--trace-fmi"});
    ASSERT_EQ(a.code, 0) << a.err;
    const auto b = run({"run", "feedback.ssd", "--output-file", "b.csv", "--trace-fmi", "--isolate"});
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_EQ(file("a.csv"), file("b.csv"));
    EXPECT_GT(file("a.csv").size(), 100u);
    // The same fmi2 calls in the same order, apart from each process's resource folder.
    auto mask = [](std::string t) {
        for (auto at = t.find("file://"); at != std::string::npos; at = t.find("file://", at + 1))
            t.erase(at, t.find('"', at) - at);
        return t;
    };
    EXPECT_EQ(mask(a.out), mask(b.out));
    EXPECT_NE(b.out.find("fmi2FreeInstance"), std::string::npos);
}

TEST_F(isolation_cli, simulate_isolated_is_bit_identical_to_in_process) {
    const auto a = run({"simulate", "foreign_gain.fmu", "--output-file", "a.csv", "--set", "k=0.3"});
    ASSERT_EQ(a.code, 0) << a.err;
    const auto b =
        run({"simulate", "foreign_gain.fmu", "--output-file", "b.csv", "--set", "k=0.3", "--isolate"});
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_EQ(file("a.csv"), file("b.csv"));
}

TEST_F(isolation_cli, fmu_stdout_stays_off_the_protocol_channel) {
    const auto in_process = run({"simulate", "fault_fmu.fmu", "--output-file", "a.csv"});
    ASSERT_EQ(in_process.code, 0) << in_process.err;
    EXPECT_NE(in_process.out.find("fault_fmu: this line on stdout"), std::string::npos);
    const auto isolated = run({"simulate", "fault_fmu.fmu", "--output-file", "b.csv", "--isolate"});
    ASSERT_EQ(isolated.code, 0) << isolated.err;
    EXPECT_EQ(isolated.out.find("fault_fmu: this line"), std::string::npos) << isolated.out;
    EXPECT_NE(isolated.err.find("fault_fmu: this line on stdout"), std::string::npos); // the child's stdout
    EXPECT_EQ(file("a.csv"), file("b.csv"));
}

TEST_F(isolation_cli, fail_at_step_gives_exit_4_and_the_same_partial_result_both_ways) {
    const std::string expected = "# INCOMPLETE: faulty fmi2DoStep at t=0.2: returned fmi2Error: fail_at_step "
                                 "reached at step 3 (t=0.2)";
    for (const bool isolate : {false, true}) {
        std::vector<std::string> args{"run",   "fault_system.ssd",     "--output-file", "out.csv",
                                      "--set", "faulty.fail_at_step=3"};
        if (isolate)
            args.push_back("--isolate");
        const auto r = run(args);
        EXPECT_EQ(r.code, 4) << r.err;
        EXPECT_FALSE(fs::exists(path("out.csv")));
        ASSERT_TRUE(fs::exists(path("out.csv.partial.csv"))) << r.err;
        const std::string partial = file("out.csv.partial.csv");
        EXPECT_EQ(last_line(partial), expected) << "isolate=" << isolate;
        EXPECT_NE(partial.find("\n0.2,"), std::string::npos); // the rows up to t = 0.2 are there
        EXPECT_EQ(partial.find("\n0.3,"), std::string::npos);
        EXPECT_NE(r.err.find("faulty: fmi2DoStep at t=0.2: returned fmi2Error"), std::string::npos) << r.err;
        fs::remove(path("out.csv.partial.csv"));
    }
}

TEST_F(isolation_cli, discard_at_step_is_an_fmu_error_like_in_process) {
    for (const bool isolate : {false, true}) {
        std::vector<std::string> args{"run",   "fault_system.ssd",        "--output-file", "out.csv",
                                      "--set", "faulty.discard_at_step=2"};
        if (isolate)
            args.push_back("--isolate");
        const auto r = run(args);
        EXPECT_EQ(r.code, 4) << r.err;
        EXPECT_FALSE(fs::exists(path("out.csv")));
        EXPECT_EQ(last_line(file("out.csv.partial.csv")),
                  "# INCOMPLETE: faulty fmi2DoStep at t=0.1: returned fmi2Discard: discard_at_step reached "
                  "at step 2 "
                  "(t=0.1)")
            << "isolate=" << isolate;
        fs::remove(path("out.csv.partial.csv"));
    }
}

TEST_F(isolation_cli, hang_with_timeout_gives_exit_6_within_about_the_timeout) {
    const auto r = run({"run", "fault_system.ssd", "--output-file", "out.csv", "--set",
                        "faulty.hang_at_step=3", "--isolate", "--timeout", "1"});
    EXPECT_EQ(r.code, 6) << r.err;
    EXPECT_LT(r.took, slow_build ? 6s : 2.5s);
    EXPECT_GE(r.took, 0.9s);
    EXPECT_FALSE(fs::exists(path("out.csv")));
    EXPECT_EQ(last_line(file("out.csv.partial.csv")),
              "# INCOMPLETE: faulty fmi2DoStep at t=0.2: no reply within the --timeout of 1 s; child killed");
    EXPECT_NE(r.err.find("faulty: fmi2DoStep at t=0.2: no reply within the --timeout of 1 s"),
              std::string::npos)
        << r.err;
    // The warning logged just before the hang reached the master's log, with the instance name.
    EXPECT_NE(r.err.find("faulty [fmi2Warning] logStatusWarning: hang_at_step reached"), std::string::npos)
        << r.err;
}

TEST_F(isolation_cli, segv_gives_exit_4_naming_signal_instance_call_and_time) {
    const auto r = run({"run", "fault_system.ssd", "--output-file", "out.csv", "--set",
                        "faulty.segv_at_step=4", "--isolate"});
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_FALSE(fs::exists(path("out.csv")));
    const std::string incomplete = last_line(file("out.csv.partial.csv"));
    EXPECT_EQ(incomplete.rfind("# INCOMPLETE: faulty fmi2DoStep at t=0.3: child process died: SIGSEGV", 0),
              0u)
        << incomplete;
    EXPECT_NE(r.err.find("faulty: fmi2DoStep at t=0.3: child process died: SIGSEGV"), std::string::npos)
        << r.err;
}

TEST_F(isolation_cli, simulate_isolate_reports_a_segv) {
    const auto r = run({"simulate", "fault_fmu.fmu", "--output-file", "out.csv", "--set", "segv_at_step=2",
                        "--isolate", "--timeout", "30"});
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_EQ(last_line(file("out.csv.partial.csv"))
                  .rfind("# INCOMPLETE: fault_fmu fmi2DoStep at t=0.1: child process died: SIGSEGV", 0),
              0u);
}

TEST_F(isolation_cli, in_process_a_segv_is_the_masters_own_crash) {
    // What --isolate is for: without it the FMU's crash kills flm-cosim, and no partial result is left.
    // Nor can its extracted FMUs be removed: they go to a TMPDIR inside this test's folder.
    const char* tmpdir = std::getenv("TMPDIR");
    const std::string saved = tmpdir != nullptr ? tmpdir : "";
    fs::create_directory(path("tmp"));
    ::setenv("TMPDIR", path("tmp").c_str(), 1);
    const auto r =
        run({"run", "fault_system.ssd", "--output-file", "out.csv", "--set", "faulty.segv_at_step=4"});
    if (tmpdir != nullptr)
        ::setenv("TMPDIR", saved.c_str(), 1);
    else
        ::unsetenv("TMPDIR");
    EXPECT_EQ(r.signal, SIGSEGV) << "exit " << r.code << ": " << r.err;
    EXPECT_FALSE(fs::exists(path("out.csv.partial.csv")));
}

TEST_F(isolation_cli, the_slave_subcommand_is_not_for_direct_use) {
    const auto r = run({"slave"}); // fd 3 is /dev/null here
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("not a socket"), std::string::npos) << r.err;
}

TEST_F(isolation_cli, paper_system_isolated_is_bit_identical_and_costs_this_much_per_step) {
    if (!FLM_HAVE_PAPER_FMUS)
        GTEST_SKIP() << "this tree does not build flm_plant, flm_lqr and flm_step";
    std::string ssd = read_file(FLM_PAPER_SSD);
    for (auto at = ssd.find("../../build/fmus/"); at != std::string::npos; at = ssd.find("../../build/fmus/"))
        ssd.erase(at, std::string("../../build/fmus/").size());
    write_file(path("lqr.ssd"), ssd);
    for (const char* f : {"flm_step.fmu", "flm_lqr.fmu", "flm_plant.fmu"})
        fs::copy_file(fs::path(FLM_FMU_DIR) / f, path(f));
    const std::string stop = "0.2"; // 2000 steps of 0.1 ms
    const auto a = run({"run", "lqr.ssd", "--stop-time", stop, "--output-file", "a.csv"});
    ASSERT_EQ(a.code, 0) << a.err;
    const auto b = run({"run", "lqr.ssd", "--stop-time", stop, "--output-file", "b.csv", "--isolate"});
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_EQ(file("a.csv"), file("b.csv"));
    const double steps = 2000;
    std::cout << "plant+lqr+step, 2000 steps: in-process " << a.took.count() / steps * 1e6
              << " us/step, isolated " << b.took.count() / steps * 1e6
              << " us/step (whole process, start-up included)\n";
}
