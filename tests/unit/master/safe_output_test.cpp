// The safe-output facility on regular files, symlinks, FIFOs and standard output in a scratch
// folder. Device nodes (/dev/null, /dev/full) are tested in a private mount namespace by
// tests/hardening/output_files_test.cpp, never on the real /dev.

#include <cerrno>
#include <fcntl.h>
#include <regex>
#include <set>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/safe_output.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

std::set<std::string> names_in(const fs::path& dir) {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(dir))
        out.insert(e.path().filename().string());
    return out;
}

mode_t mode_of(const fs::path& p) {
    struct stat st {};
    EXPECT_EQ(::lstat(p.c_str(), &st), 0) << p;
    return st.st_mode;
}

/// Sets the umask for one scope.
struct umask_scope {
    explicit umask_scope(mode_t m) : old(::umask(m)) {}
    ~umask_scope() { ::umask(old); }
    mode_t old;
};

template <class F> errc code_of(F&& f) {
    try {
        f();
    } catch (const error& e) {
        return e.code();
    }
    ADD_FAILURE() << "no error thrown";
    return errc::usage;
}

template <class F> std::string message_of(F&& f) {
    try {
        f();
    } catch (const error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no error thrown";
    return {};
}

class safe_output : public ::testing::Test {
protected:
    temp_dir dir_{"flm-safe-output-test-"};
    fs::path path(const std::string& name) const { return dir_.path() / name; }
};

TEST_F(safe_output, new_file_appears_only_on_commit_with_the_umask_mode) {
    const umask_scope mask(027);
    {
        output_file out{output_target(path("out.csv"))};
        out.write("a,b\n");
        out.write("1,2\n");
        EXPECT_FALSE(fs::exists(path("out.csv")));
        // The temporary: in the target's folder, `<name>.tmp-` and 12 random characters.
        ASSERT_FALSE(out.temporary().empty());
        EXPECT_EQ(out.temporary().parent_path(), dir_.path());
        EXPECT_TRUE(std::regex_match(out.temporary().filename().string(),
                                     std::regex(R"(out\.csv\.tmp-[A-Za-z0-9]{12})")))
            << out.temporary();
        out.commit();
    }
    EXPECT_EQ(read_file(path("out.csv")), "a,b\n1,2\n");
    EXPECT_EQ(mode_of(path("out.csv")) & 07777, 0640u);
    EXPECT_EQ(names_in(dir_.path()), std::set<std::string>{"out.csv"});
}

TEST_F(safe_output, temporary_names_are_unpredictable) {
    const output_target t(path("out.csv"));
    output_file a(t), b(t);
    EXPECT_NE(a.temporary(), b.temporary());
    // Not derived from the process id, which the old `<file>.tmp-<pid>` was.
    EXPECT_EQ(a.temporary().string().find(std::to_string(::getpid())), std::string::npos);
}

TEST_F(safe_output, replacing_keeps_old_file_until_commit_and_its_mode_and_owner) {
    write_file(path("out.csv"), "old\n");
    ASSERT_EQ(::chmod(path("out.csv").c_str(), 0604), 0);
    const bool root = ::geteuid() == 0;
    if (root) {
        ASSERT_EQ(::chown(path("out.csv").c_str(), 1234, 5678), 0);
    }
    {
        output_file out{output_target(path("out.csv"))};
        out.write("new\n");
        EXPECT_EQ(read_file(path("out.csv")), "old\n");
        out.commit();
    }
    EXPECT_EQ(read_file(path("out.csv")), "new\n");
    EXPECT_EQ(mode_of(path("out.csv")) & 07777, 0604u);
    if (root) {
        struct stat st {};
        ASSERT_EQ(::stat(path("out.csv").c_str(), &st), 0);
        EXPECT_EQ(st.st_uid, 1234u);
        EXPECT_EQ(st.st_gid, 5678u);
    }
    EXPECT_EQ(names_in(dir_.path()), std::set<std::string>{"out.csv"});
}

TEST_F(safe_output, abandoned_output_leaves_old_file_and_no_temporary) {
    write_file(path("out.csv"), "old\n");
    {
        output_file out{output_target(path("out.csv"))};
        out.write("half a ro");
    }
    EXPECT_EQ(read_file(path("out.csv")), "old\n");
    EXPECT_EQ(names_in(dir_.path()), std::set<std::string>{"out.csv"});
}

// The old writers used `<file>.tmp-<pid>` (csv_writer, sweep) and `<file>.tmp` (paper): a link
// planted there either blocked the output or had its target overwritten.
TEST_F(safe_output, planted_links_at_the_old_temporary_names_are_neither_followed_nor_an_obstacle) {
    write_file(path("victim.txt"), "precious\n");
    for (const std::string& suffix : std::vector<std::string>{".tmp", ".tmp-" + std::to_string(::getpid())})
        fs::create_symlink(path("victim.txt"), path("out.csv" + suffix));
    write_output(path("out.csv"), "result\n");
    EXPECT_EQ(read_file(path("out.csv")), "result\n");
    EXPECT_EQ(read_file(path("victim.txt")), "precious\n");
    EXPECT_TRUE(fs::is_symlink(path("out.csv.tmp")));
}

TEST_F(safe_output, symlink_is_followed_and_stays_a_link) {
    fs::create_directory(path("real"));
    write_file(path("real/out.csv"), "old\n");
    fs::create_symlink("real/out.csv", path("link.csv"));
    const output_target t(path("link.csv"));
    EXPECT_FALSE(t.is_stream());
    EXPECT_EQ(t.file(), dir_.path() / "real/out.csv");
    EXPECT_EQ(t.partial_file(), dir_.path() / "real/out.csv.partial.csv");
    {
        output_file out(t);
        EXPECT_EQ(out.temporary().parent_path(), dir_.path() / "real");
        out.write("new\n");
        out.commit();
    }
    EXPECT_TRUE(fs::is_symlink(path("link.csv")));
    EXPECT_EQ(read_file(path("real/out.csv")), "new\n");
    // A dangling link: its target is created, as a shell's `>` does.
    fs::create_symlink("real/fresh.csv", path("dangling.csv"));
    write_output(path("dangling.csv"), "x\n");
    EXPECT_TRUE(fs::is_symlink(path("dangling.csv")));
    EXPECT_EQ(read_file(path("real/fresh.csv")), "x\n");
    // A loop is refused.
    fs::create_symlink("loop_b", path("loop_a"));
    fs::create_symlink("loop_a", path("loop_b"));
    EXPECT_EQ(code_of([&] { output_target{path("loop_a")}; }), errc::usage);
}

TEST_F(safe_output, fifo_is_written_through_and_stays_a_fifo) {
    ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
    std::string received;
    std::thread reader([&] {
        const int fd = ::open(path("pipe").c_str(), O_RDONLY);
        char buf[256];
        for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;)
            received.append(buf, static_cast<std::size_t>(n));
        ::close(fd);
    });
    {
        const output_target t(path("pipe"));
        EXPECT_TRUE(t.is_stream());
        EXPECT_TRUE(t.partial_file().empty());
        output_file out(t);
        EXPECT_TRUE(out.temporary().empty());
        out.write("time,x\n0,1\n");
        EXPECT_EQ(out.commit_partial("plant fmi2DoStep at t=0: broke"),
                  std::optional<fs::path>(path("pipe")));
    }
    reader.join();
    EXPECT_EQ(received, "time,x\n0,1\n# INCOMPLETE: plant fmi2DoStep at t=0: broke\n");
    EXPECT_TRUE(S_ISFIFO(mode_of(path("pipe"))));
    EXPECT_EQ(names_in(dir_.path()), std::set<std::string>{"pipe"});
}

