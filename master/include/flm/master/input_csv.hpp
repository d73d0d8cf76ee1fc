#pragma once
/// @file
/// Input signals for `simulate --input-file` and `run --input-file`: a CSV with a `time` column and
/// one column per input (`variable` for simulate, `instance.variable` for run).
///
/// Rows are sorted by non-decreasing time; a time given twice is a jump (the row before holds up to
/// that time, the later row from it on, as the FMI cross-check rules read input files). At a
/// communication point t:
///  * Real inputs are interpolated linearly between the last row at or before t and the next one
///    (interpolation::linear, the default, as FMPy, fmusim and the cross-check rules do), or take
///    the last row at or before t (interpolation::hold: a zero-order hold);
///  * Integer, Enumeration, Boolean and String inputs take the last row at or before t (held);
///  * after the last row every input keeps the last row's value; before the first row the inputs
///    keep their start values.
/// A time within 1e-12 (relative, at least absolute 1e-12) of a row's time counts as that row's.
/// Blank lines and lines starting with '#' are skipped; fields may be quoted with ""; a UTF-8 byte
/// order mark at the start is skipped.

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "flm/master/model_description.hpp"
#include "flm/master/slave.hpp"
#include "flm/master/system.hpp"

namespace flm::master {

struct input_table {
    std::filesystem::path file;
    std::vector<std::string> names; ///< columns after `time`
    std::vector<double> times;
    std::vector<std::vector<std::string>> cells; ///< per row, per name
    std::vector<long> lines;                     ///< line of each row
};

/// Reads the CSV (a regular file: folders and FIFOs get their own message). Throws
/// error(bad_input_file) naming file and line.
input_table read_input_csv(const std::filesystem::path& file);

enum class interpolation { linear, hold };
/// "linear" or "hold"; nullopt for anything else.
std::optional<interpolation> parse_interpolation(std::string_view text);

/// The table bound to inputs, with typed values.
class input_schedule {
public:
    /// One FMU (`simulate`): every column must name an input of `md`, and every cell must parse as
    /// its type. Its instance is instance 0. Throws error(bad_input_file) naming file, line and column.
    input_schedule(const input_table& table, const model_description& md,
                   interpolation mode = interpolation::linear);
    /// A system (`run`): every column must name an input `instance.variable` of `sys` that no
    /// connection feeds. Throws error(bad_input_file) naming file, line and column.
    input_schedule(const input_table& table, const system_structure& sys,
                   interpolation mode = interpolation::linear);

    /// Sets the inputs of the only instance at time `t` (one FMU).
    void apply(slave& s, double t);
    /// Sets the inputs at time `t`; `slaves[i]` is instance i. An instance is set only when one of
    /// its values changed since the last call.
    void apply(std::span<slave* const> slaves, double t);

private:
    struct column {
        std::size_t instance = 0;
        std::size_t variable = 0;
        bool real = false;
    };
    /// The columns of one instance: one set call.
    struct group {
        std::size_t instance = 0;
        std::size_t first = 0; ///< first column in columns_
        std::vector<std::size_t> indices;
        std::vector<value> values;
        std::vector<value> last;
        bool applied = false;
    };
    void bind(const input_table& table, const std::vector<column>& columns,
              const std::vector<const model_description*>& descriptions);

    interpolation mode_;
    std::vector<column> columns_; ///< grouped by instance
    std::vector<double> times_;
    std::vector<std::vector<value>> rows_; ///< per row, per column of columns_
    std::vector<group> groups_;
};

} // namespace flm::master
