#pragma once
// DIR/sweep.manifest: the sweep's definition next to its sweep.csv, so that `flm-cosim merge` can check
// that shards belong to one sweep. Text, one `key=value` per line in a fixed order (repeated keys such
// as `vary` keep their order); `#` lines are comments. Every key except `shard` and `system` (the path
// as given, which differs between machines) is part of the definition; the system file itself is
// identified by `system_fnv1a64`, a 64-bit FNV-1a hash of its bytes.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace flm::sweep {

inline constexpr std::string_view manifest_format = "flm-cosim-sweep-1";

struct manifest {
    std::vector<std::pair<std::string, std::string>> entries;

    void add(std::string key, std::string value) { entries.emplace_back(std::move(key), std::move(value)); }
    /// The first value of `key`, if any.
    [[nodiscard]] std::optional<std::string> get(std::string_view key) const;
    /// Replaces the first value of `key` (or adds it).
    void put(const std::string& key, const std::string& value);
    /// The entries that define the sweep (all but `shard` and `system`).
    [[nodiscard]] std::vector<std::pair<std::string, std::string>> definition() const;
};

/// The text of a manifest (first line `format=flm-cosim-sweep-1`).
[[nodiscard]] std::string format_manifest(const manifest& m);

/// Parses a manifest. Throws error(bad_input_file) "file:line: problem" on a line without '=', a value with
/// a newline, or a first entry that is not the expected format.
[[nodiscard]] manifest parse_manifest(std::string_view text, const std::string& file);

/// 64-bit FNV-1a of `bytes`, as 16 lower-case hex digits.
[[nodiscard]] std::string fnv1a64_hex(std::string_view bytes);

} // namespace flm::sweep
