// Benchmark plumbing, tested without timing anything (label bench): the null FMU is a valid FMU,
// `flm-cosim bench` runs end to end, and a null-FMU run's peak memory does not grow with its length.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include <gtest/gtest.h>

#include "flm/bench/long_run.hpp"
#include "flm/bench/null_loop.hpp"
#include "flm/bench/sweep_bench.hpp"
#include "flm/master/observers.hpp"

namespace fs = std::filesystem;

namespace {

struct result {
    int code = -1;
    std::string out;
    std::string err;
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

result cosim(const std::string& name, const std::string& args) {
    const fs::path work = fs::path(FLM_BENCH_WORK) / name;
    fs::remove_all(work);
    fs::create_directories(work);
    const std::string cmd = "cd '" + work.string() + "' && '" FLM_COSIM "' " + args + " > out.txt 2> err.txt";
    const int status = std::system(cmd.c_str());
    result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(work / "out.txt");
    r.err = slurp(work / "err.txt");
    return r;
}

TEST(null_fmu, passes_flm_cosim_check_clean) {
    const result r = cosim("check", std::string("check '") + FLM_NULL_FMU + "'");
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("0 errors, 0 warnings"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(": clean"), std::string::npos) << r.out;
}

TEST(null_fmu, two_instances_exchange_values_and_record_every_nth_step) {
    const flm::bench::null_loop loop(FLM_NULL_FMU);
    flm::bench::loop_options o;
    o.steps = 1000;
    o.record_every = 20;
    o.kind = flm::bench::sink::csv;
    o.csv_file = fs::path(FLM_BENCH_WORK) / "loop.csv";
    fs::create_directories(o.csv_file.parent_path());
    fs::remove(o.csv_file);
    const auto r = loop.run(o);
    EXPECT_EQ(r.steps, 1000);
    EXPECT_EQ(r.samples, 1000 / 20 + 1); // t0 and every 20th step
    // The null FMU's y_i = time + i, so the recorded rows are known exactly.
    std::istringstream csv(slurp(o.csv_file));
    std::string header;
    std::string first;
    std::getline(csv, header);
    std::getline(csv, first);
    EXPECT_EQ(header, "time,a.y1,a.y2,a.y3,a.y4,b.y1,b.y2,b.y3,b.y4");
    EXPECT_EQ(first, "0,1,2,3,4,1,2,3,4");
    std::string line;
    std::string last;
    while (std::getline(csv, line))
        last = line;
    EXPECT_EQ(last, "1,2,3,4,5,2,3,4,5");
}

TEST(flm_cosim_bench, runs_with_tiny_sizes_and_prints_its_table) {
    // The default null FMU is the build's own (bench/null_fmu.fmu beside bin/), no test fixture.
    const result r =
        cosim("smoke", "bench --only null-memory,overhead --steps 2000 --repeat 1 --long-steps 20000");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("flm-cosim bench on "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("CPUs (nproc)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("| measurement"), std::string::npos) << r.out;
    for (const char* row :
         {"master overhead, memory recorder every 20th step (2000 steps, 101 samples)",
          "CSV streaming every 20th step (2000 steps, 101 samples)",
          "CSV streaming every step (2000 steps, 2001 samples)", "2000 steps, CSV every 1000th",
          "20000 steps, CSV every 1000th", "<= 100 ns/step"})
        EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
    EXPECT_EQ(r.out.find("flm-cosim paper"), std::string::npos) << "--only still timed the paper";
    EXPECT_EQ(r.out.find("sweep"), std::string::npos) << "--only still timed a sweep";
}

TEST(flm_cosim_bench, lists_its_measurements_and_refuses_unknown_ones) {
    const result help = cosim("help", "bench --help");
    ASSERT_EQ(help.code, 0);
    for (const char* m :
         {"null-memory:", "overhead:", "paper:", "sweep-throughput:", "sweep-memory:", "long-sweep-run:"})
        EXPECT_NE(help.out.find(m), std::string::npos) << m << "\n" << help.out;
    const result bad = cosim("unknown", "bench --only nothing");
    EXPECT_EQ(bad.code, 2) << bad.err;
    EXPECT_NE(bad.err.find("no measurement 'nothing'"), std::string::npos) << bad.err;
}

#if FLM_BENCH_HAVE_PAPER
TEST(flm_cosim_bench, times_a_small_paper_suite) {
    const result r = cosim("paper", "bench --only paper --paper-jobs 1,2 --paper-option=--controllers=PD"
                                    " --paper-option=--lengths=0.5 --paper-option=--stop-time=2.1");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    for (const char* row :
         {"flm-cosim paper --jobs 1, shipped defaults, --no-figures",
          "flm-cosim paper --jobs 2, shipped defaults, --no-figures",
          "flm-cosim paper --jobs 2, shipped defaults, with the figures",
          "flm-cosim paper --jobs 2, --set plant.solver=cvode, --no-figures",
          "flm-cosim paper --jobs 2, --set plant.solver=exact_hold, --no-figures", "< 2 s", "< 3 s"})
        EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
}

// The sweep measurements with tiny sizes: each runs its sweeps to a row of the table.
TEST(flm_cosim_bench, measures_sweeps) {
    const result r =
        cosim("sweeps", "bench --only sweep-throughput,sweep-memory,long-sweep-run --sweep-runs 2"
                        " --memory-runs 5,20 --long-run-time 1");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    for (const char* row :
         {"plant.solver=cvode, 2 runs of 5 s, --jobs 1", "plant.solver=exact_hold, 2 runs of 5 s, --jobs 2",
          "runs/s per core", "x the --jobs 1 rate", "after 5 and 20 runs", "difference < 5.0 MiB",
          "one sweep run of 1 s at 0.1 ms", "< 20.0 MiB"})
        EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
}
#endif

#if FLM_BENCH_HAVE_PAPER
// The peak memory of one sweep run is the child's own: wait4's ru_maxrss of a spawned child also
// counts its parent's peak, so `bench` reported 169 MiB for a 15 MiB run after its large-model
// measurements had grown its own memory.
TEST(sweep_bench, one_run_peak_is_the_childs_own_not_the_benchs) {
    constexpr std::size_t ballast_bytes = 256u << 20;
    std::vector<char> ballast(ballast_bytes);
    for (std::size_t i = 0; i < ballast.size(); i += 4096)
        ballast[i] = static_cast<char>(i);
    const fs::path scratch = fs::path(FLM_BENCH_WORK) / "one_run_peak";
    fs::remove_all(scratch);
    fs::create_directories(scratch);
    const flm::bench::sweep_setup s{
        FLM_COSIM, fs::path(FLM_PAPER_SSP_DIR) / "LQR_L050_nodist.ssp", scratch, {"--stop-time", "2"}};
    const auto r = flm::bench::one_run(s, "run");
    ASSERT_EQ(r.exit_code, 0) << flm::bench::tail_of(scratch / "run.log", 8);
    EXPECT_GT(r.max_rss_kib, 0);
    EXPECT_LT(r.max_rss_kib, 128 * 1024) << "the child's peak includes the 256 MiB of its parent";
    EXPECT_NE(ballast[4096], 1); // keeps the ballast alive until after the run
}
#endif

TEST(flm_cosim_bench, reports_a_failed_paper_run) {
    const result r = cosim("paper_fails", "bench --only paper --paper-jobs 1 --paper-option=--lengths=0.3");
    EXPECT_EQ(r.code, 4) << r.out << r.err;
    EXPECT_NE(r.out.find("failed (exit 2)"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("--lengths"), std::string::npos) << r.err; // the paper's own message, quoted
}

TEST(flm_cosim_bench, refuses_a_missing_null_fmu_and_bad_sizes) {
    const result missing = cosim("missing", "bench --null-fmu no_such.fmu --only overhead");
    EXPECT_EQ(missing.code, 3) << missing.err;
    EXPECT_NE(missing.err.find("no_such.fmu"), std::string::npos) << missing.err;
    const result bad =
        cosim("bad", std::string("bench --null-fmu '") + FLM_NULL_FMU + "' --steps 1.5 --only overhead");
    EXPECT_EQ(bad.code, 2) << bad.err;
}

// memory_recorder stores all-Real samples as doubles (the benchmark's optimisation); a later sample of
// another type must keep every value, with its type, before and after the switch.
TEST(memory_recorder, keeps_every_value_and_its_type_across_the_switch_from_reals) {
    using flm::master::value;
    flm::master::memory_recorder rec;
    rec.started({"x", "flag"}, 0.0, 1.0);
    rec.sample(0.0, {value(1.5), value(2.5)});
    rec.sample(0.5, {value(3.5), value(true)});
    rec.sample(1.0, {value(4.5), value(7)});
    rec.finished();
    ASSERT_EQ(rec.size(), 3u);
    EXPECT_EQ(rec.times(), (std::vector<double>{0.0, 0.5, 1.0}));
    EXPECT_EQ(rec.column("x"), (std::vector<double>{1.5, 3.5, 4.5}));
    EXPECT_EQ(rec.column("flag"), (std::vector<double>{2.5, 1.0, 7.0}));
    EXPECT_EQ(rec.row(0), (std::vector<value>{value(1.5), value(2.5)}));
    EXPECT_EQ(rec.row(1), (std::vector<value>{value(3.5), value(true)}));
    EXPECT_EQ(rec.row(2), (std::vector<value>{value(4.5), value(7)}));
    EXPECT_THROW(rec.row(3), std::out_of_range);
    EXPECT_THROW(rec.sample(1.5, {value(1.0)}), std::invalid_argument); // one value for two headers
    EXPECT_THROW(rec.column("y"), std::out_of_range);
}

// The long run of the memory target: 10^7 steps recording every 1000th to CSV must not need more memory than
// 10^6 steps (release tree; the sanitizer tree runs 10x fewer steps). A positive control shows that
// the measurement sees growth when there is some: the memory recorder at every step keeps every row.
TEST(long_run, peak_memory_is_constant_in_run_length) {
    const long long longer = FLM_BENCH_SANITIZED ? 1'000'000 : 10'000'000;
    const flm::bench::null_loop loop(FLM_NULL_FMU);
    const fs::path csv = fs::path(FLM_BENCH_WORK) / "long.csv";
    fs::create_directories(csv.parent_path());
    const auto a = flm::bench::measure_long_run(loop, longer / 10, 1000, csv);
    const auto b = flm::bench::measure_long_run(loop, longer, 1000, csv);
    ASSERT_EQ(b.steps, longer);
    EXPECT_EQ(b.samples, longer / 1000 + 1);
    if (!b.peak_was_reset)
        GTEST_SKIP() << "the kernel refused to reset the peak RSS (/proc/self/clear_refs)";
    constexpr long long few_mib = 4 * 1024;
    EXPECT_LT(b.peak_kib - a.peak_kib, few_mib)
        << a.steps << " steps: " << a.peak_kib << " KiB, " << b.steps << " steps: " << b.peak_kib << " KiB";

    flm::bench::loop_options keep_all;
    keep_all.steps = 200'000;
    keep_all.record_every = 1;
    keep_all.kind = flm::bench::sink::memory;
    const auto grows = flm::bench::measure_peak(loop, keep_all);
    EXPECT_GT(grows.peak_kib - a.peak_kib, few_mib)
        << "the peak RSS did not see 2*10^5 rows of 8 values kept in memory: the measurement is blind";
}

} // namespace
