#include "flm/master/input_csv.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_set>

#include "flm/master/errors.hpp"
#include "flm/master/input_file.hpp"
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
    constexpr std::size_t max_bytes = std::size_t{1} << 30; // 1 GiB of text is far beyond any input signal
    std::string text = read_input_file(file, errc::bad_input_file, "an input CSV file", max_bytes);
    if (text.rfind("\xEF\xBB\xBF", 0) == 0) // a UTF-8 byte order mark, as spreadsheet programs write
        text.erase(0, 3);
    input_table t;
    t.file = file;
    long number = 0;
    bool header = false;
    for (std::size_t begin = 0; begin < text.size();) {
        std::size_t end = text.find('\n', begin);
        if (end == std::string::npos)
            end = text.size();
        std::string line = text.substr(begin, end - begin);
        begin = end + 1;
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
            std::unordered_set<std::string> seen;
            for (const auto& name : t.names)
                if (!seen.insert(name).second)
                    throw error(errc::bad_input_file, where + ": duplicate column '" + name + "'");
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

std::optional<interpolation> parse_interpolation(std::string_view text) {
    if (text == "linear")
        return interpolation::linear;
    if (text == "hold")
        return interpolation::hold;
    return std::nullopt;
}

input_schedule::input_schedule(const input_table& table, const model_description& md, interpolation mode)
    : mode_(mode) {
    std::vector<column> columns;
    for (const auto& name : table.names) {
        const std::size_t idx = md.index_of(name);
        if (idx == 0)
            throw error(errc::bad_input_file, table.file.string() + ": column '" + name +
                                                  "' is not a variable of '" + md.model_name + "'");
        if (md.variables[idx - 1].causality_ != causality::input)
            throw error(errc::bad_input_file, table.file.string() + ": column '" + name + "' is " +
                                                  to_string(md.variables[idx - 1].causality_) +
                                                  ", not an input");
        columns.push_back({0, idx - 1, md.variables[idx - 1].type == var_type::real});
    }
    bind(table, columns, {&md});
}

input_schedule::input_schedule(const input_table& table, const system_structure& sys, interpolation mode)
    : mode_(mode) {
    std::unordered_set<std::size_t> fed; // inputs that a connection sets at every point
    for (const auto& c : sys.connections())
        fed.insert((c.target.instance << 32) ^ c.target.variable);
    std::vector<column> columns;
    for (const auto& name : table.names) {
        const std::string what = table.file.string() + ": column '" + name + "'";
        variable_ref r;
        try {
            r = sys.resolve(variable_id::parse(name));
        } catch (const error& e) {
            throw error(errc::bad_input_file, what + ": " + e.what());
        }
        const scalar_variable& v = sys.variable(r);
        if (v.causality_ != causality::input)
            throw error(errc::bad_input_file, what + " is " + to_string(v.causality_) + ", not an input");
        if (fed.count((r.instance << 32) ^ r.variable) != 0)
            throw error(errc::bad_input_file,
                        what + " is an input that a connection of the system already sets");
        columns.push_back({r.instance, r.variable, v.type == var_type::real});
    }
    std::vector<const model_description*> descriptions;
    for (const auto& inst : sys.instances())
        descriptions.push_back(inst.description.get());
    bind(table, columns, descriptions);
}

void input_schedule::bind(const input_table& table, const std::vector<column>& columns,
                          const std::vector<const model_description*>& descriptions) {
    // Group the columns by instance (in order of first appearance), so that one call sets them all.
    std::vector<std::size_t> order;
    std::map<std::size_t, std::vector<std::size_t>> of_instance;
    for (std::size_t c = 0; c < columns.size(); ++c) {
        if (of_instance.count(columns[c].instance) == 0)
            order.push_back(columns[c].instance);
        of_instance[columns[c].instance].push_back(c);
    }
    std::vector<std::size_t> source; // table column of each of columns_
    for (std::size_t inst : order) {
        group g;
        g.instance = inst;
        g.first = columns_.size();
        for (std::size_t c : of_instance[inst]) {
            source.push_back(c);
            columns_.push_back(columns[c]);
            g.indices.push_back(columns[c].variable);
        }
        g.values.resize(g.indices.size());
        groups_.push_back(std::move(g));
    }
    times_ = table.times;
    for (std::size_t r = 0; r < table.cells.size(); ++r) {
        std::vector<value> row;
        for (std::size_t k = 0; k < columns_.size(); ++k) {
            const std::size_t c = source[k];
            const auto& md = *descriptions[columns_[k].instance];
            const std::string what = table.file.string() + ":" + std::to_string(table.lines[r]) +
                                     ": column '" + table.names[c] + "'";
            try {
                row.push_back(parse_value(md.variables[columns_[k].variable], md, table.cells[r][c], what));
            } catch (const error& e) {
                throw error(errc::bad_input_file, e.what());
            }
        }
        rows_.push_back(std::move(row));
    }
}

void input_schedule::apply(slave& s, double t) {
    slave* one = &s;
    apply(std::span<slave* const>(&one, 1), t);
}

void input_schedule::apply(std::span<slave* const> slaves, double t) {
    if (columns_.empty())
        return;
    // The last row with time <= t (binary search; rows are sorted; at a repeated time the later row).
    const double tol = 1e-12 * std::max(1.0, std::fabs(t));
    const auto it = std::upper_bound(times_.begin(), times_.end(), t + tol);
    const std::ptrdiff_t row = (it - times_.begin()) - 1;
    if (row < 0)
        return; // before the first row: the start values
    const auto r = static_cast<std::size_t>(row);
    // Between row r and the next one (t not at a row's time): Reals move along the line between them.
    const bool between = mode_ == interpolation::linear && r + 1 < times_.size() && t - times_[r] > tol;
    const double w = between ? (t - times_[r]) / (times_[r + 1] - times_[r]) : 0.0;
    for (auto& g : groups_) {
        for (std::size_t m = 0; m < g.indices.size(); ++m) {
            const std::size_t k = g.first + m;
            const value& here = rows_[r][k];
            if (between && columns_[k].real) {
                const double a = std::get<double>(here);
                const double b = std::get<double>(rows_[r + 1][k]);
                g.values[m] = a + (b - a) * w;
            } else {
                g.values[m] = here;
            }
        }
        if (g.applied && g.values == g.last)
            continue;
        FLM_INPUT_CHECK(g.instance < slaves.size());
        slaves[g.instance]->set(g.indices, g.values);
        g.last = g.values;
        g.applied = true;
    }
}

} // namespace flm::master
