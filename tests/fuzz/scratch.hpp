#pragma once
// A private scratch folder per process for the file-based readers: the input is written to
// `<root>/a/b/c/tmp/input.<ext>`, TMPDIR points at that `tmp` so that every temporary folder the
// master makes lands there, and after each input `check_clean` aborts when anything is left
// behind (a leaked temporary folder) or appeared beside `tmp` or its parents (a write outside
// the temporary folder, e.g. through "../").

#include <filesystem>
#include <string_view>

#include "entries.hpp"

namespace flm::fuzz {

class scratch {
public:
    /// The process-wide instance (created on first use; removed at exit).
    static scratch& get();

    /// Writes `data` to tmp/<name> and returns its path.
    std::filesystem::path write(std::string_view name, bytes data);
    /// Removes the input files; aborts with a message if anything else is in tmp or beside it.
    void check_clean();

    scratch(const scratch&) = delete;
    scratch& operator=(const scratch&) = delete;
    ~scratch();

private:
    scratch();
    std::filesystem::path root_;
    std::filesystem::path tmp_;
};

} // namespace flm::fuzz
