// What flm-cosim does to the files it is told to write, run as root (as CI containers do):
// regular files are replaced atomically with their mode kept; devices, FIFOs and standard output
// are written through and never renamed over; symlinks are followed; an output that is an input is
// refused; a missing folder is named before any FMU is loaded; a full disk or TMPDIR is exit 1.
//
// Device nodes and full file systems are made in a private mount namespace (unshare -m
// --propagation private, a tmpfs on /dev, mknod), never on the real /dev. Where the namespace
// cannot be made the cases are skipped, except under CI=true, where that is a failure.

#include <atomic>
#include <cstdlib>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <thread>

#include <gtest/gtest.h>

#include "../e2e/master/cli_process.hpp"
#include "../unit/master/test_support.hpp"
#include "flm/master/fmu_archive.hpp"

namespace flm::hardening {
namespace {

namespace fs = std::filesystem;
using master::temp_dir;
using master::test::fixture;
using master::test::process_result;
using master::test::read_file;
using master::test::run_process;
using master::test::write_file;

bool under_ci() {
    const char* ci = std::getenv("CI");
    return ci != nullptr && std::string(ci) == "true";
}

class output_files : public ::testing::Test {
protected:
    temp_dir dir_{"flm-output-files-test-"};
    fs::path cwd() const { return dir_.path() / "cwd"; }
    fs::path path(const std::string& name) const { return cwd() / name; }
    fs::path logs() const { return dir_.path() / "logs"; }

