// sweep.csv rows and their rules, the manifest, and merge's checks (flm/sweep/merge.hpp) on synthetic
// shard folders.

#include <algorithm>

#include <gtest/gtest.h>

#include "../master/test_support.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/paper/csv.hpp"
#include "flm/sweep/manifest.hpp"
#include "flm/sweep/merge.hpp"
#include "flm/sweep/sweep_definition.hpp"
#include "flm/sweep/sweep_table.hpp"

using namespace flm::sweep;
using flm::master::errc;
using flm::master::error;
using flm::master::temp_dir;
using flm::master::test::write_file;
using flm::study::run_status;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t total_runs = 7;
const std::string grid_vary = "plant.L=0.25:1.75:7"; // values 0.25, 0.5, ..., 1.75: exact doubles

sweep_definition grid_definition() {
    sweep_definition d;
    d.varies.push_back(parse_vary(grid_vary, sweep_mode::grid));
    return d;
}

// A synthetic row for run i: RMSE grows with i, so RI against any nominal is known; run 3 does not settle,
// run 5 diverged.
sweep_row row_for(std::size_t i) {
    sweep_row r;
    r.run_index = i;
    r.values = grid_definition().column_values(i);
    if (i == 5) {
        r.status = run_status::diverged;
        return r;
    }
    r.status = run_status::ok;
    flm::paper::run_metrics m;
    m.Tr_s = 0.1;
    m.Ts_s = i == 3 ? std::nullopt : std::optional<double>(0.2 + static_cast<double>(i));
    m.OS_pct = 5.0;
    m.ess_rad = 1e-4;
    m.RMSE_rad = 0.125 * static_cast<double>(1 + i);
    m.vib_p2p_rad = 0.5;
    m.vib_stable_s = 1.0;
    m.V_peak_V = 17.0;
    r.metrics = m;
    return r;
}

manifest definition(const std::string& shard_text, const std::string& vary = grid_vary) {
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

const sweep_layout layout{{"plant.L"}};

// The sweep.csv a shard i/n writes: its rows, RI filled only if it holds the nominal run (run 2).
std::string shard_csv(const shard& s) {
    const std::optional<double> rmse_nominal =
        s.holds(2) ? std::optional<double>(row_for(2).metrics->RMSE_rad) : std::nullopt;
    std::string csv = layout.header() + "\n";
    for (std::size_t p = 0; p < shard_run_count(total_runs, s); ++p) {
        auto r = row_for(shard_run_index(s, p));
        if (r.metrics)
            r.metrics->RI = ri_against(rmse_nominal, r.metrics->RMSE_rad);
        csv += format_sweep_row(r) + "\n";
    }
    return csv;
}

class merge : public ::testing::Test {
protected:
    temp_dir dir_{"flm-merge-test-"};

    // Shard folders dir1 .. dirn, optionally with their sweep.csv edited.
    std::vector<shard_folder> shards_of(std::size_t n) {
        std::vector<shard_folder> out;
        for (std::size_t i = 1; i <= n; ++i) {
            const shard s{i, n};
            out.push_back(write_shard("dir" + std::to_string(i), definition(s.str()), shard_csv(s)));
        }
        return out;
    }
    shard_folder write_shard(const std::string& name, const manifest& m, const std::string& csv) {
        write_file(dir_.path() / name / "sweep.manifest", format_manifest(m));
        write_file(dir_.path() / name / "sweep.csv", csv);
        return {name, dir_.path() / name};
    }
    void edit(const shard_folder& s, const std::string& from, const std::string& to) {
        std::string csv = flm::master::test::read_file(s.folder / "sweep.csv");
        const auto at = csv.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        csv.replace(at, from.size(), to);
        write_file(s.folder / "sweep.csv", csv);
    }
    static std::string merged_text(const std::vector<shard_folder>& shards) {
        std::string text;
        (void)merge_shards(shards, [&](std::string_view line) { text.append(line).append("\n"); });
        return text;
    }
    static std::string merge_error(const std::vector<shard_folder>& shards) {
        std::string written;
        try {
            written = merged_text(shards);
        } catch (const error& e) {
            EXPECT_EQ(e.code(), errc::bad_input_file) << e.what();
            return e.what();
        }
        ADD_FAILURE() << "merge accepted the shards:\n" << written;
        return "";
    }
};

} // namespace

