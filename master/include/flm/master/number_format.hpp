#pragma once
// Number formatting and parsing shared by the CSV writer, `info` and the parsers.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace flm::master {

/// Shortest decimal text that parses back to exactly `x` (std::to_chars); "nan", "inf", "-inf".
std::string format_real(double x);

/// Room that format_real_to needs: the longest shortest form is 24 characters
/// ("-2.2250738585072014e-308").
inline constexpr std::size_t max_real_chars = 32;
/// Writes format_real(x) at `out`, which has at least max_real_chars bytes, and returns the end.
/// No allocation: the CSV writer's hot path.
char* format_real_to(char* out, double x) noexcept;

/// Shortest decimal text that parses back to exactly the float `x` (std::to_chars of a float).
std::string format_float32(float x);
/// Writes format_float32(x) at `out`, which has at least max_real_chars bytes; returns the end.
char* format_float32_to(char* out, float x) noexcept;

/// Writes `bytes` at `out` as lowercase hexadecimal (2 characters a byte, no prefix) and returns the
/// end. No allocation: the CSV writer's hot path.
char* format_hex_to(char* out, std::span<const std::uint8_t> bytes) noexcept;

/// Parses a whole string as a float (the nearest one, as std::from_chars does; as parse_real
/// otherwise); nullopt also for a finite number beyond the float range.
std::optional<float> parse_float(std::string_view text);
/// Parses a whole string as a 64-bit signed integer.
std::optional<std::int64_t> parse_int64(std::string_view text);
/// Parses a whole string as a 64-bit unsigned integer (no sign but '+').
std::optional<std::uint64_t> parse_uint64(std::string_view text);

/// Parses a whole string as a double (leading/trailing ASCII blanks allowed, leading '+' allowed).
std::optional<double> parse_real(std::string_view text);
/// Parses a whole string as a 32-bit signed integer.
std::optional<int> parse_int(std::string_view text);
/// Parses "true"/"false"/"1"/"0".
std::optional<bool> parse_bool(std::string_view text);

/// Trims ASCII blanks at both ends.
std::string_view trim(std::string_view text);

} // namespace flm::master
