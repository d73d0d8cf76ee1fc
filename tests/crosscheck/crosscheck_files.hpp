#pragma once
// Strict readers of the FMI cross-check files (FMI-CROSS-CHECK-RULES.md, 9.1.4 and Appendix B),
// written for the tests independently of flm-cosim's own CSV reader: any departure from the
// rules is an exception naming the file, the line and the problem.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace flm::crosscheck {

/// Appendix B: "A CSV file must not be larger than 1 Megabyte" (FMPy's validator: 10^6 bytes).
inline constexpr std::uintmax_t max_csv_bytes = 1000000;

struct csv_table {
    std::vector<std::string> names;           ///< without "time"
    std::vector<double> time;                 ///< first column
    std::vector<std::vector<double>> columns; ///< columns[c][row], one per name
};

/// Reads a cross-check CSV: size below max_csv_bytes; first line the names in double quotes,
/// the first "time", no duplicates; then only data lines (no comments, no blank lines, no units):
/// comma separated without a trailing separator, every cell an unquoted, finite C floating-point
/// literal; time monotonically non-decreasing; at least two rows.
/// @throws std::runtime_error "<file>:<line>: <problem>".
csv_table read_csv(const std::filesystem::path& file);

/// Reads a `_ref.opt`: lines `Name, value`; StartTime, StopTime, StepSize and RelTol required,
/// StartTime < StopTime, 0 <= StepSize <= StopTime - StartTime (FMPy's read_ref_opt_file rule).
/// @throws std::runtime_error naming the file and the problem.
std::map<std::string, double> read_ref_opt(const std::filesystem::path& file);

/// Value of column `c` at time t as the cross-check rules read an input file: linear
/// interpolation between the rows around t; at a time that several rows share (a discontinuity)
/// the last of them; before the first or after the last row, the first or last value.
/// Times within 1e-12 max(1, |t|) of a row count as that row's time.
double input_at(const csv_table& table, std::size_t c, double t);

} // namespace flm::crosscheck
