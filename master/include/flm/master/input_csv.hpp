#pragma once
// Input signals for `simulate --input-file`: a CSV with a `time` column and one column per input.
//
// Rows are sorted by non-decreasing time. At a communication point t the row with the largest
// time <= t applies (held constant until the next row: zero-order hold, as fmusim does for
// discrete inputs); before the first row the inputs keep their start values. Blank lines and lines
// starting with '#' are skipped; fields may be quoted with "".

#include <filesystem>
#include <string>
#include <vector>

#include "flm/master/model_description.hpp"
#include "flm/master/slave.hpp"

namespace flm::master {

struct input_table {
    std::filesystem::path file;
    std::vector<std::string> names; ///< columns after `time`
    std::vector<double> times;
    std::vector<std::vector<std::string>> cells; ///< per row, per name
    std::vector<long> lines;                     ///< line of each row
};

/// Reads the CSV. Throws error(bad_input_file) naming file and line.
input_table read_input_csv(const std::filesystem::path& file);

/// The table bound to one FMU's inputs, with typed values.
class input_schedule {
public:
    /// Every column must name an input of `md`, and every cell must parse as its type.
    /// Throws error(bad_input_file) naming file, line and column.
    input_schedule(const input_table& table, const model_description& md);
    /// Sets the inputs from the row that applies at `t` (nothing before the first row).
    void apply(slave& s, double t);

private:
    std::vector<std::size_t> indices_;
    std::vector<double> times_;
    std::vector<std::vector<value>> rows_;
    std::ptrdiff_t applied_ = -1;
};

} // namespace flm::master