TEST(sweep_table, header_and_rows) {
    const sweep_layout two{{"plant.L", "c.A_k[1,2]"}};
    EXPECT_EQ(two.header(),
              "run_index,plant.L,\"c.A_k[1,2]\",status,Tr_s,Ts_s,OS_pct,ess_rad,RMSE_rad,RI,vib_p2p_rad,"
              "vib_stable_s,dist_max_deflection_rad,dist_resettle_s,dist_max_alpha_rad,dist_alpha_stable_s,V_"
              "peak_V");
    auto r = row_for(3);
    EXPECT_EQ(format_sweep_row(r), "3,1,ok,0.1,nan,5,1e-04,0.5,,0.5,1,,,,,17");
    r.status = run_status::failed; // every metrics field empty
    EXPECT_EQ(format_sweep_row(r), "3,1,failed,,,,,,,,,,,,,");
    EXPECT_EQ(format_sweep_row(row_for(5)), "5,1.5,diverged,,,,,,,,,,,,,");
    r.status = run_status::interrupted;
    EXPECT_THROW((void)format_sweep_row(r), std::invalid_argument);
    EXPECT_EQ(format_metric(-0.0), "0");
}

TEST(sweep_table, ri_against_the_nominal_rmse) {
    EXPECT_EQ(ri_against(0.12, 0.12), 0.0);
    EXPECT_DOUBLE_EQ(*ri_against(0.12, 0.10), 0.02 / 0.12);
    EXPECT_FALSE(ri_against(std::nullopt, 0.1).has_value()); // no nominal, or it is elsewhere
    EXPECT_FALSE(ri_against(0.0, 0.1).has_value());          // RI undefined
}

TEST(sweep_table, rows_are_checked_against_the_definition) {
    const auto def = grid_definition();
    const row_rules rules{&layout, &def, total_runs, shard{}, false};
    const auto problem = [&](const std::string& line) -> std::string {
        checked_row out;
        const auto p = check_row(flm::paper::split_csv_line(line), rules, out);
        return p ? p->column + ": " + p->problem : "";
    };
    EXPECT_EQ(problem(format_sweep_row(row_for(3))), "");
    EXPECT_EQ(problem(format_sweep_row(row_for(5))), "");
    EXPECT_EQ(problem("3,1,ok,0.1,nan,5,1e-04,banana,,0.5,1,,,,,17"), "RMSE_rad: 'banana' is not a number");
    EXPECT_EQ(problem("3,42,ok,0.1,nan,5,1e-04,0.5,,0.5,1,,,,,17"),
              "plant.L: '42' is not the sweep's value 1 for run 3");
    EXPECT_EQ(problem("3,1,ok,0.1,nan,nan,1e-04,0.5,,0.5,1,,,,,17"), "OS_pct: 'nan' is not a number");
    EXPECT_EQ(problem("3,1,ok,0.1,nan,5,1e-04,0.5,,0.5,1,,,,,"), "V_peak_V: empty is not a number");
    EXPECT_EQ(problem("3,1,ok,0.1,nan,5,1e-04,0.5,,0.5,1,0.2,,,,17"),
              "dist_resettle_s: empty is neither a number nor nan");
    EXPECT_EQ(problem("3,1,ok,0.1,nan,5,1e-04,0.5,,0.5,1,0.2,nan,0.1,0.5,17"), "");
    EXPECT_EQ(problem("3,1,ok,inf,nan,5,1e-04,0.5,,0.5,1,,,,,17"), "Tr_s: 'inf' is neither a number nor nan");
    EXPECT_EQ(problem("3,1,failed,,,,,,,,,,,,,"), "status: 'failed' is not ok or diverged");
    EXPECT_EQ(problem("3,1,fine,,,,,,,,,,,,,"), "status: 'fine' is not ok or diverged");
    EXPECT_EQ(problem("5,1.5,diverged,,,,,,,,,,,,,17"),
              "V_peak_V: '17' in a row whose status is diverged (its metrics are empty)");
    EXPECT_EQ(problem("7,1.75,ok,0.1,nan,5,1e-04,0.5,,0.5,1,,,,,17"),
              "run_index: '7' is not a run of the sweep's 7");
    EXPECT_EQ(problem("3,1,ok"), ": 3 fields, the header has 16");
}

