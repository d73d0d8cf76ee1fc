// Joining shards (checks in merge.hpp).
#include "flm/sweep/merge.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "flm/paper/csv.hpp"
#include "flm/sweep/sweep_definition.hpp"
#include "flm/sweep/sweep_table.hpp"

namespace flm::sweep {

using master::errc;
using master::error;

namespace {

[[noreturn]] void fail(const std::string& message) {
    throw error(errc::bad_input_file, "merge: " + message);
}

std::size_t whole(const std::string& text, const std::string& what) {
    const auto x = master::parse_real(text);
    if (!x || *x != std::floor(*x) || *x < 0.0 || *x > 1e15)
        fail(what + ": '" + text + "' is not a whole number");
    return static_cast<std::size_t>(*x);
}

void require_same_definition(const shard_files& first, const shard_files& other) {
    const auto a = first.definition.definition();
    const auto b = other.definition.definition();
    for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
        if (i < a.size() && i < b.size() && a[i] == b[i])
            continue;
        const std::string left = i < a.size() ? a[i].first + "=" + a[i].second : "(nothing)";
        const std::string right = i < b.size() ? b[i].first + "=" + b[i].second : "(nothing)";
        fail(other.name + " is not a shard of the same sweep as " + first.name + ": its manifest has '" +
             right + "' where " + first.name + " has '" + left + "'");
    }
}

std::string join_csv(const std::vector<std::string>& fields) {
    std::string s;
    for (std::size_t i = 0; i < fields.size(); ++i)
        s.append(i ? "," : "").append(paper::csv_quote(fields[i]));
    return s;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name, const std::string& file) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
        fail(file + ": no column " + name);
    return static_cast<std::size_t>(it - header.begin());
}

} // namespace

merged_sweep merge_shards(const std::vector<shard_files>& shards) {
    if (shards.empty())
        throw error(errc::usage, "merge: no shard folder given");
    const auto& first = shards.front();
    for (const auto& s : shards)
        require_same_definition(first, s);
    const auto runs_text = first.definition.get("runs");
    if (!runs_text)
        fail(first.name + "/sweep.manifest: no runs= entry");
    const std::size_t runs = whole(*runs_text, first.name + "/sweep.manifest: runs");

    struct located {
        std::vector<std::string> fields;
        std::string where;
    };
    std::map<std::size_t, located> rows;
    std::vector<std::string> header;
    for (const auto& s : shards) {
        const std::string file = s.name + "/sweep.csv";
        const auto shard_text = s.definition.get("shard");
        if (!shard_text)
            fail(s.name + "/sweep.manifest: no shard= entry");
        shard sh;
        try {
            sh = parse_shard(*shard_text);
        } catch (const error& e) {
            fail(s.name + "/sweep.manifest: " + e.what());
        }
        const auto t = parse_sweep_csv(s.csv_text, file);
        if (header.empty())
            header = t.header;
        else if (t.header != header)
            fail(file + ": its header differs from " + first.name + "/sweep.csv's");
        for (std::size_t r = 0; r < t.rows.size(); ++r) {
            const std::string where = file + ":" + std::to_string(t.lines[r]);
            const std::size_t index = whole(t.rows[r].front(), where + ": run_index");
            if (index >= runs)
                fail(where + ": run_index " + std::to_string(index) + " is outside the sweep's " +
                     std::to_string(runs) + " runs");
            if (!sh.holds(index))
                fail(where + ": run " + std::to_string(index) + " does not belong to shard " + sh.str());
            const auto [it, inserted] = rows.emplace(index, located{t.rows[r], where});
            if (!inserted)
                fail("run " + std::to_string(index) + " appears twice: " + it->second.where + " and " +
                     where + " (the same shard given twice, or overlapping shards)");
        }
    }
    if (rows.size() != runs) {
        std::string missing;
        std::size_t count = 0;
        for (std::size_t i = 0; i < runs; ++i) {
            if (rows.count(i))
                continue;
            if (++count <= 10)
                missing += (missing.empty() ? "" : ", ") + std::to_string(i);
        }
        fail(std::to_string(count) + " of " + std::to_string(runs) + " runs missing (" + missing +
             (count > 10 ? ", ..." : "") + "): a shard folder was not given or its sweep did not complete");
    }

    // RI against the nominal run, wherever it ran.
    const std::size_t ri = column(header, "RI", first.name + "/sweep.csv");
    const std::size_t rmse = column(header, "RMSE_rad", first.name + "/sweep.csv");
    const std::string nominal_text = first.definition.get("nominal").value_or("");
    std::optional<double> rmse_nominal;
    if (!nominal_text.empty()) {
        const std::size_t n = whole(nominal_text, first.name + "/sweep.manifest: nominal");
        if (n >= runs)
            fail(first.name + "/sweep.manifest: nominal run " + nominal_text + " is outside the sweep");
        const auto& f = rows.at(n);
        rmse_nominal = master::parse_real(f.fields[rmse]);
        if (!rmse_nominal)
            fail(f.where + ": RMSE_rad '" + f.fields[rmse] + "' is not a number");
    }
    merged_sweep out;
    out.runs = runs;
    out.csv_text = join_csv(header) + "\n";
    for (auto& [index, row] : rows) {
        if (rmse_nominal) {
            const auto x = master::parse_real(row.fields[rmse]);
            if (!x)
                fail(row.where + ": RMSE_rad '" + row.fields[rmse] + "' is not a number");
            row.fields[ri] = ri_field(*rmse_nominal, *x);
        } else {
            row.fields[ri].clear();
        }
        out.csv_text += join_csv(row.fields) + "\n";
    }
    out.definition = first.definition;
    out.definition.put("shard", "1/1");
    return out;
}

} // namespace flm::sweep
