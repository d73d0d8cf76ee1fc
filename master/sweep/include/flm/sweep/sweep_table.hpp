#pragma once
// DIR/sweep.csv: `run_index`, one column per varied `instance.variable`, `status`, then the metric
// columns of the paper's metrics.csv that apply to one run (flm::paper::compute_run_metrics). Numbers in
// the shortest round-trip form (so that `flm-cosim merge` and `--resume` can recompute RI exactly);
// "nan" = not settled; empty = not applicable (dist_* without a disturbance; RI without a nominal run).
//
// status: `ok` (metrics computed), `diverged` (a recorded signal became non-finite or beyond
// --divergence-bound: a result, every metric field empty), `failed` (an FMU error: every metric field
// empty; such a row only appears in sweep.partial.csv, followed by a `# FAILED: run <i>: <why>` line).
//
// RI (Eq. 19) = |RMSE_nominal - RMSE| / RMSE_nominal against the one nominal run named by --nominal
// (0 for the nominal run itself; empty for every row while the nominal run is not ok, and for rows that
// are not ok).
//
// The rules a row must satisfy (checked by check_row, for merge and --resume): exactly the header's
// number of fields; run_index a whole number of the sweep (and of the shard); each varied value equal,
// as text, to the grid or sample value of its run_index; status ok or diverged (failed where allowed);
// with status ok: Tr_s, Ts_s, ess_rad, vib_stable_s a number or nan; OS_pct, RMSE_rad, vib_p2p_rad,
// V_peak_V a number; RI a number or empty; the four dist_* all empty or else dist_max_* numbers and
// dist_resettle_s, dist_alpha_stable_s a number or nan; with another status every metric field empty.
// "A number" is finite and written without blanks.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flm/paper/metrics.hpp"
#include "flm/study/scenario.hpp"
#include "flm/sweep/sweep_definition.hpp"

namespace flm::sweep {

/// A number as sweep.csv writes it: shortest round trip, "-0" written as "0".
[[nodiscard]] std::string format_metric(double x);

/// The columns of a sweep's sweep.csv.
struct sweep_layout {
    std::vector<std::string> value_columns; ///< "inst.var" of each varied variable

    [[nodiscard]] std::size_t status_column() const noexcept { return 1 + value_columns.size(); }
    [[nodiscard]] std::size_t first_metric_column() const noexcept { return 2 + value_columns.size(); }
    [[nodiscard]] std::size_t field_count() const noexcept {
        return 2 + value_columns.size() + paper::metric_column_count;
    }
    [[nodiscard]] std::size_t ri_column() const noexcept { return first_metric_column() + 5; }
    [[nodiscard]] std::size_t rmse_column() const noexcept { return first_metric_column() + 4; }
    /// The header line (no newline); value columns quoted when they need it.
    [[nodiscard]] std::string header() const;
    /// The name of column i.
    [[nodiscard]] std::string column_name(std::size_t i) const;
};

/// One run's line.
struct sweep_row {
    std::size_t run_index = 0;
    std::vector<double> values; ///< one per value column
    study::run_status status = study::run_status::failed;
    std::optional<paper::run_metrics> metrics; ///< present exactly when ok
};

/// One line (no newline). Throws std::invalid_argument for status interrupted (never written).
[[nodiscard]] std::string format_sweep_row(const sweep_row& row);

/// RI of a run against the nominal RMSE: empty unless the nominal RMSE is known and > 0.
[[nodiscard]] std::optional<double> ri_against(std::optional<double> rmse_nominal, double rmse);

/// The fields of a row read back, checked against the sweep's definition.
struct checked_row {
    std::size_t run_index = 0;
    study::run_status status = study::run_status::failed;
    std::optional<double> rmse; ///< RMSE_rad when ok
    std::vector<std::string> fields;
};

/// What check_row checks against.
struct row_rules {
    const sweep_layout* layout = nullptr;
    const sweep_definition* definition = nullptr;
    std::size_t runs = 0;
    shard holder{};            ///< the shard the file belongs to
    bool allow_failed = false; ///< sweep.partial.csv may hold failed rows
};

/// A problem with one field, for "file:line: column NAME: problem" messages.
struct row_problem {
    std::string column; ///< the column's name, or "" for the record as a whole
    std::string problem;
};

/// Checks the fields of one record against the rules of this header's comment. Returns the row, or the
/// first problem found.
[[nodiscard]] std::optional<row_problem> check_row(const std::vector<std::string>& fields,
                                                   const row_rules& rules, checked_row& out);

/// The row's text with its RI field set against `rmse_nominal` (RI empty unless the row is ok and the
/// nominal RMSE known): how merge and --resume write a row read back.
[[nodiscard]] std::string row_text_with_ri(const checked_row& row, const sweep_layout& layout,
                                           std::optional<double> rmse_nominal);

} // namespace flm::sweep
