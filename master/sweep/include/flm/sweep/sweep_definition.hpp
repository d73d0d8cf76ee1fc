#pragma once
// What a sweep runs: the --vary options (a grid or random samples), the run count, each run's values,
// and the --shard slices. Pure functions; errors are flm::master::error(usage).
//
// Grid: `--vary inst.var=START:STOP:COUNT`, COUNT points from START to STOP inclusive,
//   value_i = (START * (COUNT - 1 - i) + STOP * i) / (COUNT - 1), i = 0 .. COUNT-1 (both ends exact);
//   COUNT = 1 needs START == STOP. Several --vary make the Cartesian product in nested-loop order: the
//   first --vary is the outermost loop (changes slowest), the last the innermost (changes fastest).
// Samples: `--samples K --seed S` with `--vary inst.var=LO:HI`: K runs, each value drawn uniformly in
//   [LO, HI) by the generator of sampling.hpp.
// Linked variables: `--vary plant.L,controller.L_design=...` gives both variables the same value in
//   every run (one axis / one draw; one CSV column each). Names are split at commas outside [...], so
//   `A_k[1,2]` stays one name.
// Runs are numbered run_index = 0 .. N-1. Shard i/n (1-based) holds the runs with
//   run_index % n == i - 1 (round robin: neighbouring, similarly expensive runs go to different shards).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "flm/master/system.hpp"

namespace flm::sweep {

enum class sweep_mode { grid, samples };

/// One --vary option.
struct vary_spec {
    std::vector<master::variable_id> targets; ///< one variable, or several linked ones
    double start = 0.0;                       ///< grid START, or sample LO
    double stop = 0.0;                        ///< grid STOP, or sample HI
    std::size_t count = 0;                    ///< grid COUNT; 0 for a sample range
    std::string text;                         ///< as given (for the manifest)
};

/// Largest number of runs a sweep may define.
inline constexpr std::size_t max_runs = 100'000'000;

/// Parses one --vary value: "inst.var[,inst.var...]=START:STOP:COUNT" (grid) or "...=LO:HI" (samples).
/// Throws error(usage) naming the text for any other form, COUNT not a whole number in [1, max_runs],
/// COUNT = 1 with START != STOP, LO >= HI, non-finite numbers, a name without an instance.
[[nodiscard]] vary_spec parse_vary(std::string_view text, sweep_mode mode);

/// Point i of a grid axis (formula above).
[[nodiscard]] double grid_value(const vary_spec& v, std::size_t i);

struct sweep_definition {
    sweep_mode mode = sweep_mode::grid;
    std::vector<vary_spec> varies;
    std::uint64_t samples = 0; ///< K (samples mode)
    std::uint64_t seed = 0;    ///< S (samples mode)

    /// Grid: product of the counts; samples: K. Throws error(usage) beyond max_runs or without --vary.
    [[nodiscard]] std::size_t run_count() const;
    /// The value of each --vary axis in run `run_index` (one per vary_spec).
    [[nodiscard]] std::vector<double> axis_values(std::size_t run_index) const;
    /// "inst.var" of every target, in order (the CSV's value columns).
    [[nodiscard]] std::vector<std::string> columns() const;
    /// axis_values expanded to one value per column (linked targets repeat their axis value).
    [[nodiscard]] std::vector<double> column_values(std::size_t run_index) const;
};

/// --shard i/n, 1-based.
struct shard {
    std::size_t index = 1;
    std::size_t count = 1;
    [[nodiscard]] bool holds(std::size_t run_index) const noexcept { return run_index % count == index - 1; }
    [[nodiscard]] std::string str() const { return std::to_string(index) + "/" + std::to_string(count); }
};

/// Parses "i/n" with 1 <= i <= n. Throws error(usage).
[[nodiscard]] shard parse_shard(std::string_view text);

/// How many of `total` runs shard `s` holds.
[[nodiscard]] std::size_t shard_run_count(std::size_t total, const shard& s) noexcept;

/// The run_index of the `position`-th run (0-based, ascending) of shard `s`.
[[nodiscard]] constexpr std::size_t shard_run_index(const shard& s, std::size_t position) noexcept {
    return s.index - 1 + position * s.count;
}

/// Splits at commas outside [...] (for the linked form and --signals).
[[nodiscard]] std::vector<std::string> split_names(std::string_view text);

} // namespace flm::sweep
