#pragma once
// Number formatting and parsing shared by the CSV writer, `info` and the parsers.

#include <optional>
#include <string>
#include <string_view>

namespace flm::master {

/// Shortest decimal text that parses back to exactly `x` (std::to_chars); "nan", "inf", "-inf".
std::string format_real(double x);

/// Parses a whole string as a double (leading/trailing ASCII blanks allowed, leading '+' allowed).
std::optional<double> parse_real(std::string_view text);
/// Parses a whole string as a 32-bit signed integer.
std::optional<int> parse_int(std::string_view text);
/// Parses "true"/"false"/"1"/"0".
std::optional<bool> parse_bool(std::string_view text);

/// Trims ASCII blanks at both ends.
std::string_view trim(std::string_view text);

} // namespace flm::master
