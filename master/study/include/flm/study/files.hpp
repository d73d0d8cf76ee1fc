#pragma once
// The files a study writes: whole files replaced atomically, and the line-by-line result file of a
// sweep. Temporaries are created with O_EXCL under unpredictable names in the target's folder, so a
// planted file or symlink there is never written through, and a failure leaves the old file untouched.

#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>

namespace flm::study {

/// Reads a whole file. Throws master::error(bad_input_file) naming it.
[[nodiscard]] std::string read_file(const std::filesystem::path& file);

/// Writes `text` to a new temporary beside `file` (O_EXCL, unpredictable name), fsyncs it and renames
/// it to `file`. Throws master::error(io_error) naming the file; the temporary is removed.
void write_file(const std::filesystem::path& file, std::string_view text);

/// A text file written one line at a time as results come in: each line goes out with one write(2), so
/// a process killed at any moment leaves whole lines behind (a cut last line only on a full disk); the
/// file is fsync'd every `sync_lines` lines or `sync_interval`, whichever comes first, and on close.
class line_file {
public:
    struct options {
        std::size_t sync_lines = 1000;
        std::chrono::duration<double> sync_interval = std::chrono::seconds(10);
    };

    /// Creates `file`, which must not exist (O_CREAT | O_EXCL | O_NOFOLLOW). Throws master::error(io_error).
    static line_file create(const std::filesystem::path& file, options o);
    /// Creates a new temporary beside `target` (O_EXCL, unpredictable name); commit() renames it to target.
    static line_file create_beside(const std::filesystem::path& target, options o);

    line_file(line_file&& other) noexcept;
    line_file& operator=(line_file&&) = delete;
    line_file(const line_file&) = delete;
    ~line_file(); ///< closes; a temporary that was not committed is removed

    /// Appends `line` and a newline. Throws master::error(io_error).
    void write_line(std::string_view line);
    /// fsync now.
    void sync();
    /// fsync, close, and (for create_beside) rename the temporary to its target. Throws error(io_error).
    void commit();

    [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
    [[nodiscard]] std::size_t lines() const noexcept { return lines_; }

private:
    line_file(int fd, std::filesystem::path path, std::filesystem::path target, options o);
    int fd_ = -1;
    std::filesystem::path path_;   ///< the file written
    std::filesystem::path target_; ///< create_beside: renamed to this on commit
    options options_;
    std::size_t lines_ = 0;
    std::size_t unsynced_ = 0;
    std::chrono::steady_clock::time_point synced_at_;
    std::string buffer_;
};

} // namespace flm::study
