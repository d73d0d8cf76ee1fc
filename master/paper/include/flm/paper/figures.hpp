#pragma once
// PNG figures of time series with gnuplot (Debian gnuplot-nox). Each figure's script is written next to
// its PNG (same name, extension .gp, so one figure can be drawn again alone) and gnuplot runs on the
// scripts directly (posix_spawnp, no shell), so paths need no shell quoting; inside a script strings are
// single-quoted with '' for a quote. draw_figures gives many scripts to one gnuplot process (gnuplot's
// start-up is most of a small figure's cost), and splits them over a few processes drawn in parallel.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace flm::paper {

/// One curve: column `column` of CSV file `file` (header line with column names) against the
/// figure's x column, labelled `legend`.
struct figure_series {
    std::filesystem::path file;
    std::string column;
    std::string legend;
};

struct figure_spec {
    std::string title;
    std::string x_label;
    std::string y_label;
    std::string x_column = "time"; ///< looked up in every series' file
    std::vector<figure_series> series;
    int width_px = 900;
    int height_px = 560;
};

struct gnuplot_options {
    std::string executable = "gnuplot"; ///< looked up on PATH if it has no '/'
};

/// The gnuplot script for the spec with resolved 1-based column indices (x, y per series). Terminal:
/// pngcairo if gnuplot has it, else png, else gnuplot exits with status 3. Text is noenhanced.
/// @throws std::invalid_argument if a string contains a control character or the spec is invalid
[[nodiscard]] std::string gnuplot_script(const figure_spec& spec, const std::filesystem::path& png,
                                         const std::vector<std::pair<int, int>>& columns);

/// One figure to draw.
struct figure_job {
    figure_spec spec;
    std::filesystem::path png;
};

/// Writes every figure's script (png with extension .gp) and runs gnuplot on them: `processes` gnuplot
/// processes at most, in parallel, each drawing its consecutive share of the figures.
/// @throws std::invalid_argument for an invalid spec or a column missing from a file's header
/// @throws std::runtime_error if a file cannot be read, gnuplot cannot be started (not installed),
///         exits non-zero (message carries its output) or leaves a PNG missing
void draw_figures(const std::vector<figure_job>& figures, const gnuplot_options& options = {},
                  std::size_t processes = 1);

/// draw_figures of one figure.
void draw_figure(const figure_spec& spec, const std::filesystem::path& png,
                 const gnuplot_options& options = {});

} // namespace flm::paper
