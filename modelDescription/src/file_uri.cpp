#include "flm/fmu/file_uri.hpp"

#include <cctype>

namespace flm::fmu {
namespace {

int hex_value(char c) {
    if (c >= '0' && c <= '9')
        return c - '0';
    return std::tolower(static_cast<unsigned char>(c)) - 'a' + 10;
}

std::string percent_decoded(const std::string& path) {
    std::string out;
    for (std::size_t i = 0; i < path.size(); ++i) {
        if (path[i] == '%' && i + 2 < path.size() && std::isxdigit(static_cast<unsigned char>(path[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(path[i + 2]))) {
            out += static_cast<char>(hex_value(path[i + 1]) * 16 + hex_value(path[i + 2]));
            i += 2;
        } else {
            out += path[i];
        }
    }
    return out;
}

bool starts_with(const std::string& s, const char* prefix) {
    return s.rfind(prefix, 0) == 0;
}

} // namespace

std::string local_path_of_file_uri(const char* uri, path_style style) {
    if (uri == nullptr || *uri == '\0')
        return {};
    const std::string s(uri);
    std::string path;
    if (starts_with(s, "file:///"))
        path = s.substr(7);
    else if (starts_with(s, "file://localhost/"))
        path = s.substr(16);
    else if (starts_with(s, "file://"))
        path = style == path_style::windows ? s.substr(5) : std::string(); // a UNC host; none on POSIX
    else if (starts_with(s, "file:/"))
        path = s.substr(5);
    if (path.empty())
        return {}; // not a local file URI: the models here need no resources
    path = percent_decoded(path);
    // RFC 8089 appendix E.2: /C:/x (also /C|/x) names the drive C: on Windows.
    if (style == path_style::windows && path.size() >= 3 && path[0] == '/' &&
        std::isalpha(static_cast<unsigned char>(path[1])) && (path[2] == ':' || path[2] == '|')) {
        path = path.substr(1);
        path[1] = ':';
    }
    return path;
}

} // namespace flm::fmu
