// sweep.manifest text and the system file's hash.
#include "flm/sweep/manifest.hpp"

#include <cstdio>
#include <sstream>

#include "flm/master/errors.hpp"

namespace flm::sweep {

using master::errc;
using master::error;

std::optional<std::string> manifest::get(std::string_view key) const {
    for (const auto& [k, v] : entries)
        if (k == key)
            return v;
    return std::nullopt;
}

void manifest::put(const std::string& key, const std::string& value) {
    for (auto& [k, v] : entries)
        if (k == key) {
            v = value;
            return;
        }
    add(key, value);
}

std::vector<std::pair<std::string, std::string>> manifest::definition() const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& e : entries)
        if (e.first != "shard" && e.first != "system")
            out.push_back(e);
    return out;
}

std::string format_manifest(const manifest& m) {
    std::string s =
        "# flm-cosim sweep manifest: the definition of the sweep next to it (see master/README.md)\n";
    s += "format=";
    s += manifest_format;
    s += "\n";
    for (const auto& [k, v] : m.entries) {
        if (k == "format")
            continue;
        std::string value = v;
        for (char& c : value)
            if (c == '\n' || c == '\r')
                c = ' ';
        s += k + "=" + value + "\n";
    }
    return s;
}

manifest parse_manifest(std::string_view text, const std::string& file) {
    manifest m;
    std::istringstream in{std::string(text)};
    std::string line;
    long n = 0;
    bool format_seen = false;
    while (std::getline(in, line)) {
        ++n;
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (line.empty() || line.front() == '#')
            continue;
        const auto eq = line.find('=');
        if (eq == std::string::npos || eq == 0)
            throw error(errc::bad_input_file, file + ":" + std::to_string(n) + ": expected key=value");
        std::string key = line.substr(0, eq);
        std::string value = line.substr(eq + 1);
        if (!format_seen) {
            if (key != "format" || value != manifest_format)
                throw error(errc::bad_input_file,
                            file + ":" + std::to_string(n) +
                                ": expected format=" + std::string(manifest_format) +
                                " (not a flm-cosim sweep manifest, or another version)");
            format_seen = true;
            continue;
        }
        m.add(std::move(key), std::move(value));
    }
    if (!format_seen)
        throw error(errc::bad_input_file, file + ": empty manifest");
    return m;
}

std::string fnv1a64_hex(std::string_view bytes) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (const char c : bytes) {
        h ^= static_cast<unsigned char>(c);
        h *= 0x100000001b3ULL;
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

} // namespace flm::sweep
