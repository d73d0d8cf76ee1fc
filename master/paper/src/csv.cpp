#include "flm/paper/csv.hpp"

#include <stdexcept>

namespace flm::paper {

std::vector<std::string> split_csv_line(std::string_view line) {
    if (!line.empty() && line.back() == '\r') {
        line.remove_suffix(1);
    }
    std::vector<std::string> fields(1);
    std::size_t i = 0;
    while (i <= line.size()) {
        std::string& field = fields.back();
        if (i < line.size() && line[i] == '"') {
            ++i;
            for (;;) {
                if (i >= line.size()) {
                    throw std::invalid_argument("unterminated quoted field");
                }
                if (line[i] == '"') {
                    if (i + 1 < line.size() && line[i + 1] == '"') {
                        field += '"';
                        i += 2;
                        continue;
                    }
                    ++i;
                    break;
                }
                field += line[i++];
            }
            if (i < line.size() && line[i] != ',') {
                throw std::invalid_argument("text after a closing quote");
            }
        } else {
            while (i < line.size() && line[i] != ',') {
                if (line[i] == '"') {
                    throw std::invalid_argument("quote inside an unquoted field");
                }
                field += line[i++];
            }
        }
        if (i == line.size()) {
            break;
        }
        ++i; // the comma
        fields.emplace_back();
    }
    return fields;
}

std::string csv_quote(std::string_view field) {
    if (field.find_first_of(",\"\r\n") == std::string_view::npos) {
        return std::string(field);
    }
    std::string out = "\"";
    for (const char c : field) {
        if (c == '"') {
            out += '"';
        }
        out += c;
    }
    out += '"';
    return out;
}

} // namespace flm::paper
