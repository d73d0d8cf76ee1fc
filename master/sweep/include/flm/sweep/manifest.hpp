#pragma once
// DIR/sweep.manifest: the sweep's definition next to its sweep.csv, so that `flm-cosim merge` can check
// that shards belong to one sweep. Text, one `key=value` per line in a fixed order (repeated keys such
// as `vary` keep their order); `#` lines are comments. Every key except `shard`, `save_series` and
// `system` (the path as given, which differs between machines) is part of the definition; the system
// file itself is identified by `system_fnv1a64`, a 64-bit FNV-1a hash of its bytes. `--resume` also
// needs the same shard and save_series. Format 2 added the status column of sweep.csv and the
// divergence bound.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "flm/sweep/sweep_definition.hpp"

namespace flm::sweep {

inline constexpr std::string_view manifest_format = "flm-cosim-sweep-2";

struct manifest {
    std::vector<std::pair<std::string, std::string>> entries;

    void add(std::string key, std::string value) { entries.emplace_back(std::move(key), std::move(value)); }
    /// The first value of `key`, if any.
    [[nodiscard]] std::optional<std::string> get(std::string_view key) const;
    /// Replaces the first value of `key` (or adds it).
    void put(const std::string& key, const std::string& value);
    /// The entries that define the sweep (all but `shard`, `save_series` and `system`).
    [[nodiscard]] std::vector<std::pair<std::string, std::string>> definition() const;
};

/// The text of a manifest (first line `format=flm-cosim-sweep-2`).
[[nodiscard]] std::string format_manifest(const manifest& m);

/// Parses a manifest. Throws error(bad_input_file) "file:line: problem" on a line without '=', a value with
/// a newline, or a first entry that is not the expected format.
[[nodiscard]] manifest parse_manifest(std::string_view text, const std::string& file);

/// The first difference between two definitions, as "'key=value' where the other has 'key=value'", or
/// nothing when they are equal.
[[nodiscard]] std::optional<std::string> definition_difference(const manifest& ours, const manifest& theirs);

/// The sweep a manifest defines, read back (merge and --resume re-derive every run's values from it).
struct manifest_sweep {
    sweep_definition definition;
    std::size_t runs = 0;
    shard holder{};                     ///< `shard`
    std::optional<std::size_t> nominal; ///< `nominal`, when given
};

/// Reads mode, vary, samples, seed, runs, nominal and shard. Throws error(bad_input_file) "file: problem"
/// for a missing or malformed entry, or a run count that does not fit the vary entries.
[[nodiscard]] manifest_sweep read_manifest_sweep(const manifest& m, const std::string& file);

/// 64-bit FNV-1a of `bytes`, as 16 lower-case hex digits.
[[nodiscard]] std::string fnv1a64_hex(std::string_view bytes);

} // namespace flm::sweep
