#pragma once
// `flm-cosim merge`: joins the sweep.csv of shards into one. Pure: the caller reads the files.
//
// Checks, each a clear error(bad_input_file) naming the folders: every manifest has the same
// definition (manifest::definition(), first difference named); every sweep.csv has the same header;
// every run_index is a whole number below the manifest's `runs` and belongs to its folder's shard; no
// run_index appears twice; every run 0 .. runs-1 is present (the missing ones are listed). The rows are
// sorted by run_index and RI is recomputed from the RMSE column against the manifest's `nominal` run,
// which may have been in another shard. The merged manifest is the first one with shard=1/1.

#include <cstddef>
#include <string>
#include <vector>

#include "flm/sweep/manifest.hpp"

namespace flm::sweep {

struct shard_files {
    std::string name;     ///< the folder, for messages
    manifest definition;  ///< its sweep.manifest
    std::string csv_text; ///< its sweep.csv
};

struct merged_sweep {
    manifest definition;
    std::string csv_text;
    std::size_t runs = 0;
};

[[nodiscard]] merged_sweep merge_shards(const std::vector<shard_files>& shards);

} // namespace flm::sweep
