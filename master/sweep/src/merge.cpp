// Joining shards row by row (checks in merge.hpp).
#include "flm/sweep/merge.hpp"

#include <map>
#include <memory>
#include <sys/resource.h>

#include "flm/master/errors.hpp"
#include "flm/study/files.hpp"
#include "flm/sweep/sweep_reader.hpp"
#include "flm/sweep/sweep_table.hpp"

namespace flm::sweep {

using master::errc;
using master::error;
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& message) {
    throw error(errc::bad_input_file, "merge: " + message);
}

struct shard_in {
    const shard_folder* folder = nullptr;
    manifest m;
    manifest_sweep sweep;
};

shard_in read_shard(const shard_folder& f) {
    std::error_code ec;
    if (!fs::is_regular_file(f.folder / "sweep.csv", ec)) {
        if (fs::is_regular_file(f.folder / "sweep.partial.csv", ec))
            fail(f.name + ": the shard did not complete (only sweep.partial.csv); finish it first "
                          "(flm-cosim sweep ... --resume)");
        fail(f.name + ": no sweep.csv (not a sweep folder?)");
    }
    const std::string file = f.name + "/sweep.manifest";
    shard_in s;
    s.folder = &f;
    try {
        s.m = parse_manifest(study::read_file(f.folder / "sweep.manifest"), file);
    } catch (const error& e) {
        fail(e.what());
    }
    return s;
}

// Enough descriptors for one open file per shard (the soft limit up to the hard one).
void allow_open_files(std::size_t n) {
    rlimit lim{};
    if (getrlimit(RLIMIT_NOFILE, &lim) != 0 || lim.rlim_cur == RLIM_INFINITY || lim.rlim_cur >= n + 64)
        return;
    lim.rlim_cur =
        lim.rlim_max == RLIM_INFINITY ? static_cast<rlim_t>(n + 64) : std::min<rlim_t>(lim.rlim_max, n + 64);
    (void)setrlimit(RLIMIT_NOFILE, &lim);
}

} // namespace

merged_sweep merge_shards(const std::vector<shard_folder>& folders,
                          const std::function<void(std::string_view)>& write_line) {
    if (folders.empty())
        throw error(errc::usage, "merge: no shard folder given");
    std::vector<shard_in> shards;
    for (const auto& f : folders)
        shards.push_back(read_shard(f));
    shard_in& first = shards.front();
    for (const auto& s : shards)
        if (const auto diff = definition_difference(first.m, s.m))
            fail(s.folder->name + " is not a shard of the same sweep as " + first.folder->name +
                 ": its manifest has " + *diff);
    for (auto& s : shards) {
        try {
            s.sweep = read_manifest_sweep(s.m, s.folder->name + "/sweep.manifest");
        } catch (const error& e) {
            fail(e.what());
        }
    }
    const std::size_t runs = first.sweep.runs;
    const std::size_t n = first.sweep.holder.count;
    std::map<std::size_t, const shard_in*> by_index;
    for (const auto& s : shards) {
        if (s.sweep.holder.count != n)
            fail(s.folder->name + " is shard " + s.sweep.holder.str() + " but " + first.folder->name +
                 " is " + first.sweep.holder.str() + ": the shards of one merge must have the same count");
        const auto [it, inserted] = by_index.emplace(s.sweep.holder.index, &s);
        if (!inserted)
            fail("run " + std::to_string(s.sweep.holder.index - 1) + " appears twice: shard " +
                 s.sweep.holder.str() + " is given twice (" + it->second->folder->name + " and " +
                 s.folder->name + ")");
    }
    {
        std::string missing;
        std::size_t count = 0;
        for (std::size_t j = 0; j < runs; ++j) {
            if (by_index.count(j % n + 1))
                continue;
            if (++count <= 10)
                missing += (missing.empty() ? "" : ", ") + std::to_string(j);
        }
        if (count > 0)
            fail(std::to_string(count) + " of " + std::to_string(runs) + " runs missing (" + missing +
                 (count > 10 ? ", ..." : "") +
                 "): a shard folder was not given or its sweep did not complete");
    }

    sweep_layout layout{first.sweep.definition.columns()};
    const auto rules_of = [&](const shard_in& s) {
        return row_rules{&layout, &s.sweep.definition, runs, s.sweep.holder, false};
    };
    // RI against the nominal run, wherever it ran: read its row first.
    std::optional<double> rmse_nominal;
    if (first.sweep.nominal) {
        const shard_in& holder = *by_index.at(*first.sweep.nominal % n + 1);
        sweep_reader r(holder.folder->folder / "sweep.csv", holder.folder->name, rules_of(holder), false);
        while (const auto row = r.next())
            if (row->run_index == *first.sweep.nominal) {
                rmse_nominal = row->rmse;
                break;
            }
    }

    allow_open_files(n);
    std::vector<std::unique_ptr<sweep_reader>> readers(n);
    for (const auto& [index, s] : by_index)
        readers[index - 1] = std::make_unique<sweep_reader>(s->folder->folder / "sweep.csv", s->folder->name,
                                                            rules_of(*s), false);
    write_line(layout.header());
    for (std::size_t j = 0; j < runs; ++j) {
        sweep_reader& r = *readers[j % n];
        const auto row = r.next();
        if (!row)
            fail(by_index.at(j % n + 1)->folder->name + ": sweep.csv ends before run " + std::to_string(j) +
                 ": its runs from " + std::to_string(j) + " on are missing");
        if (row->run_index != j)
            fail(r.where() + ": run " + std::to_string(row->run_index) + " where run " + std::to_string(j) +
                 " was expected (a run missing, twice, or out of order)");
        write_line(row_text_with_ri(*row, layout, rmse_nominal));
    }
    for (const auto& r : readers)
        if (r->next())
            fail(r->where() + ": a row after the shard's last run");
    merged_sweep out;
    out.definition = first.m;
    out.definition.put("shard", "1/1");
    out.runs = runs;
    return out;
}

} // namespace flm::sweep
