// Reading whole files; the line-by-line result file.
#include "flm/study/files.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "flm/master/errors.hpp"

namespace flm::study {

using master::errc;
using master::error;
namespace fs = std::filesystem;

namespace {

[[noreturn]] void io_failure(const fs::path& file, const char* what) {
    throw error(errc::io_error, "output not written: " + file.string() + ": cannot " + what + " (" +
                                    std::strerror(errno) + ")");
}

} // namespace

fs::path data_file(const fs::path& build_relative, const fs::path& installed_relative) {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec)
        return build_relative;
    const fs::path prefix = exe.parent_path().parent_path(); // .../bin/flm-cosim
    if (fs::exists(prefix / build_relative, ec) || !fs::exists(prefix / installed_relative, ec))
        return prefix / build_relative;
    return prefix / installed_relative;
}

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

line_file::line_file(int fd, fs::path path, options o)
    : fd_(fd), path_(std::move(path)), options_(o), synced_at_(std::chrono::steady_clock::now()) {}

line_file::line_file(master::output_file&& out) : replacing_(std::move(out)) {}

line_file::line_file(line_file&& other) noexcept
    : fd_(other.fd_), path_(std::move(other.path_)), replacing_(std::move(other.replacing_)),
      options_(other.options_), unsynced_(other.unsynced_), synced_at_(other.synced_at_) {
    other.fd_ = -1;
    other.replacing_.reset();
}

line_file line_file::create(const fs::path& file, options o) {
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0)
        io_failure(file, "create it");
    return line_file(fd, file, o);
}

line_file line_file::replace(const fs::path& target) {
    return line_file(master::output_file(master::output_target(target)));
}

line_file::~line_file() {
    if (fd_ >= 0)
        ::close(fd_);
    if (replacing_)
        replacing_->abandon();
}

fs::path line_file::path() const {
    return replacing_ ? replacing_->temporary() : path_;
}

void line_file::write_line(std::string_view line) {
    buffer_.assign(line);
    buffer_ += '\n';
    if (replacing_) {
        replacing_->write(buffer_);
        return;
    }
    std::string_view rest = buffer_;
    while (!rest.empty()) {
        const ssize_t n = ::write(fd_, rest.data(), rest.size());
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            io_failure(path_, "write");
        rest.remove_prefix(static_cast<std::size_t>(n));
    }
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
    if (replacing_) {
        replacing_->commit();
        replacing_.reset();
        return;
    }
    sync();
    if (::close(fd_) != 0) {
        fd_ = -1;
        io_failure(path_, "write");
    }
    fd_ = -1;
}

} // namespace flm::study
