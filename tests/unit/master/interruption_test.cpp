// The interruption facility. install() changes the whole process (blocked signals, a signal
// thread), so every case that needs it runs in a forked child, which reports through its exit
// status; the test process itself never installs it.

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/interruption.hpp"
#include "flm/master/safe_output.hpp"
#include "test_support.hpp"

extern char** environ;

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

/// Runs `body` in a forked child; returns its wait status. The body must end with _exit or a signal.
template <class F> int in_child(F&& body) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        body();
        ::_exit(99);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return status;
}

/// Waits up to 10 s for `cond`.
template <class F> bool eventually(F&& cond) {
    for (int i = 0; i < 1000; ++i) {
        if (cond())
            return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

TEST(interruption, signal_names) {
    EXPECT_EQ(interruption::signal_name(SIGTERM), "SIGTERM");
    EXPECT_EQ(interruption::signal_name(SIGINT), "SIGINT");
    EXPECT_EQ(interruption::signal_name(SIGHUP), "SIGHUP");
}

TEST(interruption, interrupted_error_message_and_exit_code) {
    const interrupted_error e(SIGTERM, 0.35);
    EXPECT_STREQ(e.what(), "interrupted by SIGTERM at t=0.35");
    EXPECT_EQ(e.code(), errc::interrupted);
    EXPECT_EQ(exit_code(e), 128 + SIGTERM);
    EXPECT_EQ(exit_code(error(errc::timeout, "x")), 6); // --timeout keeps its own code
}

TEST(interruption, request_is_seen_and_cleared) {
    EXPECT_EQ(interruption::requested(), 0);
    interruption::request(SIGHUP);
    EXPECT_EQ(interruption::requested(), SIGHUP);
    interruption::clear_request();
    EXPECT_EQ(interruption::requested(), 0);
}

// Without a graceful scope the first signal exits at once with 128 + signal, removing the
// registered temporaries: an extracted-FMU folder (temp_dir) and an output temporary.
TEST(interruption, first_signal_without_graceful_scope_exits_and_removes_temporaries) {
    temp_dir scratch("flm-interrupt-test-");
    const fs::path tmpdir = scratch.path() / "tmp";
    fs::create_directory(tmpdir);
    const int status = in_child([&] {
        ::setenv("TMPDIR", tmpdir.c_str(), 1);
        interruption::install();
        temp_dir extracted; // TMPDIR/flm-cosim-XXXXXX
        write_file(extracted.path() / "binaries" / "x.so", "code");
        output_file out{output_target(scratch.path() / "out.csv")};
        out.write("time\n");
        ::kill(::getpid(), SIGTERM);
        std::this_thread::sleep_for(std::chrono::seconds(10));
        ::_exit(1); // not reached: the signal thread exits first
    });
    ASSERT_TRUE(WIFEXITED(status)) << status;
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
    EXPECT_TRUE(fs::is_empty(tmpdir));
    EXPECT_EQ(std::distance(fs::directory_iterator(scratch.path()), fs::directory_iterator()),
              1); // tmp/ only
}

// In a graceful scope the first signal is a request that the run loop sees; the second exits at
// once, still removing the temporaries.
TEST(interruption, graceful_scope_turns_first_signal_into_request_and_second_exits) {
    temp_dir scratch("flm-interrupt-test-");
    const fs::path tmpdir = scratch.path() / "tmp";
    fs::create_directory(tmpdir);
    const int status = in_child([&] {
        ::setenv("TMPDIR", tmpdir.c_str(), 1);
        interruption::install();
        interruption::graceful_scope graceful;
        temp_dir extracted;
        ::kill(::getpid(), SIGINT);
        if (!eventually([] { return interruption::requested() == SIGINT; }))
            ::_exit(2);
        if (!fs::exists(extracted.path()))
            ::_exit(3); // the first signal removed nothing
        ::kill(::getpid(), SIGHUP);
        std::this_thread::sleep_for(std::chrono::seconds(10));
        ::_exit(4);
    });
    ASSERT_TRUE(WIFEXITED(status)) << status;
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGHUP);
    EXPECT_TRUE(fs::is_empty(tmpdir));
}

// An immediate exit kills and reaps the registered children.
TEST(interruption, immediate_exit_kills_registered_children) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const int status = in_child([&] {
        ::close(fds[0]);
        interruption::install();
        const pid_t grandchild = ::fork();
        if (grandchild == 0) {
            ::pause();
            ::_exit(0);
        }
        interruption::add_child(grandchild);
        (void)!::write(fds[1], &grandchild, sizeof grandchild);
        ::kill(::getpid(), SIGTERM);
        std::this_thread::sleep_for(std::chrono::seconds(10));
        ::_exit(1);
    });
    ::close(fds[1]);
    pid_t grandchild = -1;
    ASSERT_EQ(::read(fds[0], &grandchild, sizeof grandchild), static_cast<ssize_t>(sizeof grandchild));
    ::close(fds[0]);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
    EXPECT_TRUE(eventually([&] { return ::kill(grandchild, 0) != 0; })) << "grandchild still alive";
}

// A signal ignored when the process started (nohup, a background job) stays ignored.
TEST(interruption, signal_ignored_on_entry_stays_ignored) {
    const int status = in_child([] {
        ::signal(SIGHUP, SIG_IGN);
        interruption::install();
        ::kill(::getpid(), SIGHUP);
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        ::_exit(0);
    });
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
}

// Children started with reset_signals() do not inherit the blocked mask: a SIGTERM ends them.
TEST(interruption, spawned_children_get_the_signals_back) {
    const int status = in_child([] {
        interruption::install();
        posix_spawnattr_t attr;
        posix_spawnattr_init(&attr);
        if (interruption::reset_signals(attr) != 0)
            ::_exit(2);
        char sh[] = "/bin/sh", c[] = "-c", script[] = "kill -TERM $$; sleep 5; exit 7";
        char* argv[] = {sh, c, script, nullptr};
        pid_t pid = -1;
        if (::posix_spawn(&pid, "/bin/sh", nullptr, &attr, argv, environ) != 0)
            ::_exit(3);
        posix_spawnattr_destroy(&attr);
        int st = 0;
        ::waitpid(pid, &st, 0);
        ::_exit(WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM ? 0 : 4);
    });
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
}

} // namespace
