// run_check: the stages in order (archive, model description, binary, run) and the reports.

#include "flm/check/check.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <set>

#include <zip.h>

#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/platform_binaries.hpp"
#include "internal.hpp"

namespace flm::check {

namespace fs = std::filesystem;

std::size_t report::errors() const noexcept {
    std::size_t n = 0;
    for (const auto& f : findings)
        n += f.level == severity::error ? 1 : 0;
    return n;
}

std::size_t report::warnings() const noexcept {
    return findings.size() - errors();
}

namespace detail {

// Hostile names must not reach a terminal or a JSON reader raw.
std::string sanitize(const std::string& s) {
    static const char* hex = "0123456789abcdef";
    std::string out;
    out.reserve(s.size());
    auto escape = [&](unsigned char c) {
        out += "\\x";
        out += hex[c >> 4];
        out += hex[c & 15];
    };
    for (std::size_t i = 0; i < s.size();) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c < 0x20 || c == 0x7f) {
            escape(c);
            ++i;
            continue;
        }
        if (c < 0x80) {
            out += static_cast<char>(c);
            ++i;
            continue;
        }
        std::size_t len = 0;
        unsigned min = 0;
        unsigned cp = 0;
        if ((c & 0xE0) == 0xC0) {
            len = 2;
            min = 0x80;
            cp = c & 0x1Fu;
        } else if ((c & 0xF0) == 0xE0) {
            len = 3;
            min = 0x800;
            cp = c & 0x0Fu;
        } else if ((c & 0xF8) == 0xF0) {
            len = 4;
            min = 0x10000;
            cp = c & 0x07u;
        }
        bool ok = len != 0 && i + len <= s.size();
        for (std::size_t k = 1; ok && k < len; ++k) {
            const auto d = static_cast<unsigned char>(s[i + k]);
            ok = (d & 0xC0) == 0x80;
            cp = (cp << 6) | (d & 0x3Fu);
        }
        ok = ok && cp >= min && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
        if (!ok) {
            escape(c);
            ++i;
            continue;
        }
        out.append(s, i, len);
        i += len;
    }
    return out;
}

void sink::add(const char* rule_id, const std::string& location, const std::string& message) {
    const rule* r = find_rule(rule_id);
    const severity level = r != nullptr ? r->level : severity::error;
    const std::size_t n = counts_[rule_id]++;
    if (n > max_per_rule)
        return;
    if (n == max_per_rule) {
        report_.findings.push_back({rule_id, level, "", "further findings of this rule are not shown"});
        return;
    }
    report_.findings.push_back({rule_id, level, sanitize(location), sanitize(message)});
}

std::size_t sink::count(std::string_view rule_id) const {
    auto it = counts_.find(rule_id);
    return it == counts_.end() ? 0 : it->second;
}

bool sink::any_blocking_error() const {
    return std::any_of(report_.findings.begin(), report_.findings.end(), [](const finding& f) {
        return f.level == severity::error && f.rule_id != "XS-001" && f.rule_id != "XS-301";
    });
}

