// `flm-cosim merge DIR1 DIR2 ... --out DIR`: option handling. The checks and the row-by-row join are
// flm/sweep/merge.hpp's; any problem: a message naming the folder (and file, line, column), exit code 3,
// nothing written.

#include <iostream>

#include "flm/cli/arguments.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/safe_output.hpp"
#include "flm/study/files.hpp"
#include "flm/sweep/manifest.hpp"
#include "flm/sweep/merge.hpp"

namespace flm::cosim_app {

using namespace flm::master;
using namespace flm::sweep;
namespace fs = std::filesystem;

int run_merge(const std::vector<std::string>& argv) {
    const std::vector<option_spec> specs = {
        {"out", "DIR", "output folder for the merged sweep.csv and sweep.manifest (required)"},
    };
    const auto args = parse_args(argv, specs);
    const std::string usage = "flm-cosim merge DIR1 DIR2 ... --out DIR";
    if (args.help) {
        std::cout << help_text(
            usage,
            "Joins the shards of one sweep (folders written by flm-cosim sweep --shard i/n). Checks that\n"
            "every folder has a complete sweep.csv (not only sweep.partial.csv) and the same sweep "
            "definition\n"
            "(sweep.manifest) and shard count, that no shard is given twice and none is missing, and every\n"
            "row: complete and newline-terminated, its varied values the sweep's values for its run_index\n"
            "(re-derived from the manifest), status ok or diverged, each metric a number, or nan or empty\n"
            "where the metric is not settled or not applicable. Writes DIR/sweep.csv (sorted by run_index,\n"
            "RI recomputed against the nominal run, wherever it ran) and DIR/sweep.manifest (shard=1/1);\n"
            "series files stay in the shards' folders.\n"
            "Exit codes: 0 merged; 3 the shards do not fit together (nothing written); 2 usage.",
            specs);
        return 0;
    }
    const auto out_text = args.text("out");
    if (!out_text || out_text->empty())
        throw error(errc::usage, "--out DIR is required");
    if (args.positional.empty())
        throw error(errc::usage, "usage: " + usage);
    std::vector<shard_folder> shards;
    for (const auto& dir : args.positional)
        shards.push_back({dir, dir});
    const fs::path out = *out_text;
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec)
        throw error(errc::io_error,
                    out.string() + ": cannot create the output folder (" + ec.message() + ")");
    auto csv = flm::study::line_file::replace(out / "sweep.csv");
    const merged_sweep merged = merge_shards(shards, [&](std::string_view line) { csv.write_line(line); });
    fs::remove(out / "sweep.partial.csv", ec);
    write_output(out / "sweep.manifest", format_manifest(merged.definition));
    csv.commit();
    std::cerr << "flm-cosim merge: " << merged.runs << " runs from " << shards.size() << " folders in "
              << (out / "sweep.csv").string() << "\n";
    return 0;
}

} // namespace flm::cosim_app
