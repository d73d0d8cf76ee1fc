// The one check of every input file the master reads: regular files only, each other kind named.

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/input_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace flm::master;
using namespace flm::master::test;

namespace {

std::string refusal(const fs::path& p) {
    try {
        check_input_file(p, errc::bad_system, "a system file");
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::bad_system);
        return e.what();
    }
    return "accepted";
}

std::string read_refusal(const fs::path& p, std::size_t max = 1000) {
    try {
        (void)read_input_file(p, errc::bad_input_file, "an input CSV file", max);
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::bad_input_file);
        return e.what();
    }
    return "accepted";
}

class input_file : public ::testing::Test {
protected:
    temp_dir dir_{"flm-input-file-test-"};
};

TEST_F(input_file, regular_files_are_read_whole) {
    write_file(dir_.path() / "a.txt", std::string(70000, 'x') + "end");
    EXPECT_EQ(refusal(dir_.path() / "a.txt"), "accepted");
    EXPECT_EQ(read_input_file(dir_.path() / "a.txt", errc::bad_input_file, "a file", 1 << 20).size(), 70003u);
    // Through a symlink too: the target is what counts.
    fs::create_symlink(dir_.path() / "a.txt", dir_.path() / "link.txt");
    EXPECT_EQ(refusal(dir_.path() / "link.txt"), "accepted");
    EXPECT_NE(read_refusal(dir_.path() / "a.txt", 100).find("70003 bytes is too large for an input CSV file"),
              std::string::npos);
}

TEST_F(input_file, folders_fifos_sockets_and_missing_files_have_their_own_messages) {
    const fs::path folder = dir_.path() / "f";
    fs::create_directory(folder);
    EXPECT_EQ(refusal(folder), folder.string() + ": is a folder, not a system file");
    EXPECT_EQ(read_refusal(folder), folder.string() + ": is a folder, not an input CSV file");

    const fs::path fifo = dir_.path() / "p";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(refusal(fifo),
              fifo.string() + ": is a FIFO (named pipe), not a system file; give a regular file");
    // Opening it for reading must not wait for a writer.
    EXPECT_EQ(read_refusal(fifo),
              fifo.string() + ": is a FIFO (named pipe), not an input CSV file; give a regular file");

    const fs::path sock = dir_.path() / "s";
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    const std::string sock_path = sock.string();
    ASSERT_LT(sock_path.size(), sizeof addr.sun_path);
    std::copy(sock_path.begin(), sock_path.end(), addr.sun_path);
    ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
    EXPECT_EQ(refusal(sock), sock.string() + ": is a socket, not a system file");
    ::close(fd);

    EXPECT_EQ(refusal(dir_.path() / "none"), (dir_.path() / "none").string() + ": no such file");
    EXPECT_EQ(refusal(dir_.path() / "none" / "deeper"),
              (dir_.path() / "none" / "deeper").string() + ": no such file");
    // A display name replaces the path in read_input_file's messages.
    try {
        (void)read_input_file(folder, errc::bad_system, "an XML file", 10, "x.ssp:resources/p.ssv");
        FAIL();
    } catch (const error& e) {
        EXPECT_STREQ(e.what(), "x.ssp:resources/p.ssv: is a folder, not an XML file");
    }
}

} // namespace