namespace {

bool unsafe_component(const std::string& name, std::string& why) {
    if (name.empty()) {
        why = "empty entry name";
        return true;
    }
    if (name.find('\0') != std::string::npos) {
        why = "NUL byte in the name";
        return true;
    }
    if (name.front() == '/') {
        why = "absolute path";
        return true;
    }
    if (name.find('\\') != std::string::npos) {
        why = "backslash in the name (zip names use '/')";
        return true;
    }
    if (name.size() >= 2 && name[1] == ':') {
        why = "drive-letter path";
        return true;
    }
    std::size_t pos = 0;
    while (pos <= name.size()) {
        std::size_t next = name.find('/', pos);
        if (next == std::string::npos)
            next = name.size();
        const std::string part = name.substr(pos, next - pos);
        if (part == "..") {
            why = "path traversal ('..')";
            return true;
        }
        if (part == ".") {
            why = "'.' path component";
            return true;
        }
        if (part.empty() && next != name.size()) {
            why = "empty path component";
            return true;
        }
        pos = next + 1;
    }
    return false;
}

/// An entry of the archive as listed: its name, without the trailing '/' of a folder.
struct archive_entry {
    std::string name;
    std::string canonical;
    bool directory = false;
};

/// The layout rules, once the FMI version is known: AR-007/AR-008 (FMI 2.0) or AR-307/AR-308/AR-309
/// (FMI 3.0).
void check_layout(const std::vector<archive_entry>& entries, bool fmi3, sink& out) {
    static const std::set<std::string> top_level2 = {
        "modelDescription.xml", "model.png", "documentation", "sources", "binaries", "resources", "extra"};
    static const std::set<std::string> top_level3 = {"modelDescription.xml",
                                                     "documentation",
                                                     "terminalsAndIcons",
                                                     "sources",
                                                     "binaries",
                                                     "resources",
                                                     "extra"};
    static const std::map<std::string, std::string> platforms2 = {
        {"win32", "x86-windows"},    {"win64", "x86_64-windows"}, {"linux32", "x86-linux"},
        {"linux64", "x86_64-linux"}, {"darwin32", "x86-darwin"},  {"darwin64", "x86_64-darwin"}};
    const auto& top_level = fmi3 ? top_level3 : top_level2;
    const char* layout_rule = fmi3 ? "AR-307" : "AR-007";
    std::set<std::string> warned_top;
    std::set<std::string> warned_platform;
    bool has_sources = false;
    bool has_build_description = false;
    for (const auto& [name, canonical, directory] : entries) {
        const std::string first = canonical.substr(0, canonical.find('/'));
        const bool nested = canonical.find('/') != std::string::npos || directory;
        const bool known = top_level.count(first) != 0 &&
                           (first == "modelDescription.xml" || first == "model.png" ? !nested : nested);
        if (!known && warned_top.insert(first).second)
            out.add(layout_rule, name,
                    fmi3 && first == "model.png"
                        ? "'model.png' is FMI 2.0's icon; FMI 3.0 has terminalsAndIcons/icon.png"
                        : "'" + first + "' is not part of the FMI " + (fmi3 ? "3.0" : "2.0") + " layout");
        has_sources = has_sources || first == "sources";
        has_build_description =
            has_build_description || (canonical == "sources/buildDescription.xml" && !directory);
        if (first != "binaries" || canonical.size() <= 9)
            continue;
        const std::string rest = canonical.substr(9);
        const std::string platform = rest.substr(0, rest.find('/'));
        const bool is_folder = rest.find('/') != std::string::npos || directory;
        if (!is_folder || !warned_platform.insert(platform).second)
            continue;
        if (!fmi3 && platforms2.count(platform) == 0)
            out.add("AR-008", name, "binaries/" + platform + " is not an FMI 2.0 platform folder");
        else if (fmi3 && platforms2.count(platform) != 0)
            out.add("AR-308", name,
                    "binaries/" + platform + " is an FMI 2.0 platform name; FMI 3.0 names it binaries/" +
                        platforms2.at(platform));
        else if (fmi3 && !master::is_fmi3_platform_tuple(platform))
            out.add("AR-308", name,
                    "binaries/" + platform + " is not an FMI 3.0 platform tuple <arch>-<sys>");
    }
    if (fmi3 && has_sources && !has_build_description)
        out.add("AR-309", "sources/", "no sources/buildDescription.xml");
}

struct zip_closer {
    void operator()(zip_t* z) const noexcept { zip_discard(z); }
};

// Lists every entry and reports every problem of names and kinds into `entries` (the safe names);
// true when extraction is safe.
bool check_listing(const fs::path& file, std::vector<archive_entry>& entries, sink& out) {
    int zerr = 0;
    std::unique_ptr<zip_t, zip_closer> archive(zip_open(file.c_str(), ZIP_RDONLY, &zerr));
    if (!archive) {
        zip_error_t ze;
        zip_error_init_with_code(&ze, zerr);
        std::string why = zip_error_strerror(&ze);
        zip_error_fini(&ze);
        out.add("AR-001", file.filename().string(), "not a readable zip archive (" + why + ")");
        return false;
    }
    const zip_int64_t count = zip_get_num_entries(archive.get(), 0);
    if (count < 0) {
        out.add("AR-001", file.filename().string(), "cannot count the entries");
        return false;
    }
    bool safe = true;
    bool found_md = false;
    std::set<std::string> seen;
    for (zip_uint64_t i = 0; i < static_cast<zip_uint64_t>(count); ++i) {
        zip_stat_t st;
        zip_stat_init(&st);
        if (zip_stat_index(archive.get(), i, ZIP_FL_ENC_RAW, &st) != 0 || (st.valid & ZIP_STAT_NAME) == 0) {
            out.add("AR-001", "entry #" + std::to_string(i), "unreadable entry header");
            safe = false;
            continue;
        }
        const std::string name = st.name;
        std::string why;
        if (unsafe_component(name, why)) {
            out.add("AR-002", name, why);
            safe = false;
            continue;
        }
        const bool directory = name.back() == '/';
        const std::string canonical = directory ? name.substr(0, name.size() - 1) : name;
        if (!seen.insert(canonical).second) {
            out.add("AR-004", name, "duplicate entry");
            safe = false;
        }
        if ((st.valid & ZIP_STAT_ENCRYPTION_METHOD) != 0 && st.encryption_method != ZIP_EM_NONE) {
            out.add("AR-003", name, "encrypted entry");
            safe = false;
        }
        zip_uint8_t opsys = 0;
        zip_uint32_t attributes = 0;
        if (zip_file_get_external_attributes(archive.get(), i, 0, &opsys, &attributes) == 0 &&
            opsys == ZIP_OPSYS_UNIX) {
            const unsigned mode = (attributes >> 16) & 0170000u;
            if (mode == 0120000u) {
                out.add("AR-003", name, "symbolic link");
                safe = false;
            } else if (mode != 0 && mode != 0100000u && mode != 0040000u) {
                out.add("AR-003", name, "not a regular file or folder");
                safe = false;
            }
        }
        if (!directory && canonical == "modelDescription.xml")
            found_md = true;
        entries.push_back({name, canonical, directory});
    }
    if (!found_md) {
        out.add("AR-005", file.filename().string(), "no modelDescription.xml at the root of the archive");
        safe = false;
    }
    return safe;
}

} // namespace
} // namespace detail

