// Parsing of --vary and --shard, run counts and each run's values (formulas in sweep_definition.hpp).
#include "flm/sweep/sweep_definition.hpp"

#include <cmath>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "flm/sweep/sampling.hpp"

namespace flm::sweep {

using master::errc;
using master::error;

namespace {

std::vector<std::string> split(std::string_view text, char sep) {
    std::vector<std::string> out(1);
    for (const char c : text) {
        if (c == sep)
            out.emplace_back();
        else
            out.back() += c;
    }
    return out;
}

double number(const std::string& field, std::string_view whole, const char* what) {
    const auto x = master::parse_real(field);
    if (!x || !std::isfinite(*x))
        throw error(errc::usage, "--vary '" + std::string(whole) + "': " + what + " '" + field +
                                     "' is not a finite number");
    return *x;
}

std::size_t whole_count(const std::string& field, std::string_view whole) {
    const auto x = master::parse_real(field);
    if (!x || *x != std::floor(*x) || *x < 1.0 || *x > static_cast<double>(max_runs))
        throw error(errc::usage, "--vary '" + std::string(whole) + "': COUNT '" + field +
                                     "' must be a whole number from 1 to " + std::to_string(max_runs));
    return static_cast<std::size_t>(*x);
}

} // namespace

std::vector<std::string> split_names(std::string_view text) {
    std::vector<std::string> out(1);
    int depth = 0;
    for (const char c : text) {
        if (c == '[')
            ++depth;
        else if (c == ']' && depth > 0)
            --depth;
        if (c == ',' && depth == 0)
            out.emplace_back();
        else
            out.back() += c;
    }
    return out;
}

vary_spec parse_vary(std::string_view text, sweep_mode mode) {
    const std::string whole(text);
    const auto eq = text.rfind('=');
    const char* form = mode == sweep_mode::grid ? "inst.var=START:STOP:COUNT" : "inst.var=LO:HI";
    if (eq == std::string_view::npos || eq == 0)
        throw error(errc::usage, "--vary '" + whole + "': expected " + form);
    vary_spec v;
    v.text = whole;
    for (const auto& name : split_names(text.substr(0, eq))) {
        const auto t = master::trim(name);
        const auto dot = t.find('.');
        if (t.empty() || dot == std::string_view::npos || dot == 0 || dot + 1 == t.size())
            throw error(errc::usage, "--vary '" + whole + "': '" + std::string(t) +
                                         "' is not instance.variable (expected " + form + ")");
        v.targets.push_back(master::variable_id::parse(t));
    }
    const auto fields = split(text.substr(eq + 1), ':');
    if (mode == sweep_mode::grid) {
        if (fields.size() != 3)
            throw error(errc::usage, "--vary '" + whole + "': expected " + form +
                                         (fields.size() == 2 ? " (LO:HI ranges need --samples)" : ""));
        v.start = number(fields[0], whole, "START");
        v.stop = number(fields[1], whole, "STOP");
        v.count = whole_count(fields[2], whole);
        if (v.count == 1 && v.start != v.stop)
            throw error(errc::usage,
                        "--vary '" + whole + "': COUNT 1 is a single point, so START and STOP must be equal");
    } else {
        if (fields.size() != 2)
            throw error(errc::usage,
                        "--vary '" + whole + "': expected " + form + " with --samples" +
                            (fields.size() == 3 ? " (START:STOP:COUNT is a grid; drop --samples)" : ""));
        v.start = number(fields[0], whole, "LO");
        v.stop = number(fields[1], whole, "HI");
        if (!(v.start < v.stop))
            throw error(errc::usage, "--vary '" + whole + "': LO must be less than HI");
    }
    return v;
}

double grid_value(const vary_spec& v, std::size_t i) {
    if (v.count <= 1)
        return v.start;
    const double n = static_cast<double>(v.count - 1);
    const double k = static_cast<double>(i);
    // Weighted form, not START + i*step: both ends exact, and decimal grids such as 0.3:1.2:91 land on
    // the nearest double of each decimal value more often than with an accumulated or multiplied step.
    return (v.start * (n - k) + v.stop * k) / n;
}

std::size_t sweep_definition::run_count() const {
    if (varies.empty())
        throw error(errc::usage, "no --vary given");
    if (mode == sweep_mode::samples) {
        if (samples < 1 || samples > max_runs)
            throw error(errc::usage,
                        "--samples must be a whole number from 1 to " + std::to_string(max_runs));
        return static_cast<std::size_t>(samples);
    }
    std::size_t n = 1;
    for (const auto& v : varies) {
        if (v.count > max_runs / n)
            throw error(errc::usage, "the grid has more than " + std::to_string(max_runs) + " runs");
        n *= v.count;
    }
    return n;
}

std::vector<double> sweep_definition::axis_values(std::size_t run_index) const {
    std::vector<double> out(varies.size());
    if (mode == sweep_mode::samples) {
        for (std::size_t j = 0; j < varies.size(); ++j) {
            const double u = sample_unit(seed, run_index, j, varies.size());
            out[j] = varies[j].start + (varies[j].stop - varies[j].start) * u;
        }
        return out;
    }
    std::size_t rest = run_index;
    for (std::size_t j = varies.size(); j-- > 0;) { // the last --vary changes fastest
        out[j] = grid_value(varies[j], rest % varies[j].count);
        rest /= varies[j].count;
    }
    return out;
}

std::vector<std::string> sweep_definition::columns() const {
    std::vector<std::string> out;
    for (const auto& v : varies)
        for (const auto& t : v.targets)
            out.push_back(t.str());
    return out;
}

std::vector<double> sweep_definition::column_values(std::size_t run_index) const {
    const auto axis = axis_values(run_index);
    std::vector<double> out;
    for (std::size_t j = 0; j < varies.size(); ++j)
        out.insert(out.end(), varies[j].targets.size(), axis[j]);
    return out;
}

shard parse_shard(std::string_view text) {
    const auto parts = split(text, '/');
    const std::string whole(text);
    if (parts.size() == 2) {
        const auto i = master::parse_real(parts[0]);
        const auto n = master::parse_real(parts[1]);
        if (i && n && *i == std::floor(*i) && *n == std::floor(*n) && *i >= 1.0 && *i <= *n &&
            *n <= static_cast<double>(max_runs))
            return {static_cast<std::size_t>(*i), static_cast<std::size_t>(*n)};
    }
    throw error(errc::usage, "--shard '" + whole + "': expected i/n with 1 <= i <= n (1-based)");
}

std::size_t shard_run_count(std::size_t total, const shard& s) noexcept {
    return total >= s.index ? (total - s.index) / s.count + 1 : 0;
}

} // namespace flm::sweep
