#include "flm/cli/arguments.hpp"

#include <cmath>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"

namespace flm::cosim_app {

using flm::master::errc;
using flm::master::error;

std::optional<std::string> parsed_args::text(const std::string& name) const {
    auto it = values.find(name);
    if (it == values.end() || it->second.empty())
        return std::nullopt;
    return it->second.back();
}

std::optional<double> parsed_args::real(const std::string& name) const {
    auto t = text(name);
    if (!t)
        return std::nullopt;
    auto x = flm::master::parse_real(*t);
    if (!x || !std::isfinite(*x))
        throw error(errc::usage, "--" + name + ": '" + *t + "' is not a finite number");
    return x;
}

const std::vector<std::string>& parsed_args::all(const std::string& name) const {
    static const std::vector<std::string> none;
    auto it = values.find(name);
    return it == values.end() ? none : it->second;
}

parsed_args parse_args(const std::vector<std::string>& args, const std::vector<option_spec>& specs) {
    parsed_args out;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--help" || a == "-h") {
            out.help = true;
            continue;
        }
        if (a.size() < 3 || a.compare(0, 2, "--") != 0) {
            if (!a.empty() && a.front() == '-' && a != "-")
                throw error(errc::usage, "unknown option '" + a + "'");
            out.positional.push_back(a);
            continue;
        }
        std::string name = a.substr(2);
        std::optional<std::string> inline_value;
        if (auto eq = name.find('='); eq != std::string::npos) {
            inline_value = name.substr(eq + 1);
            name = name.substr(0, eq);
        }
        const option_spec* spec = nullptr;
        for (const auto& s : specs)
            if (name == s.name)
                spec = &s;
        if (spec == nullptr)
            throw error(errc::usage, "unknown option '--" + name + "'");
        if (!spec->repeatable && out.values.count(name) != 0)
            throw error(errc::usage, "--" + name + " given twice");
        auto& slot = out.values[name];
        if (spec->value == nullptr) {
            if (inline_value)
                throw error(errc::usage, "--" + name + " takes no value");
            continue;
        }
        if (inline_value) {
            slot.push_back(*inline_value);
        } else {
            if (i + 1 >= args.size())
                throw error(errc::usage, "--" + name + " needs a value (" + spec->value + ")");
            slot.push_back(args[++i]);
        }
    }
    return out;
}

std::string help_text(const std::string& usage, const std::string& description,
                      const std::vector<option_spec>& specs) {
    std::string out = "usage: " + usage + "\n\n" + description + "\n\noptions:\n";
    for (const auto& s : specs) {
        std::string left =
            std::string("  --") + s.name + (s.value != nullptr ? std::string(" ") + s.value : "");
        if (left.size() < 32)
            left.resize(32, ' ');
        else
            left.append("\n").append(32, ' ');
        out += left + s.help + (s.repeatable ? " (repeatable)" : "") + "\n";
    }
    out += "  --help                        show this help\n";
    return out;
}

} // namespace flm::cosim_app
