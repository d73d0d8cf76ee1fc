// Text and JSON reports, and the catalogue as Markdown.

#include <algorithm>
#include <cmath>
#include <string_view>

#include "flm/check/check.hpp"
#include "flm/master/number_format.hpp"
#include "internal.hpp"

namespace flm::check {

namespace {

std::string json_string(const std::string& s) {
    static const char* hex = "0123456789abcdef";
    std::string out = "\"";
    for (char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += ch;
        } else if (c < 0x20) {
            out += "\\u00";
            out += hex[c >> 4];
            out += hex[c & 15];
        } else {
            out += ch;
        }
    }
    return out + "\"";
}

/// A finite number in the shortest round-trip form; JSON has no NaN or infinity (null instead).
std::string json_number(double x) {
    return std::isfinite(x) ? master::format_real(x) : "null";
}

std::string line_of(const finding& f) {
    std::string line = std::string(to_string(f.level)) + " " + f.rule_id + " ";
    if (!f.location.empty())
        line += f.location + ": ";
    return line + f.message;
}

} // namespace

namespace {
/// The rules of the FMI 2.0 family, or of the FMI 3.0 one.
std::size_t family_size(bool fmi3) {
    const auto all = catalogue();
    const auto n3 = static_cast<std::size_t>(std::count_if(all.begin(), all.end(), [](const rule& x) {
        return std::string_view(x.standard).starts_with("FMI 3.0");
    }));
    return fmi3 ? n3 : all.size() - n3;
}
} // namespace

void write_text(std::ostream& out, const report& r) {
    for (const auto& f : r.findings)
        out << line_of(f) << "\n";
    for (const auto& n : r.notes)
        out << "NOTE " << n << "\n";
    out << detail::sanitize(r.file.filename().string()) << ": " << r.errors() << " error"
        << (r.errors() == 1 ? "" : "s") << ", " << r.warnings() << " warning"
        << (r.warnings() == 1 ? "" : "s") << " (" << family_size(r.fmi3) << " rules)"
        << (r.clean() ? ": clean" : "") << "\n";
}

void write_json(std::ostream& out, const report& r) {
    out << "{\"file\":" << json_string(detail::sanitize(r.file.string())) << ",\"findings\":[";
    for (std::size_t i = 0; i < r.findings.size(); ++i) {
        const auto& f = r.findings[i];
        const rule* rl = find_rule(f.rule_id);
        out << (i != 0 ? "," : "") << "{\"id\":" << json_string(f.rule_id)
            << ",\"severity\":" << json_string(f.level == severity::error ? "error" : "warning")
            << ",\"location\":" << json_string(f.location) << ",\"message\":" << json_string(f.message)
            << ",\"rule\":" << json_string(rl != nullptr ? rl->title : "")
            << ",\"standard\":" << json_string(rl != nullptr ? rl->standard : "") << "}";
    }
    out << "],\"notes\":[";
    for (std::size_t i = 0; i < r.notes.size(); ++i)
        out << (i != 0 ? "," : "") << json_string(r.notes[i]);
    out << "],\"run\":";
    if (r.run) {
        const auto& run = *r.run;
        out << "{\"completed\":" << (run.completed ? "true" : "false")
            << ",\"ended\":" << json_string(run.ended) << ",\"steps\":" << run.steps
            << ",\"start_time\":" << json_number(run.start_time)
            << ",\"stop_time\":" << json_number(run.stop_time)
            << ",\"end_time\":" << json_number(run.end_time) << "}";
    } else {
        out << "null";
    }
    out << ",\"errors\":" << r.errors() << ",\"warnings\":" << r.warnings()
        << ",\"clean\":" << (r.clean() ? "true" : "false") << "}\n";
}

void write_catalogue_markdown(std::ostream& out) {
    out << "| id | severity | rule | standard |\n|---|---|---|---|\n";
    for (const auto& r : catalogue())
        out << "| `" << r.id << "` | " << (r.level == severity::error ? "error" : "warning") << " | "
            << r.title << " | " << r.standard << " |\n";
}

} // namespace flm::check
