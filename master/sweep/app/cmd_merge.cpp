// `flm-cosim merge DIR1 DIR2 ... --out DIR`: joins the sweep.csv of shards (each DIR from
// `flm-cosim sweep --shard i/n --out DIR`) into DIR/sweep.csv and DIR/sweep.manifest, after the checks
// of flm/sweep/merge.hpp. Any problem: a message naming the folders, exit code 3, nothing written.

#include <iostream>

#include "flm/cli/arguments.hpp"
#include "flm/master/errors.hpp"
#include "flm/sweep/manifest.hpp"
#include "flm/sweep/merge.hpp"
#include "flm/sweep/sweep_table.hpp"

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
            "(sweep.manifest), that no run appears twice and none is missing; sorts by run_index and\n"
            "recomputes RI against the nominal run, wherever it ran. Writes DIR/sweep.csv and\n"
            "DIR/sweep.manifest (shard=1/1); series files stay in the shards' folders.\n"
            "Exit codes: 0 merged; 3 the shards do not fit together (nothing written); 2 usage.",
            specs);
        return 0;
    }
    const auto out_text = args.text("out");
    if (!out_text || out_text->empty())
        throw error(errc::usage, "--out DIR is required");
    if (args.positional.empty())
        throw error(errc::usage, "usage: " + usage);
    std::vector<shard_files> shards;
    std::error_code ec;
    for (const auto& dir_text : args.positional) {
        const fs::path dir = dir_text;
        if (!fs::is_regular_file(dir / "sweep.csv", ec)) {
            if (fs::is_regular_file(dir / "sweep.partial.csv", ec))
                throw error(errc::bad_input_file,
                            "merge: " + dir_text +
                                ": the shard did not complete (only sweep.partial.csv); "
                                "rerun it first");
            throw error(errc::bad_input_file, "merge: " + dir_text + ": no sweep.csv (not a sweep folder?)");
        }
        shard_files s;
        s.name = dir_text;
        s.definition =
            parse_manifest(read_whole_file(dir / "sweep.manifest"), (dir / "sweep.manifest").string());
        s.csv_text = read_whole_file(dir / "sweep.csv");
        shards.push_back(std::move(s));
    }
    const merged_sweep merged = merge_shards(shards);
    const fs::path out = *out_text;
    fs::create_directories(out, ec);
    if (ec)
        throw error(errc::io_error,
                    out.string() + ": cannot create the output folder (" + ec.message() + ")");
    fs::remove(out / "sweep.partial.csv", ec);
    write_file_atomically(out / "sweep.manifest", format_manifest(merged.definition));
    write_file_atomically(out / "sweep.csv", merged.csv_text);
    std::cerr << "flm-cosim merge: " << merged.runs << " runs from " << shards.size() << " folders in "
              << (out / "sweep.csv").string() << "\n";
    return 0;
}

} // namespace flm::cosim_app
