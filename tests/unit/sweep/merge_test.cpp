// sweep.csv rows, the manifest, and merge's checks (flm/sweep/merge.hpp), on synthetic shards.

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/sweep/manifest.hpp"
#include "flm/sweep/merge.hpp"
#include "flm/sweep/sweep_definition.hpp"
#include "flm/sweep/sweep_table.hpp"

using namespace flm::sweep;
using flm::master::errc;
using flm::master::error;

namespace {

constexpr std::size_t total_runs = 7;

// A synthetic metrics row for run i: RMSE grows with i, so RI against any nominal is known.
sweep_row row_for(std::size_t i) {
    sweep_row r;
    r.run_index = i;
    r.values = {0.3 + 0.1 * static_cast<double>(i)};
    flm::paper::run_metrics m;
    m.Tr_s = 0.1;
    m.Ts_s = i == 3 ? std::nullopt : std::optional<double>(0.2 + static_cast<double>(i));
    m.OS_pct = 5.0;
    m.ess_rad = 1e-4;
    m.RMSE_rad = 0.1 + 0.01 * static_cast<double>(i);
    m.vib_p2p_rad = 0.5;
    m.vib_stable_s = 1.0;
    m.V_peak_V = 17.0;
    r.metrics = m;
    return r;
}

manifest definition(const std::string& shard_text, const std::string& vary = "plant.L=0.3:0.9:7") {
    manifest m;
    m.add("system", "/some/path/sys.ssp");
    m.add("system_fnv1a64", "0123456789abcdef");
    m.add("mode", "grid");
    m.add("vary", vary);
    m.add("runs", std::to_string(total_runs));
    m.add("nominal", "2");
    m.add("shard", shard_text);
    return m;
}

// The sweep.csv a shard i/n writes: its rows, RI filled only if it holds the nominal run.
std::string shard_csv(const shard& s) {
    std::vector<sweep_row> rows;
    for (const auto i : shard_runs(total_runs, s))
        rows.push_back(row_for(i));
    fill_ri(rows, 2);
    std::string csv = sweep_header({"plant.L"}) + "\n";
    for (const auto& r : rows)
        csv += format_sweep_row(r) + "\n";
    return csv;
}

std::vector<shard_files> shards_of(std::size_t n) {
    std::vector<shard_files> out;
    for (std::size_t i = 1; i <= n; ++i) {
        const shard s{i, n};
        out.push_back({"dir" + std::to_string(i), definition(s.str()), shard_csv(s)});
    }
    return out;
}

std::string merge_error(const std::vector<shard_files>& shards) {
    try {
        (void)merge_shards(shards);
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::bad_input_file) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "merge accepted the shards";
    return "";
}

} // namespace

TEST(sweep_table, header_and_rows) {
    EXPECT_EQ(
        sweep_header({"plant.L", "c.A_k[1,2]"}),
        "run_index,plant.L,\"c.A_k[1,2]\",Tr_s,Ts_s,OS_pct,ess_rad,RMSE_rad,RI,vib_p2p_rad,vib_stable_s,"
        "dist_max_deflection_rad,dist_resettle_s,dist_max_alpha_rad,dist_alpha_stable_s,V_peak_V");
    auto r = row_for(3);
    EXPECT_EQ(format_sweep_row(r), "3,0.6000000000000001,0.1,nan,5,1e-04,0.13,,0.5,1,,,,,17");
    r.metrics.reset(); // a failed run: every metrics field empty
    EXPECT_EQ(format_sweep_row(r), "3,0.6000000000000001,,,,,,,,,,,,,");
    EXPECT_EQ(format_metric(-0.0), "0");
}

TEST(sweep_table, ri_against_the_nominal_run) {
    std::vector<sweep_row> rows = {row_for(0), row_for(2), row_for(4)};
    fill_ri(rows, 2);
    EXPECT_EQ(*rows[1].metrics->RI, 0.0);
    EXPECT_DOUBLE_EQ(*rows[0].metrics->RI, 0.02 / 0.12);
    EXPECT_DOUBLE_EQ(*rows[2].metrics->RI, 0.02 / 0.12);
    fill_ri(rows, 5); // nominal not among these rows: RI empty
    EXPECT_FALSE(rows[0].metrics->RI.has_value());
    fill_ri(rows, std::nullopt);
    EXPECT_FALSE(rows[2].metrics->RI.has_value());
}

