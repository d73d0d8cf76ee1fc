#pragma once
// A small command-line parser: `--name value`, `--name=value`, flags, repeatable options.

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace flm::cosim_app {

struct option_spec {
    const char* name = nullptr;  ///< without "--"
    const char* value = nullptr; ///< metavariable, or nullptr for a flag
    const char* help = nullptr;
    bool repeatable = false;
};

struct parsed_args {
    std::vector<std::string> positional;
    std::map<std::string, std::vector<std::string>> values;
    bool help = false;

    bool flag(const std::string& name) const { return values.count(name) != 0; }
    std::optional<std::string> text(const std::string& name) const;
    /// Throws error(usage) when the value is not a finite number.
    std::optional<double> real(const std::string& name) const;
    const std::vector<std::string>& all(const std::string& name) const;
};

/// Parses `args` against `specs`. Throws error(usage) for unknown options, missing values,
/// repeated non-repeatable options. "--help"/"-h" sets help.
parsed_args parse_args(const std::vector<std::string>& args, const std::vector<option_spec>& specs);

/// Help text: "usage: <usage>\n\n<description>\n\noptions:\n  --x VALUE  help\n".
std::string help_text(const std::string& usage, const std::string& description,
                      const std::vector<option_spec>& specs);

} // namespace flm::cosim_app
