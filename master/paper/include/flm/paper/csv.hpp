#pragma once
// Minimal CSV helpers (RFC 4180 quoting, one record per line) for metrics.csv and paper_values.csv.

#include <string>
#include <string_view>
#include <vector>

namespace flm::paper {

/// Splits one record into fields; "..." fields may contain commas and "" for a quote. A trailing '\r'
/// is dropped. Throws std::invalid_argument on an unterminated quote or text after a closing quote.
[[nodiscard]] std::vector<std::string> split_csv_line(std::string_view line);

/// The field as written to CSV: unchanged, or quoted if it contains a comma, quote, CR or LF.
[[nodiscard]] std::string csv_quote(std::string_view field);

} // namespace flm::paper
