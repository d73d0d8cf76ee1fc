// flm-crosscheck-inputs: writes a cross-check `<model>_in.csv` from signal formulas.
//
//   flm-crosscheck-inputs --output F --start T0 --stop T1 --hold H --signal NAME=EXPR [--signal ...]
//
// EXPR is a sum of terms joined by '+': const(v), step(t, v) (adds v from t on) and
// sine(amplitude, frequency_hz, t_on, t_off) (amplitude sin(2 pi f (t - t_on)) on [t_on, t_off)).
// Every signal is sampled at t0 + k H and HELD until the next sample, and written as a staircase:
// at each change two rows with the same time (old value, then new value). Read with the
// cross-check rule (linear interpolation between rows, the later row at a repeated time) or with
// flm-cosim's rule (the last row with time <= t) the signal is the same at every instant, and a
// master stepping on any grid that contains the change points feeds the FMU exactly this signal.
// Step and sine switching times must lie on the hold grid and before the stop time; the last
// held value extends to the stop time inclusive.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace {

struct usage_error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct term {
    enum class kind { constant, step, sine } what = kind::constant;
    double value = 0.0;     ///< constant value, step height or sine amplitude
    double frequency = 0.0; ///< Hz (sine)
    long k_on = 0;          ///< first hold sample where the term is active (step, sine)
    long k_off = -1;        ///< first sample where a sine is off again
};

struct signal {
    std::string name;
    std::vector<term> terms;
};

struct grid {
    double t0 = 0.0;
    double hold = 0.0;
    long samples = 0; ///< K: t0 + K hold = stop time

    [[nodiscard]] double time(long k) const { return t0 + static_cast<double>(k) * hold; }
    /// Index of a switching time, which must lie on the grid strictly before the stop time.
    [[nodiscard]] long index_of(double t, const std::string& what) const {
        const double x = (t - t0) / hold;
        const double k = std::round(x);
        if (!std::isfinite(x) || std::fabs(x - k) > 1e-9 * std::max(1.0, std::fabs(x)))
            throw usage_error(what + ": time " + std::to_string(t) + " is not on the hold grid");
        if (k < 0 || k >= static_cast<double>(samples))
            throw usage_error(what + ": time " + std::to_string(t) + " is outside [start, stop)");
        return static_cast<long>(k);
    }
};

double parse_number(std::string_view text, const std::string& what) {
    while (!text.empty() && text.front() == ' ')
        text.remove_prefix(1);
    while (!text.empty() && text.back() == ' ')
        text.remove_suffix(1);
    double x = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
    if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(x))
        throw usage_error(what + ": '" + std::string(text) + "' is not a finite number");
    return x;
}

/// "name(a, b, ...)" -> name and the numbers.
std::pair<std::string, std::vector<double>> parse_call(std::string_view text, const std::string& what) {
    const auto open = text.find('(');
    if (open == std::string_view::npos || text.back() != ')')
        throw usage_error(what + ": term '" + std::string(text) + "' is not name(arguments)");
    std::vector<double> args;
    std::string_view inner = text.substr(open + 1, text.size() - open - 2);
    while (true) {
        const auto comma = inner.find(',');
        args.push_back(parse_number(inner.substr(0, comma), what));
        if (comma == std::string_view::npos)
            break;
        inner.remove_prefix(comma + 1);
    }
    return {std::string(text.substr(0, open)), args};
}

term make_term(std::string_view text, const grid& g, const std::string& what) {
    const auto [name, args] = parse_call(text, what);
    auto expect = [&](std::size_t n) {
        if (args.size() != n)
            throw usage_error(what + ": " + name + " takes " + std::to_string(n) + " arguments");
    };
    term t;
    if (name == "const") {
        expect(1);
        t.value = args[0];
    } else if (name == "step") {
        expect(2);
        t.what = term::kind::step;
        t.k_on = g.index_of(args[0], what);
        t.value = args[1];
    } else if (name == "sine") {
        expect(4);
        t.what = term::kind::sine;
        t.value = args[0];
        t.frequency = args[1];
        t.k_on = g.index_of(args[2], what);
        // t_off may equal the stop time: the sine then runs to the end.
        t.k_off = args[3] >= g.time(g.samples) ? g.samples : g.index_of(args[3], what);
        if (t.k_off <= t.k_on)
            throw usage_error(what + ": sine switches off before it switches on");
    } else {
        throw usage_error(what + ": unknown term '" + name + "' (const, step, sine)");
    }
    return t;
}

