// documentation/index.html and the Markdown section of docs/variables.md: one list of columns (what
// each cell of the variable table says) rendered twice, HTML-escaped for the page and Markdown-escaped
// for the repository's docs.

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <string_view>

#include "flm/fmu/guid.hpp"
#include "flm/fmu/number_format.hpp"
#include "flm/fmu/rules.hpp"
#include "model_description_writer.hpp"

namespace flm::fmu {
namespace {

// ---- the rows: one implementation for both documents ----

std::string start_cell(const variable& v) {
    return start_required(v.spec.causality, v.spec.variability, v.spec.initial) ? value_text(v.ref) : "";
}

std::string bound_cell(const std::optional<double>& bound) {
    return bound ? format_double(*bound) : "";
}

struct column {
    std::string_view header;
    bool is_name; ///< Markdown writes the name as code
    std::string (*cell)(const variable&);
};

std::string name_cell(const variable& v) {
    return v.spec.name;
}
std::string value_reference_cell(const variable& v) {
    return std::to_string(v.spec.value_reference);
}
std::string causality_cell(const variable& v) {
    return std::string(to_string(v.spec.causality));
}
std::string variability_cell(const variable& v) {
    return std::string(to_string(v.spec.variability));
}
std::string type_cell(const variable& v) {
    return std::string(to_string(v.spec.type));
}
std::string unit_cell(const variable& v) {
    return v.spec.unit;
}
std::string min_cell(const variable& v) {
    return bound_cell(v.spec.min);
}
std::string max_cell(const variable& v) {
    return bound_cell(v.spec.max);
}
std::string description_cell(const variable& v) {
    return v.spec.description;
}

constexpr std::array<column, 10> columns{{
    {"name", true, name_cell},
    {"valueReference", false, value_reference_cell},
    {"causality", false, causality_cell},
    {"variability", false, variability_cell},
    {"type", false, type_cell},
    {"unit", false, unit_cell},
    {"start", false, start_cell},
    {"min", false, min_cell},
    {"max", false, max_cell},
    {"description", false, description_cell},
}};

/// How one document spells a table: what surrounds the whole, a row, a cell.
struct table_syntax {
    std::string_view begin;
    std::string_view row_begin;
    std::string_view row_end;
    std::string_view end;
    std::string (*header_cell)(std::string_view);
    std::string (*cell)(const column&, const std::string& text);
    std::string_view after_header; ///< Markdown's delimiter row
};

std::string render_table(const variable_table& table, const table_syntax& syntax) {
    std::string out(syntax.begin);
    out += syntax.row_begin;
    for (const auto& c : columns)
        out += syntax.header_cell(c.header);
    out += syntax.row_end;
    out += syntax.after_header;
    for (const auto& v : table.entries()) {
        out += syntax.row_begin;
        for (const auto& c : columns)
            out += syntax.cell(c, c.cell(v));
        out += syntax.row_end;
    }
    out += syntax.end;
    return out;
}

// ---- HTML ----

std::string esc(std::string_view s) {
    std::string o;
    for (const char c : s) {
        switch (c) {
        case '<':
            o += "&lt;";
            break;
        case '>':
            o += "&gt;";
            break;
        case '&':
            o += "&amp;";
            break;
        case '"':
            o += "&quot;";
            break;
        default:
            o += c;
        }
    }
    return o;
}

constexpr table_syntax html_syntax{
    "<table border=\"1\">\n",
    "<tr>",
    "</tr>\n",
    "</table>\n",
    [](std::string_view h) { return "<th>" + esc(h) + "</th>"; },
    [](const column&, const std::string& text) { return "<td>" + esc(text) + "</td>"; },
    "",
};

// ---- Markdown (GitHub-flavoured: a table row is one line, '|' separates cells) ----

bool is_word_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0;
}

/// Text that renders as itself inside a table cell: line breaks become <br>, '|' and the characters
/// that start inline markup are backslash-escaped. An underscore between two letters or digits cannot
/// start emphasis (CommonMark's intraword rule) and stays as it is, so theta_dot reads as written.
std::string markdown_text(std::string_view s) {
    std::string o;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const char c = s[i];
        if (c == '\r' || c == '\n') {
            if (c == '\r' && i + 1 < s.size() && s[i + 1] == '\n')
                ++i;
            o += "<br>";
        } else if (c == '_') {
            const bool intraword =
                i > 0 && i + 1 < s.size() && is_word_char(s[i - 1]) && is_word_char(s[i + 1]);
            o += intraword ? "_" : "\\_";
        } else if (std::string_view("\\`*[]<>|&~").find(c) != std::string_view::npos) {
            o += '\\';
            o += c;
        } else {
            o += c;
        }
    }
    return o;
}

