#pragma once
// `flm-cosim merge`: joins the sweep.csv of shards into one, reading each shard's file row by row (memory
// does not grow with the runs): run j of the merged table is the next row of shard j % n.
//
// Checks, each a clear error(bad_input_file) naming the folder, and for a row the file, line and column:
// every folder has a sweep.csv (a folder with only sweep.partial.csv did not complete) and a
// sweep.manifest; every manifest has the same definition (manifest::definition(), first difference
// named) and the same shard count; no shard is given twice; none is missing (its runs listed); every
// sweep.csv has the header the manifest defines and holds exactly its shard's runs in ascending order;
// every row passes sweep_table.hpp's rules (complete and newline-terminated, each varied value the grid
// or sample value of its run_index re-derived from the manifest, status ok or diverged, each metric a
// number, or nan or empty exactly where the rules allow). RI is recomputed from the RMSE column against
// the manifest's nominal run, which may have been in another shard. The merged manifest is the first
// one with shard=1/1.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "flm/sweep/manifest.hpp"

namespace flm::sweep {

struct shard_folder {
    std::string name;             ///< as given, for messages
    std::filesystem::path folder; ///< holds sweep.manifest and sweep.csv
};

struct merged_sweep {
    manifest definition;
    std::size_t runs = 0;
};

/// Checks the shards and hands the merged sweep.csv to `write_line` line by line (the header first, no
/// newlines). Throws error(bad_input_file) before the first line for a problem of the folders or
/// manifests, and on the way for a problem of a row.
merged_sweep merge_shards(const std::vector<shard_folder>& shards,
                          const std::function<void(std::string_view)>& write_line);

} // namespace flm::sweep