TEST(sweep_manifest, round_trip_and_definition) {
    auto m = definition("2/3");
    m.add("save_series", "1");
    const auto back = parse_manifest(format_manifest(m), "x/sweep.manifest");
    EXPECT_EQ(back.entries, m.entries);
    EXPECT_EQ(back.get("shard"), "2/3");
    for (const auto& [k, v] : back.definition())
        EXPECT_TRUE(k != "shard" && k != "system" && k != "save_series") << k;
    EXPECT_THROW((void)parse_manifest("runs=3\n", "m"), error);
    EXPECT_THROW((void)parse_manifest("format=flm-cosim-sweep-1\nruns=3\n", "m"),
                 error); // before the status column
    EXPECT_THROW((void)parse_manifest("format=flm-cosim-sweep-2\nno equals sign\n", "m"), error);
    EXPECT_EQ(fnv1a64_hex(""), "cbf29ce484222325");
    EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c"); // FNV-1a 64 test vector

    const auto sweep = read_manifest_sweep(back, "x");
    EXPECT_EQ(sweep.runs, total_runs);
    EXPECT_EQ(sweep.nominal, 2u);
    EXPECT_EQ(sweep.holder.str(), "2/3");
    EXPECT_EQ(sweep.definition.column_values(6), grid_definition().column_values(6));
    m.put("runs", "8");
    EXPECT_THROW((void)read_manifest_sweep(m, "x"), error);
}

TEST_F(merge, joins_shards_into_the_unsharded_table) {
    const std::string whole = shard_csv({1, 1});
    for (const std::size_t n : {1u, 2u, 3u, 7u, 9u}) {
        auto shards = shards_of(n);
        std::reverse(shards.begin(), shards.end()); // order of the folders does not matter
        EXPECT_EQ(merged_text(shards), whole) << n; // RI recomputed where the nominal was elsewhere
        std::size_t runs = 0;
        const auto merged = merge_shards(shards, [](std::string_view) {});
        runs = merged.runs;
        EXPECT_EQ(runs, total_runs);
        EXPECT_EQ(merged.definition.get("shard"), "1/1");
    }
    // A shard without the nominal has RI empty before the merge.
    EXPECT_NE(shard_csv({2, 3}).find("\n1,0.5,ok,0.1,1.2,5,1e-04,0.25,,0.5,"), std::string::npos)
        << shard_csv({2, 3});
}

TEST_F(merge, missing_shards) {
    auto shards = shards_of(3);
    shards.erase(shards.begin() + 1);
    const auto msg = merge_error(shards);
    EXPECT_NE(msg.find("2 of 7 runs missing (1, 4)"), std::string::npos) << msg;
}

TEST_F(merge, a_shard_given_twice) {
    auto shards = shards_of(3);
    shards.push_back({"again", shards[0].folder});
    const auto msg = merge_error(shards);
    EXPECT_NE(msg.find("run 0 appears twice: shard 1/3 is given twice (dir1 and again)"), std::string::npos)
        << msg;
}

TEST_F(merge, mismatched_definitions) {
    auto shards = shards_of(2);
    write_file(shards[1].folder / "sweep.manifest",
               format_manifest(definition("2/2", "plant.L=0.25:1.75:8")));
    auto msg = merge_error(shards);
    EXPECT_NE(msg.find("vary=plant.L=0.25:1.75:8"), std::string::npos) << msg;
    EXPECT_NE(msg.find("dir2 is not a shard of the same sweep as dir1"), std::string::npos) << msg;

    shards = shards_of(2);
    auto m = definition("2/2");
    m.put("system_fnv1a64", "fedcba9876543210");
    write_file(shards[1].folder / "sweep.manifest", format_manifest(m));
    EXPECT_NE(merge_error(shards).find("system_fnv1a64"), std::string::npos);

    shards = shards_of(2); // the path as given may differ between machines
    m = definition("2/2");
    m.put("system", "/elsewhere/sys.ssp");
    write_file(shards[1].folder / "sweep.manifest", format_manifest(m));
    EXPECT_NO_THROW((void)merged_text(shards));

    shards = shards_of(2); // shards of different counts
    write_file(shards[1].folder / "sweep.manifest", format_manifest(definition("2/3")));
    EXPECT_NE(merge_error(shards).find("the same count"), std::string::npos);
}