    void SetUp() override {
        fs::create_directories(cwd());
        fs::create_directories(logs());
        fs::create_directories(dir_.path() / "tmp");
        fs::copy_file(fixture("dahlquist.fmu"), path("dahlquist.fmu"));
    }
    process_result cosim(std::vector<std::string> args) {
        args.insert(args.begin(), FLM_COSIM);
        return run_process(args, cwd(), logs(), {{"TMPDIR", (dir_.path() / "tmp").string()}});
    }
    /// The files of the working folder other than the given ones (temporaries left behind).
    std::vector<std::string> others(const std::vector<std::string>& expected) const {
        std::vector<std::string> out;
        for (const auto& e : fs::directory_iterator(cwd())) {
            const auto name = e.path().filename().string();
            if (std::find(expected.begin(), expected.end(), name) == expected.end())
                out.push_back(name);
        }
        return out;
    }
    /// Runs `script` with /bin/sh in a private mount namespace; false when the namespace cannot be made.
    bool in_namespace(const std::string& script, process_result& r) {
        const auto probe =
            run_process({"/usr/bin/unshare", "-m", "--propagation", "private", "/bin/true"}, cwd(), logs());
        if (probe.code != 0)
            return false;
        r = run_process({"/usr/bin/unshare", "-m", "--propagation", "private", "/bin/sh", "-c", script},
                        cwd(), logs(), {{"COSIM", FLM_COSIM}, {"TMPDIR", (dir_.path() / "tmp").string()}});
        return true;
    }
    static std::string simulate_to(const std::string& output) {
        return "\"$COSIM\" simulate dahlquist.fmu --stop-time 1 --output-file " + output;
    }
};

#define FLM_NAMESPACE_OR_SKIP(script, r)                                                                     \
    do {                                                                                                     \
        if (!in_namespace(script, r)) {                                                                      \
            if (under_ci())                                                                                  \
                FAIL() << "unshare -m failed under CI=true: the device cases cannot run";                    \
            GTEST_SKIP() << "no private mount namespace (unshare -m failed): device cases skipped";          \
        }                                                                                                    \
    } while (false)

// The defect: `--output-file /dev/null` as root replaced /dev/null with a regular CSV file (the CSV
// was written to `<out>.tmp-PID` and renamed over the target); the same for /dev/full and /dev/stdout.
TEST_F(output_files, devices_are_written_through_and_stay_devices) {
    const std::string script = "set -u; mount -t tmpfs tmpfs /dev || exit 90\n"
                               "mknod -m 666 /dev/null c 1 3 && mknod -m 666 /dev/full c 1 7 || exit 91\n"
                               "ln -s /proc/self/fd/1 /dev/stdout\n" +
                               simulate_to("/dev/null") + " 2> null.err; echo $? > null.rc\n" +
                               simulate_to("/dev/full") + " 2> full.err; echo $? > full.rc\n" +
                               simulate_to("/dev/stdout") +
                               " > stdout.csv 2> stdout.err; echo $? > stdout.rc\n" +
                               "stat -c %F /dev/null > null.kind; stat -c %F /dev/full > full.kind\n"
                               "stat -c %F /dev/stdout > stdout.kind; ls -A /dev > dev.list\n";
    process_result r;
    FLM_NAMESPACE_OR_SKIP(script, r);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(read_file(path("null.rc")), "0\n") << read_file(path("null.err"));
    EXPECT_EQ(read_file(path("null.kind")), "character special file\n");
    // /dev/full: ENOSPC is exit 1, "output not written", naming the device.
    EXPECT_EQ(read_file(path("full.rc")), "1\n");
    EXPECT_NE(read_file(path("full.err")).find("output not written: /dev/full: No space left on device"),
              std::string::npos)
        << read_file(path("full.err"));
    EXPECT_EQ(read_file(path("full.kind")), "character special file\n");
    // /dev/stdout: the CSV went to the shell's redirection, and the link is still a link.
    EXPECT_EQ(read_file(path("stdout.rc")), "0\n") << read_file(path("stdout.err"));
    EXPECT_EQ(read_file(path("stdout.csv")).rfind("time,x\n0,1\n", 0), 0u);
    EXPECT_EQ(read_file(path("stdout.kind")), "symbolic link\n");
    // Nothing new in /dev: no temporary, no partial file.
    EXPECT_EQ(read_file(path("dev.list")), "full\nnull\nstdout\n");
}

// A full TMPDIR while extracting the FMU was exit 3, blaming an entry of the FMU.
TEST_F(output_files, full_tmpdir_is_exit_1_naming_the_folder) {
    const std::string script =
        "mkdir -p small && mount -t tmpfs -o size=8k tmpfs small || exit 90\n"
        "TMPDIR=\"$(pwd)/small\" \"$COSIM\" simulate dahlquist.fmu --output-file out.csv 2> err.txt;"
        " echo $? > rc.txt; ls -A small > left.txt\n";
    process_result r;
    FLM_NAMESPACE_OR_SKIP(script, r);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string err = read_file(path("err.txt"));
    EXPECT_EQ(read_file(path("rc.txt")), "1\n") << err;
    EXPECT_NE(err.find("(TMPDIR): No space left on device"), std::string::npos) << err;
    EXPECT_NE(err.find(cwd().string() + "/small"), std::string::npos) << err;
    EXPECT_EQ(read_file(path("left.txt")), ""); // the half-extracted folder is removed
    EXPECT_FALSE(fs::exists(path("out.csv")));
}

// A full output folder: exit 1 naming the folder; an older result there is left as it was.
TEST_F(output_files, full_output_folder_leaves_the_old_file) {
    const std::string script =
        "mkdir -p small && mount -t tmpfs -o size=12k tmpfs small || exit 90\n"
        "echo old > small/out.csv\n"
        "\"$COSIM\" simulate dahlquist.fmu --step-size 1e-4 --output-file small/out.csv"
        " 2> err.txt; echo $? > rc.txt; cat small/out.csv > kept.txt; ls -A small > left.txt\n";
    process_result r;
    FLM_NAMESPACE_OR_SKIP(script, r);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string err = read_file(path("err.txt"));
    EXPECT_EQ(read_file(path("rc.txt")), "1\n") << err;
    EXPECT_NE(err.find("output not written: small: No space left on device"), std::string::npos) << err;
    EXPECT_EQ(read_file(path("kept.txt")), "old\n");
    // The partial rule needs room too: whatever fitted is kept as the partial file, nothing else.
    const std::string left = read_file(path("left.txt"));
    EXPECT_TRUE(left == "out.csv\n" || left == "out.csv\nout.csv.partial.csv\n") << left;
}

// The defect: a FIFO given as the output was replaced by a regular file.
TEST_F(output_files, fifo_is_written_through) {
    ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
    // Opened read-write, so that neither side blocks if flm-cosim never opens the FIFO (as the old
    // writer did, renaming a regular file over it); read until flm-cosim has ended and all is drained.
    const int fd = ::open(path("pipe").c_str(), O_RDWR | O_NONBLOCK);
    ASSERT_GE(fd, 0);
    std::atomic<bool> done{false};
    std::string received;
    std::thread reader([&] {
        char buf[4096];
        for (;;) {
            pollfd p{fd, POLLIN, 0};
            if (::poll(&p, 1, 100) > 0) {
                const ssize_t n = ::read(fd, buf, sizeof buf);
                if (n > 0)
                    received.append(buf, static_cast<std::size_t>(n));
            } else if (done) {
                return;
            }
        }
    });
    const auto r = cosim({"simulate", "dahlquist.fmu", "--stop-time", "1", "--output-file", "pipe"});
    done = true;
    reader.join();
    ::close(fd);
    EXPECT_EQ(r.code, 0) << r.err;
    struct stat st {};
    ASSERT_EQ(::lstat(path("pipe").c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
    EXPECT_EQ(received.rfind("time,x\n0,1\n0.1,0.9\n", 0), 0u) << received.substr(0, 40);
    EXPECT_TRUE(others({"pipe", "dahlquist.fmu"}).empty());
}

// The defect: a symlinked output had the link replaced instead of written through.
TEST_F(output_files, symlink_is_followed_and_kept) {
    fs::create_directory(path("results"));
    write_file(path("results/real.csv"), "old\n");
    fs::create_symlink("results/real.csv", path("link.csv"));
    const auto r = cosim({"simulate", "dahlquist.fmu", "--stop-time", "1", "--output-file", "link.csv"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(path("link.csv")));
    EXPECT_EQ(read_file(path("results/real.csv")).rfind("time,x\n", 0), 0u);
    EXPECT_TRUE(others({"link.csv", "results", "dahlquist.fmu"}).empty());
}

TEST_F(output_files, replaced_file_keeps_its_mode) {
    write_file(path("out.csv"), "old\n");
    fs::permissions(path("out.csv"), fs::perms(0640));
    const auto r = cosim({"simulate", "dahlquist.fmu", "--stop-time", "1", "--output-file", "out.csv"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(fs::status(path("out.csv")).permissions(), fs::perms(0640));
    EXPECT_EQ(read_file(path("out.csv")).rfind("time,x\n", 0), 0u);
}

TEST_F(output_files, dash_is_standard_output) {
    const auto r = cosim({"simulate", "dahlquist.fmu", "--stop-time", "1", "--output-file", "-"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out.rfind("time,x\n0,1\n", 0), 0u) << r.out;
    EXPECT_TRUE(others({"dahlquist.fmu"}).empty());
}

// The defect: `simulate lag.fmu --output-file lag.fmu` (or the .ssd, or the input CSV) silently
// destroyed the input. Compared by device and inode, so also through a hard link or a symlink.
TEST_F(output_files, output_that_is_an_input_is_refused) {
    const std::string fmu = read_file(path("dahlquist.fmu"));
    fs::create_hard_link(path("dahlquist.fmu"), path("hard.csv"));
    fs::create_symlink("dahlquist.fmu", path("soft.csv"));
    for (const char* out : {"dahlquist.fmu", "hard.csv", "soft.csv"}) {
        const auto r = cosim({"simulate", "dahlquist.fmu", "--output-file", out});
        EXPECT_EQ(r.code, 2) << out << ": " << r.err;
        EXPECT_NE(r.err.find("is the input dahlquist.fmu"), std::string::npos) << r.err;
    }
    EXPECT_TRUE(read_file(path("dahlquist.fmu")) == fmu);
    write_file(path("in.csv"), "time,u\n0,1\n");
    fs::copy_file(fixture("foreign_gain.fmu"), path("gain.fmu"));
    auto r = cosim({"simulate", "gain.fmu", "--input-file", "in.csv", "--output-file", "in.csv"});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(read_file(path("in.csv")), "time,u\n0,1\n");
    fs::copy_file(fixture("feedback.ssd"), path("feedback.ssd"));
    fs::copy_file(fixture("foreign_integrator.fmu"), path("foreign_integrator.fmu"));
    fs::copy_file(fixture("foreign_gain.fmu"), path("foreign_gain.fmu"));
    const std::string ssd = read_file(path("feedback.ssd"));
    r = cosim({"run", "feedback.ssd", "--output-file", "feedback.ssd"});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(read_file(path("feedback.ssd")), ssd);
    r = cosim({"run", "feedback.ssd", "--output-file", "foreign_gain.fmu"}); // a component of the system
    EXPECT_EQ(r.code, 2) << r.err;
}

// The defect: an output in a missing folder failed with `x.csv.tmp-PID: cannot create` after the whole
// initialisation had run. Now the folder is named before any FMU is loaded (no fmi2 call traced).
TEST_F(output_files, missing_output_folder_is_named_before_loading) {
    const auto r = cosim({"simulate", "dahlquist.fmu", "--trace-fmi", "--output-file", "no/such/out.csv"});
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("output not written: no/such: no such folder"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("fmi2Instantiate"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::is_empty(dir_.path() / "tmp")); // nothing extracted either
}

} // namespace
} // namespace flm::hardening