/// A code span holding s literally: fenced by one backtick more than the longest run inside, padded
/// when s starts or ends with a backtick; '|' escaped (a table cell's rule, which applies inside code
/// spans too), line breaks as spaces (a code span cannot break a line).
std::string markdown_code(std::string_view s) {
    if (s.empty())
        return "";
    std::size_t longest = 0, run = 0;
    std::string body;
    for (const char c : s) {
        run = c == '`' ? run + 1 : 0;
        longest = std::max(longest, run);
        if (c == '|')
            body += "\\|";
        else if (c == '\r' || c == '\n')
            body += ' ';
        else
            body += c;
    }
    const std::string fence(longest + 1, '`');
    const std::string pad = (s.front() == '`' || s.back() == '`') ? " " : "";
    return fence + pad + body + pad + fence;
}

// " text |": one cell after the row's leading "|" (appended, not concatenated: GCC 12 reports a false
// -Wrestrict for a literal + a temporary string).
std::string markdown_cell(const std::string& text) {
    std::string cell = " ";
    cell += text;
    cell += " |";
    return cell;
}

std::string markdown_delimiter_row() {
    std::string row = "|";
    for (std::size_t i = 0; i < columns.size(); ++i)
        row += " --- |";
    return row + "\n";
}

} // namespace

std::string write_documentation(const model_info& info, const variable_table& table,
                                const generation_info& gen, const std::string& model_html) {
    std::string h;
    h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>" + esc(info.model_name) +
         "</title></head>\n<body>\n";
    h += "<h1>" + esc(info.model_name) + " (" + esc(info.model_identifier) + ")</h1>\n";
    h += "<p>" + esc(info.description) + "</p>\n";
    h += model_html;
    if (!model_html.empty() && model_html.back() != '\n')
        h += '\n';
    h += "<p>FMI 2.0 and FMI 3.0 co-simulation (one binary serves both), generated by " +
         esc(gen.generation_tool) + ". FMI 2.0 GUID " + esc(interface_guid(info, table, fmi_standard::fmi2)) +
         ", FMI 3.0 instantiationToken " + esc(interface_guid(info, table, fmi_standard::fmi3)) + ".</p>\n";
    h += "<p>Default experiment: start " + format_double(info.experiment.start_time) + " s, stop " +
         format_double(info.experiment.stop_time) + " s, step " + format_double(info.experiment.step_size) +
         " s.</p>\n";
    h += "<h2>Variables</h2>\n";
    h += render_table(table, html_syntax);
    h += "</body>\n</html>\n";
    return h;
}

std::string write_variables_markdown(const model_info& info, const variable_table& table) {
    const std::string delimiter_row = markdown_delimiter_row();
    const table_syntax markdown_syntax{
        "",
        "|",
        "\n",
        "",
        [](std::string_view h) { return markdown_cell(markdown_text(h)); },
        [](const column& c, const std::string& text) {
            return markdown_cell(c.is_name ? markdown_code(text) : markdown_text(text));
        },
        delimiter_row,
    };
    std::string md = "## ";
    md += markdown_code(info.model_identifier);
    md += "\n\n";
    if (info.model_name != info.model_identifier) {
        md += markdown_text(info.model_name);
        md += ": ";
    }
    md += markdown_text(info.description);
    md += "\n\n";
    md += render_table(table, markdown_syntax);
    return md;
}

} // namespace flm::fmu
