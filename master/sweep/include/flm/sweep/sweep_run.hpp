#pragma once
// Running a sweep into its folder, streaming: each run's row is written to DIR/sweep.partial.csv as soon
// as every earlier run of the shard has its row (run_index order, through the batch runner's bounded
// reorder buffer), one write per row, fsync'd at checkpoints; the nominal run goes first so that every
// row carries its RI. When every run of the shard is done (ok or diverged) the file is renamed to
// DIR/sweep.csv. Otherwise it stays, ending in `# INCOMPLETE: ...`, with a `# FAILED: run <i>: <why>` line
// after each failed row, and --resume continues it.
//
// SIGINT, SIGTERM or SIGHUP (master::interruption, within a graceful_scope): no new run starts, the
// running ones stop between two steps, every finished row is written, and the partial file ends in
// `# INCOMPLETE: interrupted by SIGTERM: k of n runs done; continue with --resume`.
//
// The folder (--out), checked before any FMU is loaded:
//   fresh      absent or empty (any entry refuses it: an older result must not sit beside a new one);
//   overwrite  sweep.csv, sweep.partial.csv, sweep.manifest, series/ (and temporaries of ours) removed first;
//   resume     holds the sweep.manifest of the same sweep (definition, shard and save_series equal); the
//              complete rows of its sweep.partial.csv are kept, failed, missing and cut-off ones run again,
//              so that the final sweep.csv is the one an uninterrupted sweep writes, byte for byte.

#include <cstddef>
#include <filesystem>
#include <iosfwd>

#include "flm/sweep/sweep_plan.hpp"

namespace flm::sweep {

enum class folder_mode { fresh, overwrite, resume };

/// The first check of --out (before the system is loaded): refuses a non-empty folder in fresh mode, and
/// a folder without sweep.manifest in resume mode (error(usage)).
void check_output_folder(const std::filesystem::path& out, folder_mode mode);

struct sweep_outcome {
    std::size_t runs = 0;          ///< runs of this shard
    std::size_t kept = 0;          ///< rows kept from an interrupted sweep (--resume)
    std::size_t ok = 0;            ///< new rows
    std::size_t diverged = 0;      ///< new rows
    std::size_t failed = 0;        ///< new rows
    std::size_t not_run = 0;       ///< runs without a row (interrupted)
    int signal = 0;                ///< the signal that interrupted the sweep, or 0
    bool complete = false;         ///< DIR/sweep.csv written
    bool already_complete = false; ///< --resume found DIR/sweep.csv of this sweep: nothing run
    double seconds = 0.0;
};

struct sweep_run_options {
    std::filesystem::path out;
    folder_mode mode = folder_mode::fresh;
    std::size_t jobs = 1;
    std::size_t window = 0;           ///< reorder buffer; 0: 16 rows per job, at least 64
    std::ostream* progress = nullptr; ///< one line per run (stderr)
};

/// Prepares the folder (mode), writes DIR/sweep.manifest, and runs the plan. Throws error(usage) for a
/// folder that does not fit the mode, error(bad_input_file) for a sweep.partial.csv that --resume cannot
/// continue (file, line and column named), error(io_error) when a file cannot be written.
[[nodiscard]] sweep_outcome run_sweep(const sweep_plan& plan, const sweep_run_options& options);

} // namespace flm::sweep
