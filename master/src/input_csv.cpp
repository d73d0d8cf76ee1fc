#include "flm/master/input_csv.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/system.hpp"

namespace flm::master {

namespace {

std::vector<std::string> split_csv(const std::string& line, const std::string& where) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false;
    bool was_quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                cur += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                cur += c;
            }
        } else if (c == '"' && trim(cur).empty()) {
            quoted = true;
            was_quoted = true;
            cur.clear();
        } else if (c == ',') {
            out.push_back(was_quoted ? cur : std::string(trim(cur)));
            cur.clear();
            was_quoted = false;
        } else {
            cur += c;
        }
    }
    if (quoted)
        throw error(errc::bad_input_file, where + ": unterminated quoted field");
    out.push_back(was_quoted ? cur : std::string(trim(cur)));
    return out;
}

} // namespace

input_table read_input_csv(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in)
        throw error(errc::bad_input_file, file.string() + ": cannot open");
    input_table t;
    t.file = file;
    std::string line;
    long number = 0;
    bool header = false;
    while (std::getline(in, line)) {
        ++number;
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (trim(line).empty() || trim(line).front() == '#')
            continue;
        const std::string where = file.string() + ":" + std::to_string(number);
        auto fields = split_csv(line, where);
        if (!header) {
            if (fields.empty() || fields.front() != "time")
                throw error(errc::bad_input_file, where + ": the first column must be 'time'");
            t.names.assign(fields.begin() + 1, fields.end());
            for (std::size_t i = 0; i < t.names.size(); ++i)
                for (std::size_t j = 0; j < i; ++j)
                    if (t.names[i] == t.names[j])
                        throw error(errc::bad_input_file, where + ": duplicate column '" + t.names[i] + "'");
            header = true;
            continue;
        }
        if (fields.size() != t.names.size() + 1)
            throw error(errc::bad_input_file, where + ": " + std::to_string(fields.size()) +
                                                  " fields, expected " + std::to_string(t.names.size() + 1));
        auto time = parse_real(fields.front());
        if (!time || !std::isfinite(*time))
            throw error(errc::bad_input_file,
                        where + ": time '" + fields.front() + "' is not a finite number");
        if (!t.times.empty() && *time < t.times.back())
            throw error(errc::bad_input_file, where + ": time " + fields.front() + " goes backwards");
        t.times.push_back(*time);
        t.cells.emplace_back(fields.begin() + 1, fields.end());
        t.lines.push_back(number);
    }
    if (!header)
        throw error(errc::bad_input_file, file.string() + ": empty file (no header with 'time')");
    return t;
}

input_schedule::input_schedule(const input_table& table, const model_description& md) : times_(table.times) {
    for (const auto& name : table.names) {
        const std::size_t idx = md.index_of(name);
        if (idx == 0)
            throw error(errc::bad_input_file, table.file.string() + ": column '" + name +
                                                  "' is not a variable of '" + md.model_name + "'");
        if (md.variables[idx - 1].causality_ != causality::input)
            throw error(errc::bad_input_file, table.file.string() + ": column '" + name + "' is " +
                                                  to_string(md.variables[idx - 1].causality_) +
                                                  ", not an input");
        indices_.push_back(idx - 1);
    }
    for (std::size_t r = 0; r < table.cells.size(); ++r) {
        std::vector<value> row;
        for (std::size_t c = 0; c < indices_.size(); ++c) {
            const std::string what = table.file.string() + ":" + std::to_string(table.lines[r]) +
                                     ": column '" + table.names[c] + "'";
            try {
                row.push_back(parse_value(md.variables[indices_[c]], md, table.cells[r][c], what));
            } catch (const error& e) {
                throw error(errc::bad_input_file, e.what());
            }
        }
        rows_.push_back(std::move(row));
    }
}

void input_schedule::apply(slave& s, double t) {
    if (indices_.empty())
        return;
    // Last row with time <= t (binary search; rows are sorted).
    const double tol = 1e-12 * std::max(1.0, std::fabs(t));
    const auto it = std::upper_bound(times_.begin(), times_.end(), t + tol);
    const std::ptrdiff_t row = (it - times_.begin()) - 1;
    if (row < 0 || row == applied_)
        return;
    applied_ = row;
    s.set(indices_, rows_[static_cast<std::size_t>(row)]);
}

} // namespace flm::master
