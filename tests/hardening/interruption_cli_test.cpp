// SIGINT, SIGTERM and SIGHUP against a running `flm-cosim simulate`, in-process and under
// --isolate: the first signal stops the run between two steps, writes `<output>.partial.csv` ending
// in `# INCOMPLETE: interrupted by SIG... at t=...`, removes every temporary (the extracted FMU in
// TMPDIR, the output's temporary, the isolated children's folders), ends the children and exits
// with 128 + signal; a second signal exits at once, still removing the temporaries. The defect:
// a signal killed flm-cosim outright and left 3.9 MB of extracted FMUs per run in TMPDIR, an orphan
// `out.csv.tmp-PID` without `# INCOMPLETE`, and the same under --isolate.

#include <chrono>
#include <csignal>
#include <sys/prctl.h>
#include <thread>

#include <gtest/gtest.h>

#include "../e2e/master/cli_process.hpp"
#include "../unit/isolation/process_support.hpp"
#include "../unit/master/test_support.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/interruption.hpp"

namespace flm::hardening {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using master::temp_dir;
using master::test::cli_process;
using master::test::fixture;
using master::test::read_file;

struct mode {
    int signal;
    bool isolate;
};

std::string name_of(const ::testing::TestParamInfo<mode>& info) {
    return master::interruption::signal_name(info.param.signal) +
           (info.param.isolate ? "_isolated" : "_in_process");
}
// GoogleTest prints a parameter into the CTest name: the mode, not its bytes (padding included).
void PrintTo(const mode& m, std::ostream* os) {
    *os << master::interruption::signal_name(m.signal) << (m.isolate ? " isolated" : " in process");
}

class interrupted_run : public ::testing::TestWithParam<mode> {
protected:
    static void SetUpTestSuite() {
        ::prctl(PR_SET_CHILD_SUBREAPER, 1); // orphans of flm-cosim become ours: a leak is visible
    }
    temp_dir dir_{"flm-interrupt-test-"};
    fs::path cwd() const { return dir_.path() / "cwd"; }
    fs::path tmp() const { return dir_.path() / "tmp"; }

    void SetUp() override {
        for (const auto& d : {cwd(), tmp(), dir_.path() / "logs"})
            fs::create_directories(d);
        fs::copy_file(fixture("dahlquist.fmu"), cwd() / "dahlquist.fmu");
        fs::copy_file(fixture("fault_fmu.fmu"), cwd() / "fault_fmu.fmu");
    }
    void TearDown() override {
        std::this_thread::sleep_for(100ms); // reparenting is asynchronous
        const auto left = master::test::children_of(::getpid());
        for (pid_t p : left) {
            ::kill(p, SIGKILL);
            ::waitpid(p, nullptr, 0);
        }
        EXPECT_TRUE(left.empty()) << left.size() << " process(es) outlived flm-cosim";
    }
    std::unique_ptr<cli_process> start(std::vector<std::string> args) {
        args.insert(args.begin(), FLM_COSIM);
        if (GetParam().isolate)
            args.push_back("--isolate");
        return std::make_unique<cli_process>(args, cwd(), dir_.path() / "logs",
                                             std::map<std::string, std::string>{{"TMPDIR", tmp().string()}});
    }
    /// Waits until the output's temporary exists: the run has started.
    bool wait_for_temporary() const {
        for (int i = 0; i < 6000; ++i) {
            for (const auto& e : fs::directory_iterator(cwd()))
                if (e.path().filename().string().rfind("out.csv.tmp-", 0) == 0)
                    return true;
            std::this_thread::sleep_for(10ms);
        }
        return false;
    }
    std::vector<std::string> names_in(const fs::path& d) const {
        std::vector<std::string> out;
        for (const auto& e : fs::directory_iterator(d))
            out.push_back(e.path().filename().string());
        std::sort(out.begin(), out.end());
        return out;
    }
};

TEST_P(interrupted_run, first_signal_stops_between_steps_and_keeps_the_partial_result) {
    const int sig = GetParam().signal;
    // 10^9 steps: the run never ends by itself.
    auto p = start({"simulate", "dahlquist.fmu", "--stop-time", "1e5", "--step-size", "1e-4",
                    "--output-interval", "0.1", "--output-file", "out.csv"});
    ASSERT_TRUE(wait_for_temporary());
    std::this_thread::sleep_for(50ms);
    p->send(sig);
    const auto r = p->wait(60s);
    ASSERT_EQ(r.signal, 0) << "killed by the signal itself";
    EXPECT_EQ(r.code, 128 + sig) << r.err;
    const std::string name = master::interruption::signal_name(sig);
    EXPECT_NE(r.err.find(name + ": stopping after the current step"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("what was recorded is in out.csv.partial.csv"), std::string::npos) << r.err;
    EXPECT_EQ(names_in(cwd()),
              (std::vector<std::string>{"dahlquist.fmu", "fault_fmu.fmu", "out.csv.partial.csv"}));
    const std::string text = read_file(cwd() / "out.csv.partial.csv");
    EXPECT_EQ(text.rfind("time,x\n0,1\n", 0), 0u);
    const auto last = text.substr(text.rfind('\n', text.size() - 2) + 1);
    EXPECT_EQ(last.rfind("# INCOMPLETE: interrupted by " + name + " at t=", 0), 0u) << last;
    EXPECT_TRUE(fs::is_empty(tmp())) << names_in(tmp()).front(); // extracted FMUs and children's folders
}

// A hung step cannot be left by the first signal; the second one exits at once, and still removes the
// temporaries and ends the children.
TEST_P(interrupted_run, second_signal_exits_at_once) {
    const int sig = GetParam().signal;
    auto p = start({"simulate", "fault_fmu.fmu", "--set", "hang_at_step=3", "--output-file", "out.csv"});
    ASSERT_TRUE(wait_for_temporary());
    std::this_thread::sleep_for(200ms); // in the hung step by now
    p->send(sig);
    std::this_thread::sleep_for(300ms);
    ASSERT_EQ(::waitpid(p->pid(), nullptr, WNOHANG), 0) << "the first signal did not wait for the step";
    p->send(SIGINT);
    const auto r = p->wait(30s);
    ASSERT_EQ(r.signal, 0) << "killed by the signal itself";
    EXPECT_EQ(r.code, 128 + SIGINT) << r.err;
    EXPECT_LT(r.took, 20s);
    EXPECT_NE(r.err.find("SIGINT: exiting at once; temporary files removed"), std::string::npos) << r.err;
    EXPECT_EQ(names_in(cwd()), (std::vector<std::string>{"dahlquist.fmu", "fault_fmu.fmu"}));
    EXPECT_TRUE(fs::is_empty(tmp()));
}

INSTANTIATE_TEST_SUITE_P(signals, interrupted_run,
                         ::testing::Values(mode{SIGTERM, false}, mode{SIGINT, false}, mode{SIGHUP, false},
                                           mode{SIGTERM, true}, mode{SIGINT, true}),
                         name_of);

} // namespace
} // namespace flm::hardening
