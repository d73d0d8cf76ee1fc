#include "flm/master/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace flm::master {

namespace {

std::string name_of(const std::filesystem::path& file, const std::string& display) {
    return display.empty() ? file.string() : display;
}

/// The problem with a file of mode `mode`, or empty for a regular file.
std::string kind_problem(mode_t mode, std::string_view what) {
    const std::string expected(what);
    if (S_ISREG(mode))
        return {};
    if (S_ISDIR(mode))
        return "is a folder, not " + expected;
    if (S_ISFIFO(mode))
        return "is a FIFO (named pipe), not " + expected + "; give a regular file";
    if (S_ISCHR(mode))
        return "is a character device, not " + expected;
    if (S_ISBLK(mode))
        return "is a block device, not " + expected;
    if (S_ISSOCK(mode))
        return "is a socket, not " + expected;
    return "is not a regular file, not " + expected;
}

[[noreturn]] void fail_errno(const std::string& name, errc code, int err) {
    if (err == ENOENT || err == ENOTDIR)
        throw error(code, name + ": no such file");
    throw error(code, name + ": cannot open: " + std::strerror(err));
}

} // namespace

void check_input_file(const std::filesystem::path& file, errc code, std::string_view what) {
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0)
        fail_errno(file.string(), code, errno);
    if (auto problem = kind_problem(st.st_mode, what); !problem.empty())
        throw error(code, file.string() + ": " + problem);
}

std::string read_input_file(const std::filesystem::path& file, errc code, std::string_view what,
                            std::size_t max_bytes, const std::string& display) {
    const std::string name = name_of(file, display);
    // O_NONBLOCK: opening a FIFO must not wait for a writer; the descriptor is checked below.
    const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0)
        fail_errno(name, code, errno);
    struct closer {
        int fd;
        ~closer() { ::close(fd); }
    } guard{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0)
        throw error(code, name + ": cannot read: " + std::strerror(errno));
    if (auto problem = kind_problem(st.st_mode, what); !problem.empty())
        throw error(code, name + ": " + problem);
    if (static_cast<std::size_t>(st.st_size) > max_bytes)
        throw error(code, name + ": " + std::to_string(st.st_size) + " bytes is too large for " +
                              std::string(what) + " (at most " + std::to_string(max_bytes) + ")");
    std::string text;
    text.reserve(static_cast<std::size_t>(st.st_size));
    char buf[65536];
    for (;;) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            throw error(code, name + ": cannot read: " + std::strerror(errno));
        }
        if (n == 0)
            break;
        if (text.size() + static_cast<std::size_t>(n) > max_bytes)
            throw error(code,
                        name + ": grew beyond " + std::to_string(max_bytes) + " bytes while being read");
        text.append(buf, static_cast<std::size_t>(n));
    }
    return text;
}

} // namespace flm::master
