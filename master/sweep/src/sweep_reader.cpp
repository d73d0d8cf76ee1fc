// sweep.csv read row by row.
#include "flm/sweep/sweep_reader.hpp"

#include <stdexcept>

#include "flm/master/errors.hpp"
#include "flm/paper/csv.hpp"

namespace flm::sweep {

using master::errc;
using master::error;

sweep_reader::sweep_reader(const std::filesystem::path& file, std::string name, const row_rules& rules,
                           bool partial)
    : file_(file), name_(std::move(name)), rules_(rules), partial_(partial), in_(file, std::ios::binary) {
    if (!in_)
        throw error(errc::bad_input_file, name_ + ": " + file_.string() + ": cannot read");
    std::string header;
    if (!read_line(header)) {
        if (partial_) { // killed before its header was out: no rows
            empty_ = true;
            return;
        }
        fail("", "empty file, or the header line has no line end");
    }
    if (header != rules_.layout->header())
        fail("", "the header is not this sweep's (expected '" + rules_.layout->header() + "')");
}

std::string sweep_reader::where() const {
    return name_ + ": " + file_.filename().string() + ":" + std::to_string(line_);
}

void sweep_reader::fail(const std::string& column, const std::string& problem) const {
    throw error(errc::bad_input_file,
                where() + (column.empty() ? "" : ": column " + column) + ": " + problem);
}

// One newline-terminated line; false at the end. A last line without a newline is cut: an error in a
// complete file, ignored in a partial one.
bool sweep_reader::read_line(std::string& line) {
    if (!std::getline(in_, line))
        return false;
    ++line_;
    if (in_.eof()) { // the line did not end with a newline
        if (!partial_)
            fail("", "the last line has no line end (the file was cut short)");
        cut_ = true;
        return false;
    }
    if (!line.empty() && line.back() == '\r')
        line.pop_back();
    return true;
}

std::optional<checked_row> sweep_reader::next() {
    if (empty_)
        return std::nullopt;
    std::string line;
    while (read_line(line)) {
        if (!line.empty() && line.front() == '#') {
            if (partial_)
                continue;
            fail("", "a '#' line: this is a partial result, not a sweep.csv");
        }
        std::vector<std::string> fields;
        try {
            fields = paper::split_csv_line(line);
        } catch (const std::invalid_argument& e) {
            fail("", e.what());
        }
        checked_row row;
        if (const auto problem = check_row(fields, rules_, row))
            fail(problem->column, problem->problem);
        return row;
    }
    return std::nullopt;
}

} // namespace flm::sweep