TEST(sweep_manifest, round_trip_and_definition) {
    const auto m = definition("2/3");
    const auto back = parse_manifest(format_manifest(m), "x/sweep.manifest");
    EXPECT_EQ(back.entries, m.entries);
    EXPECT_EQ(back.get("shard"), "2/3");
    for (const auto& [k, v] : back.definition())
        EXPECT_TRUE(k != "shard" && k != "system") << k;
    EXPECT_THROW((void)parse_manifest("runs=3\n", "m"), error);
    EXPECT_THROW((void)parse_manifest("format=flm-cosim-sweep-1\nno equals sign\n", "m"), error);
    EXPECT_EQ(fnv1a64_hex(""), "cbf29ce484222325");
    EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c"); // FNV-1a 64 test vector
}

TEST(sweep_merge, joins_shards_into_the_unsharded_table) {
    const std::string whole = shard_csv({1, 1});
    for (const std::size_t n : {1u, 2u, 3u, 7u, 9u}) {
        auto shards = shards_of(n);
        std::reverse(shards.begin(), shards.end()); // order of the folders does not matter
        const auto merged = merge_shards(shards);
        EXPECT_EQ(merged.csv_text, whole) << n; // RI recomputed where the nominal was elsewhere
        EXPECT_EQ(merged.runs, total_runs);
        EXPECT_EQ(merged.definition.get("shard"), "1/1");
    }
    // A shard without the nominal has RI empty before the merge.
    EXPECT_NE(shard_csv({2, 3}).find("\n1,0.4,0.1,1.2,5,1e-04,0.11,,0.5,"), std::string::npos)
        << shard_csv({2, 3});
}

TEST(sweep_merge, missing_runs) {
    auto shards = shards_of(3);
    shards.erase(shards.begin() + 1);
    const auto msg = merge_error(shards);
    EXPECT_NE(msg.find("2 of 7 runs missing (1, 4)"), std::string::npos) << msg;
}

TEST(sweep_merge, duplicate_runs) {
    auto shards = shards_of(3);
    shards.push_back(shards[0]);
    shards.back().name = "again";
    const auto msg = merge_error(shards);
    EXPECT_NE(msg.find("run 0 appears twice"), std::string::npos) << msg;
}

TEST(sweep_merge, mismatched_definitions) {
    auto shards = shards_of(2);
    shards[1].definition = definition("2/2", "plant.L=0.3:0.9:8");
    auto msg = merge_error(shards);
    EXPECT_NE(msg.find("vary=plant.L=0.3:0.9:8"), std::string::npos) << msg;
    EXPECT_NE(msg.find("dir2 is not a shard of the same sweep as dir1"), std::string::npos) << msg;

    shards = shards_of(2);
    shards[1].definition.put("system_fnv1a64", "fedcba9876543210");
    EXPECT_NE(merge_error(shards).find("system_fnv1a64"), std::string::npos);

    shards = shards_of(2); // the path as given may differ between machines
    shards[1].definition.put("system", "/elsewhere/sys.ssp");
    EXPECT_NO_THROW((void)merge_shards(shards));
}

TEST(sweep_merge, rows_must_fit_their_shard_and_header) {
    auto shards = shards_of(2);
    shards[0].csv_text += format_sweep_row(row_for(1)) + "\n"; // run 1 belongs to shard 2/2
    EXPECT_NE(merge_error(shards).find("does not belong to shard 1/2"), std::string::npos);

    shards = shards_of(1);
    shards[0].csv_text += "9,0.3,0.1,0.2,5,0.0001,0.1,,0.5,1,,,,,17\n";
    EXPECT_NE(merge_error(shards).find("outside the sweep's 7 runs"), std::string::npos);

    shards = shards_of(2);
    shards[1].csv_text.replace(0, shards[1].csv_text.find('\n'),
                               sweep_header({"plant.M"})); // other value column
    EXPECT_NE(merge_error(shards).find("header differs"), std::string::npos);

    shards = shards_of(1);
    shards[0].csv_text += "# INCOMPLETE: 1 of 7 runs failed\n";
    EXPECT_NE(merge_error(shards).find("partial result"), std::string::npos);

    shards = shards_of(1);
    shards[0].csv_text += "1,2,3\n";
    EXPECT_NE(merge_error(shards).find("3 fields"), std::string::npos);
}
