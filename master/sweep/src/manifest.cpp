// sweep.manifest text and the system file's hash.
#include "flm/sweep/manifest.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"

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
        if (e.first != "shard" && e.first != "system" && e.first != "save_series")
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

std::optional<std::string> definition_difference(const manifest& ours, const manifest& theirs) {
    const auto a = ours.definition();
    const auto b = theirs.definition();
    for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
        if (i < a.size() && i < b.size() && a[i] == b[i])
            continue;
        const std::string left = i < a.size() ? a[i].first + "=" + a[i].second : "(nothing)";
        const std::string right = i < b.size() ? b[i].first + "=" + b[i].second : "(nothing)";
        return "'" + right + "' where the other has '" + left + "'";
    }
    return std::nullopt;
}

namespace {

std::uint64_t whole_entry(const manifest& m, const char* key, const std::string& file) {
    const auto text = m.get(key);
    const auto x = text ? master::parse_real(*text) : std::nullopt;
    if (!x || *x != std::floor(*x) || *x < 0.0 || *x > 1.8e19)
        throw error(errc::bad_input_file,
                    file + ": " + key + "=" + text.value_or("(missing)") + " is not a whole number");
    return static_cast<std::uint64_t>(*x);
}

} // namespace

manifest_sweep read_manifest_sweep(const manifest& m, const std::string& file) {
    manifest_sweep out;
    const auto mode = m.get("mode").value_or("");
    if (mode != "grid" && mode != "samples")
        throw error(errc::bad_input_file, file + ": mode=" + mode + " is neither grid nor samples");
    out.definition.mode = mode == "grid" ? sweep_mode::grid : sweep_mode::samples;
    if (out.definition.mode == sweep_mode::samples) {
        out.definition.samples = whole_entry(m, "samples", file);
        out.definition.seed = whole_entry(m, "seed", file);
    }
    try {
        for (const auto& [k, v] : m.entries)
            if (k == "vary")
                out.definition.varies.push_back(parse_vary(v, out.definition.mode));
        out.runs = out.definition.run_count();
        out.holder = parse_shard(m.get("shard").value_or(""));
    } catch (const error& e) {
        throw error(errc::bad_input_file, file + ": " + e.what());
    }
    if (whole_entry(m, "runs", file) != out.runs)
        throw error(errc::bad_input_file, file + ": runs=" + m.get("runs").value_or("") +
                                              " but the vary entries make " + std::to_string(out.runs) +
                                              " runs");
    if (!m.get("nominal").value_or("").empty()) {
        out.nominal = static_cast<std::size_t>(whole_entry(m, "nominal", file));
        if (*out.nominal >= out.runs)
            throw error(errc::bad_input_file,
                        file + ": nominal run " + std::to_string(*out.nominal) + " is outside the sweep");
    }
    return out;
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