TEST_F(safe_output, dash_and_dev_stdout_write_to_standard_output) {
    int pipe_fds[2];
    ASSERT_EQ(::pipe(pipe_fds), 0);
    const int saved = ::dup(STDOUT_FILENO);
    ASSERT_GE(saved, 0);
    ASSERT_EQ(::dup2(pipe_fds[1], STDOUT_FILENO), STDOUT_FILENO);
    {
        output_target dash("-");
        EXPECT_TRUE(dash.is_stream());
        EXPECT_EQ(dash.display(), "standard output");
        write_output("-", "one\n");
        write_output("/dev/stdout", "two\n");
        write_output("/proc/self/fd/1", "three\n");
    }
    ::dup2(saved, STDOUT_FILENO);
    ::close(saved);
    ::close(pipe_fds[1]);
    std::string got;
    char buf[64];
    for (ssize_t n; (n = ::read(pipe_fds[0], buf, sizeof buf)) > 0;)
        got.append(buf, static_cast<std::size_t>(n));
    ::close(pipe_fds[0]);
    EXPECT_EQ(got, "one\ntwo\nthree\n");
}

TEST_F(safe_output, folder_problems_are_named_before_anything_is_written) {
    auto msg = message_of([&] { output_target{path("missing/out.csv")}; });
    EXPECT_NE(msg.find("output not written: " + path("missing").string() + ": no such folder"),
              std::string::npos)
        << msg;
    EXPECT_EQ(code_of([&] { output_target{path("missing/out.csv")}; }), errc::io_error);
    write_file(path("plain"), "x");
    msg = message_of([&] { output_target{path("plain/out.csv")}; });
    EXPECT_NE(msg.find("not a folder"), std::string::npos) << msg;
    fs::create_directory(path("folder"));
    EXPECT_EQ(code_of([&] { output_target{path("folder")}; }), errc::usage);
    EXPECT_EQ(code_of([&] { output_target{""}; }), errc::usage);
}