report run_check(const fs::path& fmu_file, const options& opts) {
    report r;
    r.file = fmu_file;
    detail::sink out(r);
    if (opts.schema_dir) {
        std::error_code ec;
        if (!fs::is_regular_file(*opts.schema_dir / "fmi2ModelDescription.xsd", ec) &&
            !fs::is_regular_file(*opts.schema_dir / "fmi3ModelDescription.xsd", ec))
            throw master::error(master::errc::usage,
                                "--schema: " + opts.schema_dir->string() +
                                    " has no fmi2ModelDescription.xsd or fmi3ModelDescription.xsd");
    }
    std::error_code ec;
    if (!fs::is_regular_file(fmu_file, ec)) {
        out.add("AR-001", fmu_file.filename().string(), "no such file");
        return r;
    }
    std::vector<detail::archive_entry> entries;
    if (!detail::check_listing(fmu_file, entries, out)) {
        out.note("layout, model description, binary and run stages skipped: the archive cannot be extracted "
                 "safely");
        return r;
    }
    std::unique_ptr<master::extracted_archive> archive;
    try {
        archive = std::make_unique<master::extracted_archive>(fmu_file, "modelDescription.xml");
    } catch (const master::error& e) {
        out.add("AR-006", "", e.what());
        out.note("layout, model description, binary and run stages skipped: the archive does not extract");
        return r;
    }
    // The FMI version, and with it the rule family, is known once the description is read; the
    // layout rules come after it.
    const auto md = detail::check_model_description(archive->root() / "modelDescription.xml",
                                                    "modelDescription.xml", opts, out);
    r.fmi3 = md.fmi3;
    detail::check_layout(entries, md.fmi3, out);
    if (opts.stop_time) {
        const double start = md.md.experiment.start_time.value_or(0.0);
        if (!(*opts.stop_time > start))
            throw master::error(master::errc::usage, "--stop-time " + master::format_real(*opts.stop_time) +
                                                         " is not after the experiment's start time " +
                                                         master::format_real(start));
    }
    if (!opts.load_binary) {
        out.note("binary and run stages skipped: not requested");
        return r;
    }
    if (!md.usable) {
        out.note("binary and run stages skipped: no usable <CoSimulation> modelIdentifier");
        return r;
    }
    // The FMU's code runs only when its description is sound: a master would refuse it anyway.
    const bool run = !out.any_blocking_error();
    if (md.fmi3)
        detail::check_binary_and_run3(archive->root(), fmu_file, md, run, opts, out);
    else
        detail::check_binary_and_run(archive->root(), md.md, run, opts, out);
    return r;
}

} // namespace flm::check
