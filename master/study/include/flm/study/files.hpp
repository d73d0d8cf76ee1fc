#pragma once
// The result file a sweep streams (one line per finished run) and reading whole input files. Files written
// in one piece go through master::write_output (safe_output.hpp).

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "flm/master/safe_output.hpp"

namespace flm::study {

/// Data shipped with flm-cosim, relative to its own executable: `<prefix>/<build_relative>` in a build tree
/// (build/bin/flm-cosim: build/examples/paper), else `<prefix>/<installed_relative>` in an installed
/// prefix (<prefix>/bin/flm-cosim: <prefix>/share/flm-fmu/paper). The build tree's path when neither exists.
[[nodiscard]] std::filesystem::path data_file(const std::filesystem::path& build_relative,
                                              const std::filesystem::path& installed_relative);

/// Reads a whole file. Throws master::error(bad_input_file) naming it.
[[nodiscard]] std::string read_file(const std::filesystem::path& file);

/// A text file written one line at a time as results come in. Each line goes out with one write(2), so
/// a process killed at any moment leaves whole lines behind (a cut last line only on a full disk).
///
/// create(): the file itself, which must not exist (O_CREAT | O_EXCL | O_NOFOLLOW: a planted file or
/// symlink is refused, nothing is written through), fsync'd every `sync_lines` lines or `sync_interval`,
/// whichever comes first, and on commit: what a killed process leaves is there under its own name.
/// replace(): a master::output_file (safe_output.hpp) that commit() renames over its target; until then
/// the target is untouched and the temporary is removed if the process is interrupted.
class line_file {
public:
    struct options {
        std::size_t sync_lines = 1000;
        std::chrono::duration<double> sync_interval = std::chrono::seconds(10);
    };

    static line_file create(const std::filesystem::path& file, options o);
    static line_file replace(const std::filesystem::path& target);

    line_file(line_file&& other) noexcept;
    line_file& operator=(line_file&&) = delete;
    line_file(const line_file&) = delete;
    line_file& operator=(const line_file&) = delete;
    ~line_file(); ///< closes; a replace() temporary that was not committed is removed

    /// Appends `line` and a newline. Throws master::error(io_error) naming the file.
    void write_line(std::string_view line);
    /// fsync and close (create), or rename over the target (replace). Throws master::error(io_error).
    void commit();

    /// The file lines go to now (create: the file; replace: the temporary).
    [[nodiscard]] std::filesystem::path path() const;

private:
    line_file(int fd, std::filesystem::path path, options o);
    explicit line_file(master::output_file&& out);
    void sync();
    int fd_ = -1;
    std::filesystem::path path_;
    std::optional<master::output_file> replacing_;
    options options_;
    std::size_t unsynced_ = 0;
    std::chrono::steady_clock::time_point synced_at_;
    std::string buffer_;
};

} // namespace flm::study