TEST_F(safe_output, output_that_is_an_input_is_a_usage_error) {
    write_file(path("model.fmu"), "zip");
    fs::create_hard_link(path("model.fmu"), path("hard.csv"));
    fs::create_symlink("model.fmu", path("soft.csv"));
    const std::vector<fs::path> inputs = {path("nonexistent.csv"), path("model.fmu")};
    for (const char* name : {"model.fmu", "hard.csv", "soft.csv"}) {
        const output_target t(path(name));
        const auto msg = message_of([&] { t.refuse_inputs(inputs); });
        EXPECT_NE(msg.find("is the input " + path("model.fmu").string()), std::string::npos)
            << name << ": " << msg;
        EXPECT_EQ(code_of([&] { t.refuse_inputs(inputs); }), errc::usage) << name;
    }
    // An input where the partial file would go is refused too.
    write_file(path("x.csv.partial.csv"), "data");
    EXPECT_EQ(
        code_of([&] { output_target(path("x.csv")).refuse_inputs(std::vector{path("x.csv.partial.csv")}); }),
        errc::usage);
    output_target(path("fresh.csv")).refuse_inputs(inputs); // no error
    EXPECT_EQ(read_file(path("model.fmu")), "zip");
}

TEST_F(safe_output, partial_rule_renames_to_partial_file_and_leaves_target_untouched) {
    write_file(path("out.csv"), "old\n");
    std::optional<fs::path> kept;
    {
        output_file out{output_target(path("out.csv"))};
        out.write("time,x\n0,1\n");
        kept = out.commit_partial("interrupted by SIGTERM at t=0.35\nsecond line");
    }
    ASSERT_TRUE(kept);
    EXPECT_EQ(*kept, path("out.csv.partial.csv"));
    EXPECT_EQ(read_file(path("out.csv")), "old\n");
    EXPECT_EQ(read_file(path("out.csv.partial.csv")),
              "time,x\n0,1\n# INCOMPLETE: interrupted by SIGTERM at t=0.35 second line\n");
    EXPECT_EQ(names_in(dir_.path()), (std::set<std::string>{"out.csv", "out.csv.partial.csv"}));
    // A partial name taken by a link is not renamed over: nothing is kept, nothing is damaged.
    write_file(path("victim"), "v");
    fs::create_symlink("victim", path("y.csv.partial.csv"));
    {
        output_file out{output_target(path("y.csv"))};
        out.write("rows\n");
        EXPECT_FALSE(out.commit_partial("broke"));
    }
    EXPECT_TRUE(fs::is_symlink(path("y.csv.partial.csv")));
    EXPECT_EQ(read_file(path("victim")), "v");
    EXPECT_FALSE(fs::exists(path("y.csv")));
}

TEST(safe_output_text, incomplete_line_and_partial_path) {
    EXPECT_EQ(incomplete_line("a\r\nb"), "# INCOMPLETE: a  b\n");
    EXPECT_EQ(partial_path("dir/out.csv"), fs::path("dir/out.csv.partial.csv"));
}

TEST_F(safe_output, long_names_get_a_shortened_temporary) {
    const std::string name(250, 'n');
    write_output(path(name), "x");
    EXPECT_EQ(read_file(path(name)), "x");
}

} // namespace
