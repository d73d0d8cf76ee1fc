// Atomic whole-file writes and line-by-line result files.
#include "flm/study/files.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include "flm/master/errors.hpp"

namespace flm::study {

using master::errc;
using master::error;
namespace fs = std::filesystem;

namespace {

[[noreturn]] void io_failure(const fs::path& file, const char* what) {
    throw error(errc::io_error, file.string() + ": cannot " + what + " (" + std::strerror(errno) + ")");
}

// The process's umask from /proc/self/status (umask(2) would have to change it to read it, which races with
// other threads creating files); 022 where the kernel does not say.
mode_t current_umask() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("Umask:", 0) == 0) {
            try {
                return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8) & 0777);
            } catch (const std::exception&) {
                break;
            }
        }
    return 022;
}

// A new temporary `<dir>/.<name>.tmp-XXXXXX` with the mode of a new file (0666 less the umask).
int create_temporary(const fs::path& target, fs::path& temp) {
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::string leaf(1, '.'); // built by appending: GCC 12 warns falsely on "literal" + std::string&& at -O3
    leaf += target.filename().string();
    leaf += ".tmp-XXXXXX";
    std::string name = (dir / leaf).string();
    const int fd = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd < 0)
        io_failure(target, "create a temporary file beside it");
    temp = name;
    ::fchmod(fd, static_cast<mode_t>(0666 & ~current_umask()));
    return fd;
}

void write_all(int fd, std::string_view text, const fs::path& file) {
    while (!text.empty()) {
        const ssize_t n = ::write(fd, text.data(), text.size());
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            io_failure(file, "write");
        text.remove_prefix(static_cast<std::size_t>(n));
    }
}

} // namespace

std::string read_file(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw error(errc::bad_input_file, file.string() + ": cannot read");
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad())
        throw error(errc::bad_input_file, file.string() + ": cannot read");
    return s.str();
}

void write_file(const fs::path& file, std::string_view text) {
    fs::path temp;
    const int fd = create_temporary(file, temp);
    try {
        write_all(fd, text, file);
        if (::fsync(fd) != 0)
            io_failure(file, "write");
    } catch (...) {
        ::close(fd);
        ::unlink(temp.c_str());
        throw;
    }
    ::close(fd);
    if (::rename(temp.c_str(), file.c_str()) != 0) {
        const int saved = errno;
        ::unlink(temp.c_str());
        errno = saved;
        io_failure(file, "write");
    }
}

line_file::line_file(int fd, fs::path path, fs::path target, options o)
    : fd_(fd), path_(std::move(path)), target_(std::move(target)), options_(o),
      synced_at_(std::chrono::steady_clock::now()) {}

line_file::line_file(line_file&& other) noexcept
    : fd_(other.fd_), path_(std::move(other.path_)), target_(std::move(other.target_)),
      options_(other.options_), lines_(other.lines_), unsynced_(other.unsynced_),
      synced_at_(other.synced_at_) {
    other.fd_ = -1;
}

line_file line_file::create(const fs::path& file, options o) {
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0)
        io_failure(file, "create");
    return line_file(fd, file, {}, o);
}

line_file line_file::create_beside(const fs::path& target, options o) {
    fs::path temp;
    const int fd = create_temporary(target, temp);
    return line_file(fd, temp, target, o);
}

line_file::~line_file() {
    if (fd_ < 0)
        return;
    ::close(fd_);
    if (!target_.empty())
        ::unlink(path_.c_str());
}

void line_file::write_line(std::string_view line) {
    buffer_.assign(line);
    buffer_ += '\n';
    write_all(fd_, buffer_, path_);
    ++lines_;
    if (++unsynced_ >= options_.sync_lines ||
        std::chrono::steady_clock::now() - synced_at_ >= options_.sync_interval)
        sync();
}

void line_file::sync() {
    if (::fsync(fd_) != 0)
        io_failure(path_, "write");
    unsynced_ = 0;
    synced_at_ = std::chrono::steady_clock::now();
}

void line_file::commit() {
    sync();
    ::close(fd_);
    fd_ = -1;
    if (target_.empty())
        return;
    if (::rename(path_.c_str(), target_.c_str()) != 0) {
        const int saved = errno;
        ::unlink(path_.c_str());
        errno = saved;
        io_failure(target_, "write");
    }
    path_ = target_;
    target_.clear();
}

} // namespace flm::study
