#include "flm/master/safe_output.hpp"

#include <cerrno>
#include <climits>
#include <cstring>
#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include "flm/master/errors.hpp"
#include "flm/master/interruption.hpp"

namespace flm::master {

namespace fs = std::filesystem;

namespace {

constexpr int max_link_hops = 40; // as the kernel's own limit on a path

[[noreturn]] void not_written(const fs::path& folder, const std::string& why) {
    throw error(errc::io_error, "output not written: " + folder.string() + ": " + why);
}

std::string errno_text(int e) {
    return std::strerror(e);
}

fs::path folder_of(const fs::path& file) {
    const fs::path parent = file.parent_path();
    return parent.empty() ? fs::path(".") : parent;
}

/// `/dev/stdout`, `/dev/stderr`, `/dev/fd/N`, `/proc/self/fd/N`: the descriptor N, else -1.
int descriptor_path(const fs::path& path) {
    const std::string p = path.lexically_normal().string();
    if (p == "/dev/stdout")
        return STDOUT_FILENO;
    if (p == "/dev/stderr")
        return STDERR_FILENO;
    for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/"}) {
        if (p.rfind(prefix, 0) != 0 || p.size() == prefix.size() || p.size() > prefix.size() + 9)
            continue;
        int fd = 0;
        for (std::size_t k = prefix.size(); k < p.size(); ++k) {
            if (p[k] < '0' || p[k] > '9')
                return -1;
            fd = fd * 10 + (p[k] - '0');
        }
        return fd;
    }
    return -1;
}

/// Follows symlinks of the last component (also a dangling one). Throws error(usage) for a loop.
fs::path follow_links(const fs::path& path) {
    fs::path p = path;
    for (int hop = 0; hop <= max_link_hops; ++hop) {
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode))
            return p;
        std::error_code ec;
        const fs::path to = fs::read_symlink(p, ec);
        if (ec)
            throw error(errc::usage, path.string() + ": cannot follow the symbolic link: " + ec.message());
        p = to.is_absolute() ? to : folder_of(p) / to;
    }
    throw error(errc::usage, path.string() + ": too many levels of symbolic links");
}

std::string random_suffix() {
    static constexpr char alphabet[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    unsigned char bytes[12];
    std::size_t got = 0;
    while (got < sizeof bytes) {
        const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            throw error(errc::io_error, std::string("getrandom: ") + errno_text(errno));
        got += static_cast<std::size_t>(n);
    }
    std::string s;
    for (unsigned char b : bytes)
        s += alphabet[b % (sizeof alphabet - 1)];
    return s;
}

bool same_file(const struct stat& a, const struct stat& b) {
    return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

void write_all(int fd, std::string_view bytes, const fs::path& folder, const std::string& what) {
    const char* p = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            not_written(folder, errno_text(errno) + " (writing " + what + ")");
        }
        if (n == 0)
            not_written(folder, "nothing written (writing " + what + ")");
        p += n;
        left -= static_cast<std::size_t>(n);
    }
}

} // namespace

// ---------------------------------------------------------------------------------------------------
// output_target

