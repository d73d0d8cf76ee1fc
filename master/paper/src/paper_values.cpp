// Strict loader of examples/paper/paper_values.csv.
#include "flm/paper/paper_values.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "flm/paper/csv.hpp"

namespace flm::paper {
namespace {

constexpr std::size_t n_columns = 7;

[[noreturn]] void fail(const std::string& source, std::size_t line, const std::string& reason) {
    throw paper_values_error(source + ":" + std::to_string(line) + ": " + reason);
}

bool valid_condition(std::string_view c) {
    // L followed by three digits (cm), optionally _nodist or _dist.
    if (c.size() < 4 || c[0] != 'L') {
        return false;
    }
    for (std::size_t i = 1; i < 4; ++i) {
        if (c[i] < '0' || c[i] > '9') {
            return false;
        }
    }
    const auto rest = c.substr(4);
    return rest.empty() || rest == "_nodist" || rest == "_dist";
}

bool valid_identifier(std::string_view q) {
    if (q.empty()) {
        return false;
    }
    for (const char ch : q) {
        const bool ok =
            (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_';
        if (!ok) {
            return false;
        }
    }
    return true;
}

paper_value parse_row(const std::vector<std::string>& f, const std::string& source, std::size_t line) {
    paper_value v;
    const std::string& table = f[0];
    const auto [tp, tec] = std::from_chars(table.data(), table.data() + table.size(), v.table);
    if (tec != std::errc() || tp != table.data() + table.size() || v.table < 3 || v.table > 19) {
        fail(source, line, "table '" + table + "' is not an integer in 3..19");
    }
    v.controller = f[1];
    if (v.controller != "LQR" && v.controller != "PD-Hinf") {
        fail(source, line, "controller '" + v.controller + "' is not LQR or PD-Hinf");
    }
    v.condition = f[2];
    if (!valid_condition(v.condition)) {
        fail(source, line, "condition '" + v.condition + "' is not like L050, L075_dist or L100_nodist");
    }
    v.quantity = f[3];
    if (!valid_identifier(v.quantity)) {
        fail(source, line, "quantity '" + v.quantity + "' is not an identifier");
    }
    v.printed = f[4];
    if (!v.printed.empty()) {
        double x = 0.0;
        const char* end = v.printed.data() + v.printed.size();
        const auto [p, ec] = std::from_chars(v.printed.data(), end, x);
        if (ec != std::errc() || p != end || !std::isfinite(x)) {
            fail(source, line, "value '" + v.printed + "' is not a finite number");
        }
        v.value = x;
    }
    v.unit = f[5];
    v.note = f[6];
    if (!v.value && v.note.empty()) {
        fail(source, line, "empty value needs the printed text in note");
    }
    return v;
}

} // namespace

paper_values paper_values::parse(std::string_view text, const std::string& source) {
    paper_values out;
    std::size_t line_no = 0;
    std::size_t pos = 0;
    while (pos < text.size()) {
        const std::size_t eol = text.find('\n', pos);
        std::string_view line =
            text.substr(pos, eol == std::string_view::npos ? std::string_view::npos : eol - pos);
        pos = eol == std::string_view::npos ? text.size() : eol + 1;
        ++line_no;
        if (!line.empty() && line.back() == '\r') {
            line.remove_suffix(1);
        }
        if (line_no == 1) {
            if (line != paper_values_header) {
                fail(source, line_no, "header must be '" + std::string(paper_values_header) + "'");
            }
            continue;
        }
        if (line.empty()) {
            fail(source, line_no, "blank line");
        }
        std::vector<std::string> fields;
        try {
            fields = split_csv_line(line);
        } catch (const std::invalid_argument& e) {
            fail(source, line_no, e.what());
        }
        if (fields.size() != n_columns) {
            fail(source, line_no,
                 "expected " + std::to_string(n_columns) + " columns, got " + std::to_string(fields.size()));
        }
        paper_value v = parse_row(fields, source, line_no);
        if (out.find(v.table, v.controller, v.condition, v.quantity) != nullptr) {
            fail(source, line_no,
                 "duplicate entry for table " + std::to_string(v.table) + " " + v.controller + " " +
                     v.condition + " " + v.quantity);
        }
        out.entries_.push_back(std::move(v));
    }
    if (line_no == 0) {
        fail(source, 1, "empty file (no header)");
    }
    return out;
}

paper_values paper_values::load(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        throw paper_values_error(file.string() + ": cannot open for reading");
    }
    std::ostringstream buf;
    buf << in.rdbuf();
    if (in.bad()) {
        throw paper_values_error(file.string() + ": read error");
    }
    return parse(buf.str(), file.string());
}

const paper_value* paper_values::find(int table, std::string_view controller, std::string_view condition,
                                      std::string_view quantity) const noexcept {
    for (const auto& v : entries_) {
        if (v.table == table && v.controller == controller && v.condition == condition &&
            v.quantity == quantity) {
            return &v;
        }
    }
    return nullptr;
}

const paper_value& paper_values::at(int table, std::string_view controller, std::string_view condition,
                                    std::string_view quantity) const {
    if (const auto* v = find(table, controller, condition, quantity)) {
        return *v;
    }
    throw std::out_of_range("paper_values: no entry for table " + std::to_string(table) + " " +
                            std::string(controller) + " " + std::string(condition) + " " +
                            std::string(quantity));
}

} // namespace flm::paper
