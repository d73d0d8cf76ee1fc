#pragma once
// DIR/sweep.csv: `run_index`, one column per varied `instance.variable`, then the metrics columns of the
// paper's metrics.csv that apply to one run (flm::paper::compute_run_metrics). Numbers in the shortest
// round-trip form (so that `flm-cosim merge` can recompute RI exactly); "nan" = not settled; empty = not
// applicable (dist_* without a disturbance; RI without a nominal run). A failed run has every metrics
// field empty and appears only in sweep.partial.csv.
//
// RI (Eq. 19) = |RMSE_nominal - RMSE| / RMSE_nominal against the one nominal run named by --nominal
// (0 for the nominal run itself).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flm/paper/metrics.hpp"

namespace flm::sweep {

/// The metrics columns, in this order (names as in metrics.csv).
inline constexpr std::string_view metrics_columns =
    "Tr_s,Ts_s,OS_pct,ess_rad,RMSE_rad,RI,vib_p2p_rad,vib_stable_s,dist_max_deflection_rad,dist_resettle_s,"
    "dist_max_alpha_rad,dist_alpha_stable_s,V_peak_V";

/// One run's line.
struct sweep_row {
    std::size_t run_index = 0;
    std::vector<double> values;                ///< one per value column
    std::optional<paper::run_metrics> metrics; ///< empty: the run failed
    std::string failure;                       ///< why it failed
};

/// The header line (no newline); value columns quoted when they need it.
[[nodiscard]] std::string sweep_header(const std::vector<std::string>& value_columns);

/// One line (no newline).
[[nodiscard]] std::string format_sweep_row(const sweep_row& row);

/// A number as sweep.csv writes it: shortest round trip, "-0" written as "0".
[[nodiscard]] std::string format_metric(double x);

/// RI field against the nominal RMSE, or "" when it is undefined (nominal RMSE not > 0).
[[nodiscard]] std::string ri_field(double rmse_nominal, double rmse);

/// Sets RI of every successful row against the row whose run_index is `nominal` (when that row is present
/// and succeeded; otherwise RI stays empty).
void fill_ri(std::vector<sweep_row>& rows, std::optional<std::size_t> nominal);

/// A sweep.csv read back as text: header fields and the rows' fields.
struct sweep_text {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    std::vector<long> lines; ///< line number of each row
};

/// Parses sweep.csv text. Throws error(bad_input_file) "file:line: problem" on a bad record, a row with the
/// wrong number of fields, a header without `run_index` first, or a `#` line (a partial result).
[[nodiscard]] sweep_text parse_sweep_csv(std::string_view text, const std::string& file);

/// Writes `text` to `<file>.tmp-<pid>` and renames it to `file`. Throws error(io_error).
void write_file_atomically(const std::filesystem::path& file, std::string_view text);

/// Reads a whole file. Throws error(bad_input_file) naming it.
[[nodiscard]] std::string read_whole_file(const std::filesystem::path& file);

} // namespace flm::sweep
