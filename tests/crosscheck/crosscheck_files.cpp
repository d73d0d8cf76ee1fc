#include "crosscheck_files.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace flm::crosscheck {

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, long line, const std::string& problem) {
    throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + problem);
}

std::vector<std::string> split_commas(const std::string& line) {
    std::vector<std::string> fields;
    std::size_t begin = 0;
    while (true) {
        const auto comma = line.find(',', begin);
        fields.push_back(line.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
        if (comma == std::string::npos)
            return fields;
        begin = comma + 1;
    }
}

/// An unquoted C floating-point literal filling the whole cell, finite.
bool parse_literal(const std::string& cell, double& out) {
    if (cell.empty() || cell.front() == ' ' || cell.back() == ' ' || cell.front() == '"')
        return false;
    char* end = nullptr;
    errno = 0;
    out = std::strtod(cell.c_str(), &end);
    return end == cell.c_str() + cell.size() && errno != ERANGE && std::isfinite(out);
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

} // namespace

csv_table read_csv(const std::filesystem::path& file) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(file, ec);
    if (ec)
        fail(file, 0, "cannot stat: " + ec.message());
    if (size >= max_csv_bytes)
        fail(file, 0, std::to_string(size) + " bytes, the rules allow less than 1 MB");
    std::ifstream in(file, std::ios::binary);
    if (!in)
        fail(file, 0, "cannot open");
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();
    if (text.empty() || text.back() != '\n')
        fail(file, 0, "empty, or the last line has no line end");

    csv_table t;
    long number = 0;
    std::size_t begin = 0;
    while (begin < text.size()) {
        const auto eol = text.find('\n', begin);
        std::string line = text.substr(begin, eol - begin);
        begin = eol + 1;
        ++number;
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (line.empty())
            fail(file, number, "blank line (only the header and data lines are allowed)");
        const auto fields = split_commas(line);
        if (number == 1) {
            for (std::size_t i = 0; i < fields.size(); ++i) {
                const std::string& f = fields[i];
                if (f.size() < 3 || f.front() != '"' || f.back() != '"' || f.find('"', 1) != f.size() - 1)
                    fail(file, number, "header field '" + f + "' is not a name in double quotes");
                const std::string name = f.substr(1, f.size() - 2);
                if (i == 0) {
                    if (name != "time")
                        fail(file, number, "the first column is '" + name + "', not \"time\"");
                    continue;
                }
                if (std::find(t.names.begin(), t.names.end(), name) != t.names.end())
                    fail(file, number, "duplicate column \"" + name + "\"");
                t.names.push_back(name);
            }
            t.columns.resize(t.names.size());
            continue;
        }
        if (fields.size() != t.names.size() + 1)
            fail(file, number,
                 std::to_string(fields.size()) + " fields, the header has " +
                     std::to_string(t.names.size() + 1));
        for (std::size_t i = 0; i < fields.size(); ++i) {
            double x = 0.0;
            if (!parse_literal(fields[i], x))
                fail(file, number,
                     "cell '" + fields[i] + "' is not a finite, unquoted C floating-point literal");
            if (i == 0) {
                if (!t.time.empty() && x < t.time.back())
                    fail(file, number, "time " + fields[i] + " goes backwards");
                t.time.push_back(x);
            } else {
                t.columns[i - 1].push_back(x);
            }
        }
    }
    if (t.time.size() < 2)
        fail(file, number, "fewer than two data rows");
    return t;
}

std::map<std::string, double> read_ref_opt(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in)
        fail(file, 0, "cannot open");
    std::map<std::string, double> opts;
    std::string line;
    long number = 0;
    while (std::getline(in, line)) {
        ++number;
        const auto fields = split_commas(line);
        if (fields.size() != 2)
            fail(file, number, "expected 'Name, value'");
        const std::string key = trim(fields[0]);
        double value = 0.0;
        if (key.empty() || !parse_literal(trim(fields[1]), value))
            fail(file, number, "expected 'Name, value' with a finite number");
        if (!opts.emplace(key, value).second)
            fail(file, number, "duplicate " + key);
    }
    for (const char* required : {"StartTime", "StopTime", "StepSize", "RelTol"})
        if (opts.count(required) == 0)
            fail(file, number, std::string("missing ") + required);
    const double start = opts["StartTime"], stop = opts["StopTime"], step = opts["StepSize"];
    if (!(start < stop))
        fail(file, number, "StartTime must be < StopTime");
    if (step < 0 || step > stop - start)
        fail(file, number, "StepSize must be >= 0 and <= StopTime - StartTime");
    return opts;
}

double input_at(const csv_table& table, std::size_t c, double t) {
    const auto& time = table.time;
    const auto& v = table.columns.at(c);
    const double tol = 1e-12 * std::max(1.0, std::fabs(t));
    const auto after = std::upper_bound(time.begin(), time.end(), t + tol);
    if (after == time.begin())
        return v.front();
    const std::size_t i = static_cast<std::size_t>(after - time.begin()) - 1; // last row at or before t
    if (i + 1 == time.size() || std::fabs(time[i] - t) <= tol)
        return v[i];
    const double w = (t - time[i]) / (time[i + 1] - time[i]);
    return v[i] + w * (v[i + 1] - v[i]);
}

} // namespace flm::crosscheck
