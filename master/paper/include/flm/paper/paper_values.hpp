#pragma once
// The paper's printed values of Tables 3-19 (examples/paper/paper_values.csv), loaded strictly.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace flm::paper {

/// Exact header of paper_values.csv.
inline constexpr std::string_view paper_values_header = "table,controller,condition,quantity,value,unit,note";

/// One printed value. `printed` keeps the digits as the paper shows them ("0.00", "23.80"); value is
/// empty for non-numeric entries ("No Stable", "Not stable", "--"), whose text is in note.
struct paper_value {
    int table = 0;          ///< 3..19
    std::string controller; ///< "LQR" or "PD-Hinf"
    std::string condition;  ///< L050, L075, L100, or L050_nodist / L050_dist, ...
    std::string quantity;   ///< metrics.csv column id where one corresponds (Tr_s, RMSE_rad, RI, ...)
    std::optional<double> value;
    std::string printed;
    std::string unit;
    std::string note;
};

/// A parse error; what() is "<file>:<line>: <reason>".
class paper_values_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class paper_values {
public:
    /// Parses CSV text; `source` names the file in messages. Rejects: a header other than
    /// paper_values_header, a row without exactly 7 fields, a blank line, a table not an integer in
    /// 3..19, a controller other than LQR/PD-Hinf, a malformed condition, an empty quantity, a value that
    /// is not entirely a finite number, an empty value without a note, a duplicate key.
    /// @throws paper_values_error
    [[nodiscard]] static paper_values parse(std::string_view text, const std::string& source);

    /// Reads and parses a file. @throws paper_values_error (also when it cannot be read)
    [[nodiscard]] static paper_values load(const std::filesystem::path& file);

    [[nodiscard]] const std::vector<paper_value>& entries() const noexcept { return entries_; }

    /// The entry for the key, or nullptr.
    [[nodiscard]] const paper_value* find(int table, std::string_view controller, std::string_view condition,
                                          std::string_view quantity) const noexcept;

    /// The entry for the key. @throws std::out_of_range naming the key
    [[nodiscard]] const paper_value& at(int table, std::string_view controller, std::string_view condition,
                                        std::string_view quantity) const;

private:
    std::vector<paper_value> entries_;
};

} // namespace flm::paper
