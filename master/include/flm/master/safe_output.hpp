#pragma once
// Safe output files: the one way every file the tools write is written (CSV series, metrics,
// coupling, manifests, reports, figure data, merged tables).
//
// A regular target (a new file, or an existing regular file) is written to a temporary
// `<name>.tmp-<12 random characters>` created with O_CREAT|O_EXCL|O_NOFOLLOW in the target's own
// folder (mode 0666 less the umask), fsync'ed once, given the old file's owner (where permitted)
// and permission bits when it replaces one, and renamed over the target. Until that rename the
// target is untouched; on failure the temporary is removed (or, under the partial rule, renamed to
// `<name>.partial.csv` with a last line `# INCOMPLETE: <reason>`).
//
// A target that is not a regular file is written through and never renamed over: `-` and
// `/dev/stdout` (standard output), `/dev/stderr`, `/dev/fd/N`, character devices (`/dev/null`,
// `/dev/full`) and FIFOs. A failure then appends the `# INCOMPLETE:` line to the stream itself.
// Folders, block devices and sockets are refused.
//
// A symlink is followed (also a dangling one, as a shell's `>` does): the file it names is created
// or replaced in that file's folder, and the link itself stays as it is.
//
// The checks that can be made before any work is done are made when an output_target is built:
// the folder exists, is a folder and is writable; the target is not a folder, block device or
// socket. Build it before loading any FMU, and call refuse_inputs() with every input file.

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace flm::master {

/// Where an output goes, decided by looking at the path once, before anything is written.
class output_target {
public:
    /// Inspects `path` (`-` is standard output). Throws error(io_error) "output not written: ..." naming
    /// the folder when it does not exist, is not a folder or is not writable; error(usage) when the path
    /// is a folder, a block device, a socket, or a symlink that cannot be followed (a loop).
    explicit output_target(std::filesystem::path path);

    /// The path as given.
    const std::filesystem::path& path() const noexcept { return requested_; }
    /// Written through, never renamed over (standard output, a device, a FIFO).
    bool is_stream() const noexcept { return stream_fd_ >= 0 || !stream_path_.empty(); }
    /// The regular file created or replaced: path() with symlinks followed. Empty for a stream.
    const std::filesystem::path& file() const noexcept { return file_; }
    /// `<file()>.partial.csv`, where the partial rule puts an incomplete result. Empty for a stream.
    std::filesystem::path partial_file() const;
    /// For messages: the path as given, or "standard output".
    std::string display() const;

    /// Throws error(usage) when this output, or its partial file, is the same file (same device and
    /// inode, so also through links) as one of `inputs`. Inputs that do not exist are skipped.
    void refuse_inputs(std::span<const std::filesystem::path> inputs) const;

private:
    friend class output_file;
    std::filesystem::path requested_;
    std::filesystem::path file_;        ///< regular target
    std::filesystem::path stream_path_; ///< device or FIFO, opened for writing
    int stream_fd_ = -1;                ///< standard output/error or /dev/fd/N, written as it is
};

/// One output being written; see the top of this file. Move-only. Not thread-safe.
class output_file {
public:
    /// Regular target: creates the temporary (registered with the interruption facility, so that an
    /// immediate exit removes it). Stream: opens the device or FIFO (a FIFO waits for its reader).
    /// Throws error(io_error) "output not written: <folder>: <reason>".
    explicit output_file(const output_target& target);
    ~output_file();
    output_file(output_file&& other) noexcept;
    output_file& operator=(output_file&&) = delete;
    output_file(const output_file&) = delete;
    output_file& operator=(const output_file&) = delete;

    /// Appends `bytes` (write(2) until done). Throws error(io_error) naming the folder and the reason
    /// (a full disk: "No space left on device").
    void write(std::string_view bytes);
    /// Regular target: fsync, the old file's owner and mode, rename over the target. Stream: nothing
    /// more to do. Throws error(io_error); the temporary is then removed and the target untouched.
    void commit();
    /// The partial rule: appends incomplete_line(reason); a regular target's temporary is fsync'ed and
    /// renamed to target().partial_file() (unless that name is taken by something other than a regular
    /// file: then it is removed). Never throws. Returns the file that holds the partial result: the
    /// partial file, the stream's path, or nullopt when nothing could be kept.
    std::optional<std::filesystem::path> commit_partial(std::string_view reason) noexcept;
    /// Removes the temporary (regular target) or closes the stream. Idempotent, never throws.
    void abandon() noexcept;

    const output_target& target() const noexcept { return target_; }
    /// The temporary being written (regular target, before commit), else empty.
    const std::filesystem::path& temporary() const noexcept { return temp_; }

private:
    void finish_regular(const std::string& final_name);
    output_target target_;
    int dir_fd_ = -1;
    int fd_ = -1;
    bool owns_fd_ = false;
    std::string name_;      ///< the target's name in its folder
    std::string temp_name_; ///< the temporary's name in the same folder
    std::filesystem::path temp_;
    std::filesystem::path folder_;
};

/// Writes `text` as the whole content of `path` through output_file (for files written in one
/// piece: metrics, coupling, manifests, reports, merged tables). Throws error(io_error) or error(usage)
/// as output_target and output_file do.
void write_output(const std::filesystem::path& path, std::string_view text);

/// `# INCOMPLETE: <reason>` and a newline; line breaks inside `reason` become blanks.
std::string incomplete_line(std::string_view reason);

/// `<output>.partial.csv`: where the partial rule puts the rows of a run that did not complete.
std::filesystem::path partial_path(const std::filesystem::path& output);

} // namespace flm::master