// The content of every row is checked: each of these was accepted when merge checked only run_index.
TEST_F(merge, a_cut_last_row_is_refused) {
    auto shards = shards_of(2);
    std::string csv = shard_csv({1, 2});
    csv.resize(csv.size() - 2); // "...,17\n" -> "...,1": the last row of a shard killed mid-write
    write_file(shards[0].folder / "sweep.csv", csv);
    const auto msg = merge_error(shards);
    EXPECT_NE(msg.find("dir1: sweep.csv:5: the last line has no line end"), std::string::npos) << msg;
}

TEST_F(merge, a_metric_that_is_not_a_number_is_refused) {
    auto shards = shards_of(2);
    edit(shards[0], ",0.375,", ",banana,"); // run 2's RMSE
    const auto msg = merge_error(shards);
    EXPECT_NE(msg.find("dir1: sweep.csv:3: column RMSE_rad: 'banana' is not a number"), std::string::npos)
        << msg;
}

TEST_F(merge, a_value_off_the_grid_is_refused) {
    auto shards = shards_of(2);
    edit(shards[1], "\n3,1,", "\n3,42,");
    const auto msg = merge_error(shards);
    EXPECT_NE(msg.find("dir2: sweep.csv:3: column plant.L: '42' is not the sweep's value 1 for run 3"),
              std::string::npos)
        << msg;
}

TEST_F(merge, rows_must_fit_their_shard_and_header) {
    auto shards = shards_of(2);
    write_file(shards[0].folder / "sweep.csv", shard_csv({1, 2}) + format_sweep_row(row_for(1)) + "\n");
    EXPECT_NE(merge_error(shards).find("does not belong to shard 1/2"), std::string::npos);

    shards = shards_of(1);
    write_file(shards[0].folder / "sweep.csv",
               shard_csv({1, 1}) + "9,0.25,ok,0.1,0.2,5,0.0001,0.1,,0.5,1,,,,,17\n");
    EXPECT_NE(merge_error(shards).find("'9' is not a run of the sweep's 7"), std::string::npos);

    shards = shards_of(2);
    edit(shards[1], "run_index,plant.L,", "run_index,plant.M,"); // other value column
    EXPECT_NE(merge_error(shards).find("the header is not this sweep's"), std::string::npos);

    shards = shards_of(1);
    write_file(shards[0].folder / "sweep.csv", shard_csv({1, 1}) + "# INCOMPLETE: 1 of 7 runs failed\n");
    EXPECT_NE(merge_error(shards).find("partial result"), std::string::npos);

    shards = shards_of(1);
    write_file(shards[0].folder / "sweep.csv", shard_csv({1, 1}) + "1,2,3\n");
    EXPECT_NE(merge_error(shards).find("3 fields"), std::string::npos);

    shards = shards_of(2); // a row missing inside a shard
    {
        std::string csv = shard_csv({1, 2});
        const auto at = csv.find("\n2,");
        csv.erase(at, csv.find('\n', at + 1) - at);
        write_file(shards[0].folder / "sweep.csv", csv);
    }
    EXPECT_NE(merge_error(shards).find("run 4 where run 2 was expected"), std::string::npos);

    shards = shards_of(2); // a failed run is not a result
    auto failed = row_for(2);
    failed.status = run_status::failed;
    failed.metrics.reset();
    write_file(shards[0].folder / "sweep.csv", layout.header() + "\n" + format_sweep_row(row_for(0)) + "\n" +
                                                   format_sweep_row(failed) + "\n");
    EXPECT_NE(merge_error(shards).find("status: 'failed' is not ok or diverged"), std::string::npos);

    shards = shards_of(2);
    fs::rename(shards[0].folder / "sweep.csv", shards[0].folder / "sweep.partial.csv");
    EXPECT_NE(merge_error(shards).find("dir1: the shard did not complete"), std::string::npos);
}

TEST_F(merge, a_diverged_nominal_leaves_ri_empty) {
    auto m = definition("1/1");
    m.put("nominal", "5"); // run 5 diverged
    const auto s = write_shard("one", m, shard_csv({1, 1}));
    const std::string text = merged_text({s});
    EXPECT_NE(text.find("\n0,0.25,ok,0.1,0.2,5,1e-04,0.125,,0.5,"), std::string::npos) << text;
    EXPECT_EQ(text.find(",0,0.5,"), std::string::npos) << text; // no RI = 0 anywhere
}
