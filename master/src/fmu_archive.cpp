#include "flm/master/fmu_archive.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <memory>
#include <set>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include <zip.h>

#include "flm/master/errors.hpp"
#include "flm/master/interruption.hpp"

namespace flm::master {

namespace fs = std::filesystem;

temp_dir::temp_dir(const std::string& prefix) {
    const char* env = std::getenv("TMPDIR");
    const std::string base = env != nullptr && *env != '\0' ? env : "/tmp";
    std::string templ = base + "/" + prefix + "XXXXXX";
    std::vector<char> buf(templ.begin(), templ.end());
    buf.push_back('\0');
    // Registered while it is made, so that an immediate exit on a signal removes it (interruption.hpp).
    path_ = interruption::create_temporary([&] {
        if (::mkdtemp(buf.data()) == nullptr) {
            std::string msg = "temporary files not written: "; // appended: GCC 12 -Wrestrict on "..." + s
            msg.append(base).append(" (TMPDIR): cannot create a folder: ").append(std::strerror(errno));
            throw error(errc::io_error, msg);
        }
        return fs::path(buf.data());
    });
}

temp_dir::temp_dir(temp_dir&& other) noexcept : path_(std::move(other.path_)) {
    other.path_.clear();
}

temp_dir& temp_dir::operator=(temp_dir&& other) noexcept {
    if (this != &other) {
        std::error_code ec;
        if (!path_.empty()) {
            fs::remove_all(path_, ec);
            interruption::forget_temporary(path_);
        }
        path_ = std::move(other.path_);
        other.path_.clear();
    }
    return *this;
}

temp_dir::~temp_dir() {
    if (!path_.empty()) {
        std::error_code ec; // never throw from a destructor
        fs::remove_all(path_, ec);
        interruption::forget_temporary(path_); // after the removal: an exit meanwhile removes it too
    }
}

namespace {

struct zip_closer {
    void operator()(zip_t* z) const noexcept { zip_discard(z); }
};
struct zip_file_closer {
    void operator()(zip_file_t* f) const noexcept { zip_fclose(f); }
};
struct fd_closer {
    int fd;
    ~fd_closer() {
        if (fd >= 0)
            ::close(fd);
    }
};

[[noreturn]] void refuse(const fs::path& zip, const std::string& entry, const std::string& why) {
    std::string msg = zip.string() + ": ";
    if (!entry.empty())
        msg += "entry '" + entry + "': ";
    throw error(errc::bad_archive, msg + why);
}

// Writing into our own private folder fails for reasons of the machine (a full disk or TMPDIR, a
// quota, an I/O error), never of the archive, whose names were checked before: exit 1, naming the
// folder, not exit 3 blaming an entry.
[[noreturn]] void cannot_extract(const fs::path& zip, const fs::path& folder, const std::string& entry,
                                 int e) {
    std::string msg = "temporary files not written: ";
    msg.append(folder.string()).append(" (TMPDIR): ").append(std::strerror(e));
    msg.append(" (extracting '").append(entry).append("' of ").append(zip.string()).append(")");
    throw error(errc::io_error, msg);
}

// Splits a zip entry name into safe components, or refuses it.
std::vector<std::string> checked_components(const fs::path& zip, const std::string& name) {
    if (name.empty())
        refuse(zip, name, "empty entry name");
    if (name.find('\0') != std::string::npos)
        refuse(zip, name, "NUL byte in entry name");
    if (name.front() == '/')
        refuse(zip, name, "absolute path");
    if (name.find('\\') != std::string::npos)
        refuse(zip, name, "backslash in entry name");
    if (name.size() >= 2 && name[1] == ':')
        refuse(zip, name, "drive-letter path");
    std::vector<std::string> parts;
    std::size_t pos = 0;
    while (pos <= name.size()) {
        std::size_t next = name.find('/', pos);
        if (next == std::string::npos)
            next = name.size();
        std::string part = name.substr(pos, next - pos);
        if (part == "..")
            refuse(zip, name, "path traversal ('..')");
        if (part == ".")
            refuse(zip, name, "'.' path component");
        if (part.empty() && next != name.size())
            refuse(zip, name, "empty path component");
        if (!part.empty())
            parts.push_back(std::move(part));
        pos = next + 1;
    }
    return parts;
}

} // namespace

extracted_archive::extracted_archive(const fs::path& zip_path, const std::string& required_entry,
                                     const archive_limits& limits)
    : dir_("flm-cosim-"), source_(zip_path) {
    int zerr = 0;
    std::unique_ptr<zip_t, zip_closer> archive(zip_open(zip_path.c_str(), ZIP_RDONLY, &zerr));
    if (!archive) {
        zip_error_t ze;
        zip_error_init_with_code(&ze, zerr);
        std::string why = zip_error_strerror(&ze);
        zip_error_fini(&ze);
        refuse(zip_path, "", "not a readable zip archive (" + why + ")");
    }
    const zip_int64_t count = zip_get_num_entries(archive.get(), 0);
    if (count < 0)
        refuse(zip_path, "", "cannot count entries");
    if (static_cast<std::uint64_t>(count) > limits.max_entries)
        refuse(zip_path, "",
               std::to_string(count) + " entries exceed the limit of " + std::to_string(limits.max_entries));

    struct planned {
        zip_uint64_t index;
        std::string name;
        std::vector<std::string> parts;
        bool directory;
        zip_uint64_t size;
    };
    std::vector<planned> plan;
    std::set<std::string> seen;
    std::uint64_t total = 0;
    bool found_required = false;

    // Pass 1: check every entry's metadata before writing a single byte.
    for (zip_uint64_t i = 0; i < static_cast<zip_uint64_t>(count); ++i) {
        zip_stat_t st;
        zip_stat_init(&st);
        if (zip_stat_index(archive.get(), i, ZIP_FL_ENC_RAW, &st) != 0 || (st.valid & ZIP_STAT_NAME) == 0)
            refuse(zip_path, std::string("#").append(std::to_string(i)), "unreadable entry header");
        std::string name = st.name;
        const bool directory = !name.empty() && name.back() == '/';
        auto parts = checked_components(zip_path, name);
        if (parts.empty())
            refuse(zip_path, name, "entry without a name");
        std::string canonical;
        for (const auto& p : parts)
            canonical += "/" + p;
        if (!seen.insert(canonical).second)
            refuse(zip_path, name, "duplicate entry");
        if ((st.valid & ZIP_STAT_ENCRYPTION_METHOD) != 0 && st.encryption_method != ZIP_EM_NONE)
            refuse(zip_path, name, "encrypted entry");
        zip_uint8_t opsys = 0;
        zip_uint32_t attributes = 0;
        if (zip_file_get_external_attributes(archive.get(), i, 0, &opsys, &attributes) == 0 &&
            opsys == ZIP_OPSYS_UNIX) {
            const unsigned mode = (attributes >> 16) & 0170000u;
            if (mode == 0120000u)
                refuse(zip_path, name, "symbolic link");
            if (mode != 0 && mode != 0100000u && mode != 0040000u)
                refuse(zip_path, name, "not a regular file or folder");
        }
        if ((st.valid & ZIP_STAT_SIZE) == 0)
            refuse(zip_path, name, "no declared uncompressed size");
        if (st.size > limits.max_entry_size)
            refuse(zip_path, name,
                   "declared size " + std::to_string(st.size) + " bytes exceeds the limit of " +
                       std::to_string(limits.max_entry_size));
        total += st.size;
        if (total > limits.max_total_size)
            refuse(zip_path, name,
                   "total declared size exceeds the limit of " + std::to_string(limits.max_total_size) +
                       " bytes");
        if (!directory && canonical == "/" + required_entry)
            found_required = true;
        plan.push_back({i, std::move(name), std::move(parts), directory, st.size});
    }
    if (!found_required)
        refuse(zip_path, "", "missing " + required_entry);

    // Pass 2: extract. Parents are created as real folders only; O_EXCL|O_NOFOLLOW makes sure
    // nothing is written through a link or over an earlier file.
    for (const auto& e : plan) {
        fs::path target = dir_.path();
        const std::size_t folders = e.directory ? e.parts.size() : e.parts.size() - 1;
        for (std::size_t k = 0; k < folders; ++k) {
            target /= e.parts[k];
            if (::mkdir(target.c_str(), 0700) != 0 && errno != EEXIST)
                cannot_extract(zip_path, dir_.path(), e.name, errno);
            struct stat sb;
            if (::lstat(target.c_str(), &sb) != 0 || !S_ISDIR(sb.st_mode))
                refuse(zip_path, e.name, "a file is in the way of a folder");
        }
        if (e.directory)
            continue;
        target /= e.parts.back();
        std::unique_ptr<zip_file_t, zip_file_closer> in(zip_fopen_index(archive.get(), e.index, 0));
        if (!in)
            refuse(zip_path, e.name, std::string("cannot open entry: ") + zip_strerror(archive.get()));
        fd_closer out{::open(target.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600)};
        if (out.fd < 0 && errno == EEXIST)
            refuse(zip_path, e.name, "a folder or file of the same name is in the way");
        if (out.fd < 0)
            cannot_extract(zip_path, dir_.path(), e.name, errno);
        std::vector<char> buf(1 << 16);
        std::uint64_t written = 0;
        for (;;) {
            const zip_int64_t n = zip_fread(in.get(), buf.data(), buf.size());
            if (n < 0)
                refuse(zip_path, e.name, std::string("corrupt data: ") + zip_file_strerror(in.get()));
            if (n == 0)
                break;
            written += static_cast<std::uint64_t>(n);
            if (written > e.size)
                refuse(zip_path, e.name, "more data than the declared size");
            const char* p = buf.data();
            std::size_t left = static_cast<std::size_t>(n);
            while (left > 0) {
                const ssize_t w = ::write(out.fd, p, left);
                if (w < 0) {
                    if (errno == EINTR)
                        continue;
                    cannot_extract(zip_path, dir_.path(), e.name, errno);
                }
                p += w;
                left -= static_cast<std::size_t>(w);
            }
        }
        if (written != e.size)
            refuse(zip_path, e.name, "less data than the declared size");
    }
}

} // namespace flm::master
