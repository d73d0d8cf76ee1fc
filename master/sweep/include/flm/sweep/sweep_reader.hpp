#pragma once
// Reads a sweep.csv or sweep.partial.csv one row at a time (memory does not grow with the rows), checking
// the header and every row (sweep_table.hpp's rules). Errors are error(bad_input_file) with
// "<name>: <file>:<line>: column <column>: <problem>".
//
// A complete file (sweep.csv, for merge): no '#' lines, every line ends with a newline, no failed rows.
// A partial file (sweep.partial.csv, for --resume): '#' lines are skipped, failed rows allowed, and a last
// line without a newline (a write cut short) is ignored: its run counts as not done.

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "flm/sweep/sweep_table.hpp"

namespace flm::sweep {

class sweep_reader {
public:
    /// Opens `file` and checks its header against rules.layout (an empty partial file has no rows).
    /// `name` says whose file it is in messages (the shard's folder).
    sweep_reader(const std::filesystem::path& file, std::string name, const row_rules& rules, bool partial);

    /// The next row in file order, or nothing at the end.
    [[nodiscard]] std::optional<checked_row> next();

    /// Line number of the row next() returned last.
    [[nodiscard]] long line() const noexcept { return line_; }
    /// "<name>: <file>:<line>" of that row, for messages.
    [[nodiscard]] std::string where() const;
    /// A partial file's last line had no newline (ignored).
    [[nodiscard]] bool cut_last_line() const noexcept { return cut_; }

private:
    [[noreturn]] void fail(const std::string& column, const std::string& problem) const;
    bool read_line(std::string& line);
    std::filesystem::path file_;
    std::string name_;
    row_rules rules_;
    bool partial_;
    std::ifstream in_;
    long line_ = 0;
    bool cut_ = false;
    bool empty_ = false;
};

} // namespace flm::sweep
