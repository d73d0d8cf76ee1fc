#pragma once
// The CSV writer alone: rows of time and one Real (the most common recording) fed to
// master::csv_writer::sample, as fixed_step_algorithm does, written to a file.

#include <filesystem>

namespace flm::bench {

struct csv_rows_result {
    long long rows = 0;
    double cpu_ns_per_row = 0.0;  ///< CPU time of this thread per row
    double wall_ns_per_row = 0.0; ///< wall time per row
};

/// Writes `rows` rows of (t = k h, x = 0.999^k) to `file` and times the sample() calls, which
/// include the write(2) of every full buffer; the last flush, fsync and rename (once per file) are
/// not in the figure. Throws master::error(io_error) when the file cannot be written.
csv_rows_result measure_csv_rows(const std::filesystem::path& file, long long rows);

/// The floor for the same rows and file: std::to_chars of both numbers straight into a 64 KiB
/// buffer and one write(2) per full buffer, nothing else (no observer interface, no checks). What the
/// CSV writer costs above it is its own.
csv_rows_result measure_format_floor(const std::filesystem::path& file, long long rows);

} // namespace flm::bench
