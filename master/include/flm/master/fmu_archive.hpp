#pragma once
// Archive layer: safe extraction of an untrusted zip (.fmu or .ssp) into a private temporary folder.

#include <cstdint>
#include <filesystem>
#include <string>

namespace flm::master {

/// A directory made by mkdtemp (mode 0700) and removed recursively by the destructor, also when
/// the owner unwinds because of an exception. Move-only.
class temp_dir {
public:
    /// Creates `$TMPDIR/<prefix>XXXXXX`. Throws error(io_error) on failure.
    explicit temp_dir(const std::string& prefix = "flm-cosim-");
    temp_dir(temp_dir&& other) noexcept;
    temp_dir& operator=(temp_dir&& other) noexcept;
    temp_dir(const temp_dir&) = delete;
    temp_dir& operator=(const temp_dir&) = delete;
    ~temp_dir();

    const std::filesystem::path& path() const noexcept { return path_; }

private:
    std::filesystem::path path_;
};

/// Caps checked against the sizes the zip *declares* before anything is written, and again
/// against the bytes actually inflated.
struct archive_limits {
    std::uint64_t max_entries = 10000;
    std::uint64_t max_entry_size = std::uint64_t{1} << 30; ///< 1 GiB per file
    std::uint64_t max_total_size = std::uint64_t{4} << 30; ///< 4 GiB in all
};

/// An extracted archive. Its folder disappears with the object.
class extracted_archive {
public:
    /// Extracts `zip_path`. Refuses (error(bad_archive), the message naming the file and entry):
    /// an unreadable or corrupt zip, absolute paths, `..` or `.` components, backslashes, symlinks
    /// and other non-regular entries, duplicate entries, encrypted entries, declared sizes over the
    /// limits, and the absence of `required_entry` (e.g. "modelDescription.xml").
    extracted_archive(const std::filesystem::path& zip_path, const std::string& required_entry,
                      const archive_limits& limits = {});

    /// Root of the extracted tree.
    const std::filesystem::path& root() const noexcept { return dir_.path(); }
    /// The archive it came from (for messages).
    const std::filesystem::path& source() const noexcept { return source_; }

private:
    temp_dir dir_;
    std::filesystem::path source_;
};

} // namespace flm::master
