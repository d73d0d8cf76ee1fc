#include "flm/master/number_format.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace flm::master {

char* format_real_to(char* out, double x) noexcept {
    if (!std::isfinite(x)) [[unlikely]] {
        const char* text = std::isnan(x) ? "nan" : x < 0 ? "-inf" : "inf";
        while (*text != '\0')
            *out++ = *text++;
        return out;
    }
    // Cannot fail with max_real_chars bytes (std::to_chars's shortest form of a double is at most 24).
    return std::to_chars(out, out + max_real_chars, x).ptr;
}

std::string format_real(double x) {
    char buf[max_real_chars];
    return std::string(buf, format_real_to(buf, x));
}

char* format_float32_to(char* out, float x) noexcept {
    if (!std::isfinite(x)) [[unlikely]]
        return format_real_to(out, static_cast<double>(x));
    return std::to_chars(out, out + max_real_chars, x).ptr; // at most 15 characters
}

std::string format_float32(float x) {
    char buf[max_real_chars];
    return std::string(buf, format_float32_to(buf, x));
}

char* format_hex_to(char* out, std::span<const std::uint8_t> bytes) noexcept {
    static constexpr char digits[] = "0123456789abcdef";
    for (const std::uint8_t byte : bytes) {
        *out++ = digits[byte >> 4];
        *out++ = digits[byte & 0xf];
    }
    return out;
}

namespace {

/// `text` without blanks and a leading '+', or empty.
std::string_view number_text(std::string_view text) {
    text = trim(text);
    if (!text.empty() && text.front() == '+')
        text.remove_prefix(1);
    return text;
}

template <class T> std::optional<T> parse_whole(std::string_view text) {
    text = number_text(text);
    if (text.empty())
        return std::nullopt;
    T value{};
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc{} || end != text.data() + text.size())
        return std::nullopt;
    return value;
}

} // namespace

std::optional<float> parse_float(std::string_view text) {
    const std::string_view t = number_text(text);
    if (t == "inf" || t == "INF")
        return HUGE_VALF;
    if (t == "-inf" || t == "-INF")
        return -HUGE_VALF;
    return parse_whole<float>(text);
}

std::optional<std::int64_t> parse_int64(std::string_view text) {
    return parse_whole<std::int64_t>(text);
}

std::optional<std::uint64_t> parse_uint64(std::string_view text) {
    return parse_whole<std::uint64_t>(text);
}

std::string_view trim(std::string_view text) {
    auto blank = [](char c) {
        return c == ' ' || c == '\t' || c == '\n' || c == '\r';
    };
    while (!text.empty() && blank(text.front()))
        text.remove_prefix(1);
    while (!text.empty() && blank(text.back()))
        text.remove_suffix(1);
    return text;
}

std::optional<double> parse_real(std::string_view text) {
    text = trim(text);
    if (!text.empty() && text.front() == '+')
        text.remove_prefix(1);
    if (text.empty())
        return std::nullopt;
    if (text == "inf" || text == "INF")
        return HUGE_VAL;
    if (text == "-inf" || text == "-INF")
        return -HUGE_VAL;
    double value = 0.0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc{} || end != text.data() + text.size())
        return std::nullopt;
    return value;
}

std::optional<int> parse_int(std::string_view text) {
    text = trim(text);
    if (!text.empty() && text.front() == '+')
        text.remove_prefix(1);
    if (text.empty())
        return std::nullopt;
    int value = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc{} || end != text.data() + text.size())
        return std::nullopt;
    return value;
}

std::optional<bool> parse_bool(std::string_view text) {
    text = trim(text);
    if (text == "true" || text == "1")
        return true;
    if (text == "false" || text == "0")
        return false;
    return std::nullopt;
}

} // namespace flm::master