output_target::output_target(fs::path path) : requested_(std::move(path)) {
    if (requested_.empty())
        throw error(errc::usage, "the output path is empty");
    if (requested_ == "-") {
        stream_fd_ = STDOUT_FILENO;
        return;
    }
    if (const int fd = descriptor_path(requested_); fd >= 0) {
        if (::fcntl(fd, F_GETFD) < 0)
            throw error(errc::usage,
                        requested_.string() + ": descriptor " + std::to_string(fd) + " is not open");
        stream_fd_ = fd;
        return;
    }
    const fs::path target = follow_links(requested_);
    struct stat st {};
    if (::stat(target.c_str(), &st) == 0) {
        if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
            stream_path_ = target;
            return;
        }
        if (S_ISDIR(st.st_mode))
            throw error(errc::usage, requested_.string() + ": is a folder, not a file");
        if (S_ISBLK(st.st_mode))
            throw error(errc::usage, requested_.string() + ": is a block device; refusing to write onto it");
        if (S_ISSOCK(st.st_mode))
            throw error(errc::usage, requested_.string() + ": is a socket");
        if (!S_ISREG(st.st_mode))
            throw error(errc::usage, requested_.string() + ": is not a regular file, device or FIFO");
    } else if (errno != ENOENT) {
        const int e = errno;
        if (e == ENOTDIR)
            not_written(folder_of(target), "not a folder");
        not_written(folder_of(target), errno_text(e));
    }
    file_ = target;
    const fs::path folder = folder_of(file_);
    struct stat fst {};
    if (::stat(folder.c_str(), &fst) != 0)
        not_written(folder, errno == ENOENT ? "no such folder" : errno_text(errno));
    if (!S_ISDIR(fst.st_mode))
        not_written(folder, "not a folder");
    if (::access(folder.c_str(), W_OK | X_OK) != 0)
        not_written(folder, "folder not writable (" + errno_text(errno) + ")");
}

fs::path output_target::partial_file() const {
    return file_.empty() ? fs::path() : partial_path(file_);
}

std::string output_target::display() const {
    return requested_ == "-" ? std::string("standard output") : requested_.string();
}

void output_target::refuse_inputs(std::span<const fs::path> inputs) const {
    std::vector<std::pair<struct stat, std::string>> outs;
    struct stat st {};
    if (stream_fd_ >= 0 ? ::fstat(stream_fd_, &st) == 0 : ::stat(requested_.c_str(), &st) == 0)
        outs.emplace_back(st, display());
    if (!file_.empty() && ::stat(partial_file().c_str(), &st) == 0)
        outs.emplace_back(st, partial_file().string());
    for (const auto& in : inputs) {
        struct stat ist {};
        if (in.empty() || ::stat(in.c_str(), &ist) != 0)
            continue;
        for (const auto& [ost, name] : outs)
            if (same_file(ost, ist))
                throw error(errc::usage, "the output " + name + " is the input " + in.string() +
                                             " (the same file); refusing to overwrite an input");
    }
}

// ---------------------------------------------------------------------------------------------------
// output_file

