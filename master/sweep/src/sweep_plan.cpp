// The checks of a sweep against its system, before any run.
#include "flm/sweep/sweep_plan.hpp"

#include <algorithm>
#include <cmath>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"

namespace flm::sweep {

using namespace flm::master;

std::string signal_names::str() const {
    std::string s;
    for (std::size_t i = 0; i < roles.size(); ++i)
        s += (i ? "," : "") + roles[i] + "=" + variables[i];
    return s;
}

signal_names parse_signals(std::string_view text) {
    signal_names out;
    std::array<bool, 4> given{};
    for (const auto& item : split_names(text)) {
        if (item.empty())
            continue;
        const auto eq = item.find('=');
        if (eq == std::string::npos)
            throw error(errc::usage, "--signals '" + item + "': expected ROLE=instance.variable");
        const std::string role = item.substr(0, eq);
        const std::string var = item.substr(eq + 1);
        std::size_t k = 0;
        while (k < out.roles.size() && out.roles[k] != role)
            ++k;
        if (k == out.roles.size())
            throw error(errc::usage, "--signals: unknown role '" + role + "' (roles: r, theta, alpha, V_m)");
        if (given[k])
            throw error(errc::usage, "--signals: the role " + role + " is given twice");
        given[k] = true;
        const auto dot = var.find('.');
        if (dot == std::string::npos || dot == 0 || dot + 1 == var.size())
            throw error(errc::usage, "--signals " + role + ": '" + var + "' is not instance.variable");
        out.variables[k] = var;
    }
    return out;
}

value typed_value(const system_structure& sys, const variable_id& id, double x) {
    const auto& v = sys.variable(sys.resolve(id));
    if (v.type == var_type::real)
        return x;
    if (v.type == var_type::integer) {
        if (x != std::floor(x) || std::abs(x) > 2147483647.0)
            throw error(errc::usage,
                        id.str() + " is an Integer: the value " + format_real(x) + " is not whole");
        return static_cast<int>(x);
    }
    throw error(errc::usage, id.str() + ": only Real and Integer variables can be varied");
}

variable_ref resolve_option(const system_structure& sys, const std::string& name, const std::string& option) {
    try {
        return sys.resolve(variable_id::parse(name));
    } catch (const error& e) {
        throw error(errc::usage, option + ": " + e.what());
    }
}

std::vector<variable_id> check_varied(const system_structure& sys, const sweep_definition& def) {
    std::vector<variable_id> targets;
    for (const auto& v : def.varies)
        targets.insert(targets.end(), v.targets.begin(), v.targets.end());
    const auto columns = def.columns();
    for (std::size_t i = 0; i < columns.size(); ++i)
        if (std::find(columns.begin(), columns.begin() + static_cast<std::ptrdiff_t>(i), columns[i]) !=
            columns.begin() + static_cast<std::ptrdiff_t>(i))
            throw error(errc::usage, "--vary: " + columns[i] + " is varied twice");
    for (const auto& v : def.varies) {
        for (const auto& t : v.targets) {
            const auto& var = sys.variable(resolve_option(sys, t.str(), "--vary " + v.text));
            if (def.mode == sweep_mode::samples && var.type != var_type::real)
                throw error(errc::usage, "--vary " + t.str() + ": only Real variables can be sampled");
            // Settable and of a type that takes numbers: one value in a trial copy. A Real takes every
            // value of the axis; an Integer only whole ones, each checked (without the copy: a grid may
            // have 10^8 points).
            system_structure trial = sys;
            const std::size_t n = def.mode == sweep_mode::grid ? v.count : 1;
            try {
                trial.set_parameter(t, typed_value(trial, t, v.start));
                if (var.type == var_type::integer)
                    for (std::size_t i = 0; i < n; ++i) {
                        const double x = grid_value(v, i);
                        if (x != std::floor(x) || std::abs(x) > 2147483647.0)
                            throw error(errc::usage, t.str() + " is an Integer: the value " + format_real(x) +
                                                         " is not whole");
                    }
            } catch (const error& e) {
                throw error(errc::usage, "--vary " + v.text + ": " + e.what());
            }
        }
    }
    return targets;
}

std::array<variable_ref, 4> resolve_signals(const system_structure& sys, const signal_names& names) {
    std::array<variable_ref, 4> out{};
    for (std::size_t k = 0; k < 4; ++k) {
        const std::string option = "--signals " + names.roles[k];
        out[k] = resolve_option(sys, names.variables[k], option);
        if (sys.variable(out[k]).type != var_type::real)
            throw error(errc::usage, option + "=" + names.variables[k] + ": not a Real variable (a " +
                                         to_string(sys.variable(out[k]).type) + ")");
    }
    return out;
}

std::optional<std::array<variable_ref, 2>> resolve_disturbance(const system_structure& sys,
                                                               const std::optional<std::string>& text) {
    if (text && *text == "none")
        return std::nullopt;
    const auto names = split_names(text.value_or("plant.disturbance_angle,plant.disturbance_time"));
    if (names.size() != 2)
        throw error(errc::usage, "--disturbance: expected ANGLE,TIME (two inst.var) or none");
    if (!text) { // the default applies only when the system has both variables
        try {
            (void)sys.resolve(variable_id::parse(names[0]));
            (void)sys.resolve(variable_id::parse(names[1]));
        } catch (const error&) {
            return std::nullopt;
        }
    }
    std::array<variable_ref, 2> out{};
    for (std::size_t k = 0; k < 2; ++k) {
        out[k] = resolve_option(sys, names[k], "--disturbance");
        const auto type = sys.variable(out[k]).type;
        if (type != var_type::real && type != var_type::integer)
            throw error(errc::usage,
                        "--disturbance " + names[k] + ": not a number (a " + to_string(type) + ")");
    }
    return out;
}

namespace {

bool close_to(double x, double wanted) {
    return std::abs(x - wanted) <= 1e-9 * std::max(1.0, std::abs(wanted));
}

// The grid indices of axis `v` whose value is close to `wanted`: a contiguous range, as the grid is
// monotonic, around the index nearest by the formula.
std::pair<std::size_t, std::size_t> matching_range(const vary_spec& v, double wanted) {
    if (v.count == 1)
        return close_to(v.start, wanted) ? std::pair<std::size_t, std::size_t>{0, 1}
                                         : std::pair<std::size_t, std::size_t>{0, 0};
    const double at = (wanted - v.start) / (v.stop - v.start) * static_cast<double>(v.count - 1);
    const double last = static_cast<double>(v.count - 1);
    const auto nearest = static_cast<std::size_t>(std::clamp(std::round(at), 0.0, last));
    std::size_t seed = v.count;
    for (std::size_t i = nearest > 0 ? nearest - 1 : 0; i <= std::min(nearest + 1, v.count - 1); ++i)
        if (close_to(grid_value(v, i), wanted)) {
            seed = i;
            break;
        }
    if (seed == v.count)
        return {0, 0};
    std::size_t lo = seed;
    std::size_t hi = seed + 1;
    while (lo > 0 && close_to(grid_value(v, lo - 1), wanted))
        --lo;
    while (hi < v.count && close_to(grid_value(v, hi), wanted))
        ++hi;
    return {lo, hi};
}

} // namespace

std::size_t resolve_nominal(const std::string& text, const sweep_definition& def, std::size_t runs) {
    if (text.find('=') == std::string::npos) {
        const auto x = parse_real(text);
        if (!x || *x != std::floor(*x) || *x < 0.0 || *x >= static_cast<double>(runs))
            throw error(errc::usage,
                        "--nominal '" + text + "': not a run_index from 0 to " + std::to_string(runs - 1));
        return static_cast<std::size_t>(*x);
    }
    const auto columns = def.columns();
    std::vector<std::pair<std::size_t, double>> wanted; // column, value
    for (const auto& item : split_names(text)) {
        const auto eq = item.rfind('=');
        const auto value = eq == std::string::npos ? std::nullopt : parse_real(item.substr(eq + 1));
        const auto it = std::find(columns.begin(), columns.end(), item.substr(0, eq));
        if (!value || it == columns.end())
            throw error(errc::usage, "--nominal '" + item + "': expected a varied inst.var=value");
        wanted.push_back({static_cast<std::size_t>(it - columns.begin()), *value});
    }
    const auto refuse = [&](bool none) {
        return error(errc::usage, "--nominal '" + text + "': " +
                                      (none ? "no run has these values" : "several runs have these values"));
    };
    if (def.mode == sweep_mode::samples) {
        std::vector<std::size_t> found;
        for (std::size_t i = 0; i < runs && found.size() < 2; ++i) {
            const auto v = def.column_values(i);
            if (std::all_of(wanted.begin(), wanted.end(),
                            [&](const auto& w) { return close_to(v[w.first], w.second); }))
                found.push_back(i);
        }
        if (found.size() != 1)
            throw refuse(found.empty());
        return found.front();
    }
    // A grid: each axis on its own; the run is the mixed-radix number of the axes' indices.
    std::size_t index = 0;
    std::size_t column = 0;
    bool several = false;
    for (const auto& v : def.varies) {
        std::pair<std::size_t, std::size_t> range{0, v.count};
        for (std::size_t k = 0; k < v.targets.size(); ++k, ++column)
            for (const auto& [c, x] : wanted)
                if (c == column) {
                    const auto r = matching_range(v, x);
                    range = {std::max(range.first, r.first), std::min(range.second, r.second)};
                }
        if (range.first >= range.second)
            throw refuse(true);
        several = several || range.second - range.first > 1;
        index = index * v.count + range.first;
    }
    if (several)
        throw refuse(false);
    return index;
}

} // namespace flm::sweep