signal parse_signal(const std::string& spec, const grid& g) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0)
        throw usage_error("--signal '" + spec + "': expected NAME=EXPR");
    signal s{spec.substr(0, eq), {}};
    const std::string what = "--signal " + s.name;
    // Terms are separated by '+' outside parentheses (a '+' inside may belong to a number).
    std::string_view expr(spec);
    expr.remove_prefix(eq + 1);
    int depth = 0;
    std::size_t begin = 0;
    for (std::size_t i = 0; i <= expr.size(); ++i) {
        if (i < expr.size() && expr[i] == '(')
            ++depth;
        else if (i < expr.size() && expr[i] == ')')
            --depth;
        else if (i == expr.size() || (expr[i] == '+' && depth == 0)) {
            s.terms.push_back(make_term(expr.substr(begin, i - begin), g, what));
            begin = i + 1;
        }
    }
    return s;
}

double value_at(const signal& s, long k, const grid& g) {
    double v = 0.0;
    for (const auto& t : s.terms) {
        switch (t.what) {
        case term::kind::constant:
            v += t.value;
            break;
        case term::kind::step:
            v += k >= t.k_on ? t.value : 0.0;
            break;
        case term::kind::sine:
            if (k >= t.k_on && k < t.k_off)
                v += t.value * std::sin(2.0 * std::numbers::pi * t.frequency *
                                        static_cast<double>(k - t.k_on) * g.hold);
            break;
        }
    }
    return v;
}

std::string shortest(double x) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, r.ptr);
}

std::string time_text(double t) {
    // 12 significant digits: exact for the decimal grids used here, free of k*H round-off noise.
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, t, std::chars_format::general, 12);
    return std::string(buf, r.ptr);
}

void write_row(std::ostream& out, double t, const std::vector<double>& row) {
    out << time_text(t);
    for (double v : row)
        out << ',' << shortest(v);
    out << '\n';
}

int run(const std::vector<std::string>& args) {
    std::optional<std::string> output;
    std::optional<double> start, stop, hold;
    std::vector<std::string> specs;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (i + 1 >= args.size())
            throw usage_error(a + " needs a value");
        const std::string& v = args[++i];
        if (a == "--output")
            output = v;
        else if (a == "--start")
            start = parse_number(v, a);
        else if (a == "--stop")
            stop = parse_number(v, a);
        else if (a == "--hold")
            hold = parse_number(v, a);
        else if (a == "--signal")
            specs.push_back(v);
        else
            throw usage_error("unknown option " + a);
    }
    if (!output || !start || !stop || !hold || specs.empty())
        throw usage_error("--output, --start, --stop, --hold and at least one --signal are required");
    if (!(*stop > *start) || !(*hold > 0.0))
        throw usage_error("need start < stop and hold > 0");
    grid g{*start, *hold, std::lround((*stop - *start) / *hold)};
    if (std::fabs(g.time(g.samples) - *stop) > 1e-9 * std::max(1.0, std::fabs(*stop)))
        throw usage_error("the stop time is not on the hold grid");

    std::vector<signal> signals;
    for (const auto& spec : specs)
        signals.push_back(parse_signal(spec, g));

    const std::string tmp = *output + ".tmp";
    std::ofstream out(tmp, std::ios::binary);
    out << "\"time\"";
    for (const auto& s : signals)
        out << ",\"" << s.name << '"';
    out << '\n';
    auto row_at = [&](long k) {
        std::vector<double> row;
        for (const auto& s : signals)
            row.push_back(value_at(s, k, g));
        return row;
    };
    std::vector<double> held = row_at(0);
    write_row(out, g.time(0), held);
    for (long k = 1; k < g.samples; ++k) {
        std::vector<double> now = row_at(k);
        if (now != held) {
            write_row(out, g.time(k), held);
            write_row(out, g.time(k), now);
            held = std::move(now);
        }
    }
    write_row(out, *stop, held);
    out.close();
    if (!out || std::rename(tmp.c_str(), output->c_str()) != 0) {
        std::cerr << "flm-crosscheck-inputs: cannot write " << *output << "\n";
        return 1;
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    try {
        return run(std::vector<std::string>(argv + 1, argv + argc));
    } catch (const usage_error& e) {
        std::cerr << "flm-crosscheck-inputs: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "flm-crosscheck-inputs: error: " << e.what() << "\n";
        return 1;
    }
}