output_file::output_file(const output_target& target) : target_(target) {
    if (target_.stream_fd_ >= 0) {
        fd_ = target_.stream_fd_;
        folder_ = target_.display();
        return;
    }
    if (!target_.stream_path_.empty()) {
        folder_ = target_.stream_path_;
        fd_ = ::open(target_.stream_path_.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
        if (fd_ < 0)
            not_written(folder_, "cannot open for writing: " + errno_text(errno));
        owns_fd_ = true;
        return;
    }
    folder_ = folder_of(target_.file_);
    name_ = target_.file_.filename().string();
    dir_fd_ = ::open(folder_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir_fd_ < 0)
        not_written(folder_, errno_text(errno));
    // `<name>.tmp-XXXXXXXXXXXX`, the name shortened if the whole would exceed NAME_MAX.
    std::string base = name_;
    constexpr std::size_t suffix_size = 5 + 12;
    if (base.size() + suffix_size > NAME_MAX)
        base.resize(NAME_MAX - suffix_size);
    try {
        int last_errno = EEXIST;
        for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
            const std::string candidate = base + ".tmp-" + random_suffix();
            interruption::create_temporary([&]() -> fs::path {
                fd_ = ::openat(dir_fd_, candidate.c_str(),
                               O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
                last_errno = errno;
                if (fd_ < 0)
                    return {};
                temp_name_ = candidate;
                temp_ = folder_ / candidate;
                return temp_;
            });
            if (fd_ < 0 && last_errno != EEXIST)
                break;
        }
        if (fd_ < 0)
            not_written(folder_, "cannot create a temporary file: " + errno_text(last_errno));
        owns_fd_ = true;
    } catch (...) {
        ::close(dir_fd_);
        dir_fd_ = -1;
        throw;
    }
}

output_file::output_file(output_file&& other) noexcept
    : target_(std::move(other.target_)), dir_fd_(other.dir_fd_), fd_(other.fd_), owns_fd_(other.owns_fd_),
      name_(std::move(other.name_)), temp_name_(std::move(other.temp_name_)), temp_(std::move(other.temp_)),
      folder_(std::move(other.folder_)) {
    other.dir_fd_ = -1;
    other.fd_ = -1;
    other.owns_fd_ = false;
    other.temp_.clear();
    other.temp_name_.clear();
}

output_file::~output_file() {
    abandon();
}

void output_file::write(std::string_view bytes) {
    if (fd_ < 0)
        throw error(errc::io_error, "output not written: " + target_.display() + ": already closed");
    write_all(fd_, bytes, folder_, temp_.empty() ? target_.display() : temp_.string());
}

void output_file::finish_regular(const std::string& final_name) {
    if (::fsync(fd_) != 0)
        not_written(folder_, errno_text(errno) + " (writing " + temp_.string() + ")");
    struct stat old {};
    if (::fstatat(dir_fd_, final_name.c_str(), &old, AT_SYMLINK_NOFOLLOW) == 0) {
        if (!S_ISREG(old.st_mode))
            not_written(folder_, final_name + " is no longer a regular file; not replaced");
        // Owner first: fchown clears set-user-ID bits, which a result file does not carry anyway.
        (void)::fchown(fd_, old.st_uid, old.st_gid); // fails without privilege: keep ours
        if (::fchmod(fd_, old.st_mode & 0777) != 0)
            not_written(folder_, errno_text(errno) + " (giving " + temp_.string() + " the old file's mode)");
    }
    if (::renameat(dir_fd_, temp_name_.c_str(), dir_fd_, final_name.c_str()) != 0)
        not_written(folder_,
                    "cannot rename " + temp_.string() + " to " + final_name + ": " + errno_text(errno));
    const fs::path done = temp_;
    temp_.clear();
    temp_name_.clear();
    interruption::forget_temporary(done);
}

void output_file::commit() {
    if (fd_ < 0)
        throw error(errc::io_error, "output not written: " + target_.display() + ": already closed");
    if (temp_.empty()) { // a stream: everything is written already
        abandon();
        return;
    }
    try {
        finish_regular(name_);
    } catch (...) {
        abandon();
        throw;
    }
    abandon(); // closes the descriptors; the temporary is the target now
}

std::optional<fs::path> output_file::commit_partial(std::string_view reason) noexcept {
    if (fd_ < 0)
        return std::nullopt;
    try {
        write(incomplete_line(reason));
    } catch (...) {
        // Keep what is there: the rows are still better than nothing.
    }
    std::optional<fs::path> kept;
    try {
        if (temp_.empty()) {
            kept = target_.display();
        } else {
            const std::string partial = target_.partial_file().filename().string();
            finish_regular(partial);
            kept = target_.partial_file();
        }
    } catch (...) {
        kept.reset();
    }
    abandon();
    return kept;
}

void output_file::abandon() noexcept {
    if (!temp_.empty() && dir_fd_ >= 0) {
        ::unlinkat(dir_fd_, temp_name_.c_str(), 0);
        interruption::forget_temporary(temp_);
        temp_.clear();
        temp_name_.clear();
    }
    if (fd_ >= 0 && owns_fd_)
        ::close(fd_);
    fd_ = -1;
    owns_fd_ = false;
    if (dir_fd_ >= 0)
        ::close(dir_fd_);
    dir_fd_ = -1;
}

// ---------------------------------------------------------------------------------------------------

void write_output(const fs::path& path, std::string_view text) {
    output_file out{output_target(path)};
    out.write(text);
    out.commit();
}

std::string incomplete_line(std::string_view reason) {
    std::string line = "# INCOMPLETE: ";
    line.append(reason);
    for (std::size_t k = 14; k < line.size(); ++k)
        if (line[k] == '\n' || line[k] == '\r')
            line[k] = ' ';
    line += '\n';
    return line;
}

fs::path partial_path(const fs::path& output) {
    fs::path p = output;
    p += ".partial.csv";
    return p;
}

} // namespace flm::master
