// `flm-cosim bench`: measures the master's overhead per step on the null FMU (memory recorder and
// CSV), the peak memory of a long run against a run ten times shorter, and the wall time of
// `flm-cosim paper` (simulation and metrics, no figures) with --jobs 1 and 2; prints a table with
// each target and whether it is met. Timings are reported, never asserted: a benchmark on a shared
// machine measures the machine too, so the table names it.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "flm/bench/csv_rows.hpp"
#include "flm/bench/dahlquist_yardstick.hpp"
#include "flm/bench/long_run.hpp"
#include "flm/bench/machine.hpp"
#include "flm/bench/model_load.hpp"
#include "flm/bench/null_loop.hpp"
#include "flm/bench/paper_timing.hpp"
#include "flm/bench/system_build.hpp"
#include "flm/cli/arguments.hpp"
#include "flm/cli/bench_command.hpp"
#include "flm/master/errors.hpp"

namespace flm::cosim_app {

namespace fs = std::filesystem;
using master::errc;
using master::error;

namespace {

constexpr double overhead_target_ns = 100.0;  // target: at most 0.1 us per step
constexpr double paper_target_s = 2.0;        // target: paper suite with --jobs 2 under 2 s
constexpr long long memory_growth_kib = 4096; // "constant": less than 4 MiB more for 10x the steps
constexpr double model_load_target_s = 2.0;   // target: 200,000 variables load in under 2 s
constexpr double model_load_scaling = 2.5;    // O(n log n): twice the variables at most 2.5x the time
constexpr double csv_row_target_ns = 100.0;   // target: a row of time + one Real in at most 100 ns
constexpr double yardstick_target = 0.7;      // target: simulate at most 0.7x the plain C loop
constexpr double system_build_target_s = 1.0; // a system of 16,000 components built in under 1 s
constexpr double system_build_scaling = 2.5;  // twice the components: at most 2.5x the time

fs::path self_exe() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path("flm-cosim") : exe;
}

fs::path default_null_fmu() {
    // build/bin/flm-cosim -> build/tests/unit/master/fixtures/out/null_fmu.fmu (the fixture's build place)
    return self_exe().parent_path().parent_path() / "tests" / "unit" / "master" / "fixtures" / "out" /
           "null_fmu.fmu";
}

long long whole_number(const parsed_args& args, const std::string& name, long long fallback, long long min) {
    const auto x = args.real(name);
    if (!x)
        return fallback;
    if (*x != std::floor(*x) || *x < static_cast<double>(min) || *x > 1e12)
        throw error(errc::usage, "--" + name + ": expected a whole number >= " + std::to_string(min));
    return static_cast<long long>(*x);
}

/// A temporary folder, removed on destruction unless kept.
class scratch_dir {
public:
    explicit scratch_dir(std::optional<std::string> wanted) {
        if (wanted) {
            path_ = *wanted;
            keep_ = true;
            std::error_code ec;
            fs::create_directories(path_, ec);
            if (ec)
                throw error(errc::io_error, path_.string() + ": cannot create (" + ec.message() + ")");
            return;
        }
        std::string pattern = (fs::temp_directory_path() / "flm-bench-XXXXXX").string();
        if (mkdtemp(pattern.data()) == nullptr)
            throw error(errc::io_error, pattern + ": cannot create a temporary folder");
        path_ = pattern;
    }
    ~scratch_dir() {
        if (!keep_) {
            std::error_code ec;
            fs::remove_all(path_, ec);
        }
    }
    scratch_dir(const scratch_dir&) = delete;
    scratch_dir& operator=(const scratch_dir&) = delete;
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
    bool keep_ = false;
};

struct row {
    std::string what;
    std::string measured;
    std::string target;
    std::string verdict; ///< "met", "not met", or "-" (no target)
};

std::string fmt(const char* format, double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, x);
    return buf;
}

std::string mib(long long kib) {
    return fmt("%.1f MiB", static_cast<double>(kib) / 1024.0);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Runs the loop `repeat` times; the figure is the median CPU time per step (CPU time, because on
/// a shared machine wall time also counts the other processes' turns), the minimum wall time beside it.
row overhead_row(const bench::null_loop& loop, const bench::loop_options& o, int repeat,
                 const std::string& what, std::optional<double> target_ns) {
    std::vector<double> cpu;
    double best_wall = 1e300;
    long long samples = 0;
    for (int i = 0; i < repeat; ++i) {
        if (o.kind == bench::sink::csv) {
            std::error_code ec;
            fs::remove(o.csv_file, ec);
        }
        const auto r = loop.run(o);
        cpu.push_back(r.cpu_ns_per_step());
        best_wall = std::min(best_wall, r.ns_per_step());
        samples = r.samples;
    }
    const double m = median(cpu);
    std::string label = what;
    label += " (" + std::to_string(o.steps) + " steps, " + std::to_string(samples) + " samples)";
    std::string measured = fmt("%.1f ns/step", m);
    measured += fmt(" (wall min %.1f)", best_wall);
    if (!target_ns)
        return {label, measured, std::string(1, '-'), std::string(1, '-')};
    return {label, measured, fmt("<= %.0f ns/step", *target_ns),
            std::string(m <= *target_ns ? "met" : "not met")};
}

void print_table(const std::vector<row>& rows) {
    std::size_t w[3] = {11, 8, 6};
    for (const auto& r : rows) {
        w[0] = std::max(w[0], r.what.size());
        w[1] = std::max(w[1], r.measured.size());
        w[2] = std::max(w[2], r.target.size());
    }
    auto line = [&](const std::string& a, const std::string& b, const std::string& c, const std::string& d) {
        std::printf("| %-*s | %-*s | %-*s | %s\n", static_cast<int>(w[0]), a.c_str(), static_cast<int>(w[1]),
                    b.c_str(), static_cast<int>(w[2]), c.c_str(), d.c_str());
    };
    line("measurement", "measured", "target", "result");
    line(std::string(w[0], '-'), std::string(w[1], '-'), std::string(w[2], '-'), "------");
    for (const auto& r : rows)
        line(r.what, r.measured, r.target, r.verdict);
}

} // namespace

int run_bench(const std::vector<std::string>& argv) {
    const std::vector<option_spec> specs = {
        {"null-fmu", "FILE",
         "the null FMU (default: the build's tests/unit/master/fixtures/out/null_fmu.fmu)"},
        {"dahlquist-fmu", "FILE",
         "the dahlquist fixture FMU of the yardstick (default: beside the null FMU)"},
        {"c-loop", "FILE", "the yardstick's plain C loop (default: flm-dahlquist-loop beside flm-cosim)"},
        {"csv-rows", "N", "rows of time + one Real written by the CSV writer alone (default 1000000)"},
        {"yardstick-steps", "N", "steps of the simulate / C loop yardstick (default 100000)"},
        {"steps", "N", "steps of each overhead run (default 1000000)"},
        {"repeat", "R", "overhead runs per figure; the median is reported (default 5)"},
        {"long-steps", "N", "steps of the long run; the short run has N/10 (default 10000000)"},
        {"model-load-variables", "N",
         "variables of the smaller generated modelDescription.xml whose load is timed; the larger has 2N "
         "(default 100000)"},
        {"system-components", "N",
         "components of the large system built (default 16000; also half as many for the scaling)"},
        {"no-paper", nullptr, "skip the flm-cosim paper timing"},
        {"paper-jobs", "A,B,...", "--jobs values to time the paper suite with (default 1,2)"},
        {"paper-option", "OPTION",
         "extra option passed to flm-cosim paper, e.g. --paper-option=--lengths=0.5", true},
        {"out", "DIR",
         "keep the scratch files (CSV, paper results and logs) in DIR (default: a temporary "
         "folder, removed)"},
    };
    const auto args = parse_args(argv, specs);
    const std::string usage = "flm-cosim bench [options]";
    if (args.help) {
        std::cout << help_text(
            usage,
            "Measures the master's overhead per step (two null-FMU instances, 4 reals each way, recording\n"
            "every 20th step in memory; then to CSV), the peak memory of a long run (recording every\n"
            "1000th step to CSV) against one ten times shorter, the load time of a generated\n"
            "modelDescription.xml of 100,000 and 200,000 variables, the wall time of `flm-cosim paper\n"
            "--no-figures` with --jobs 1 and 2, the CSV writer alone on rows of time + 1 Real,\n"
            "`flm-cosim simulate` of the dahlquist fixture (every step to CSV) against a plain C loop over "
            "the\n"
            "same binary printing each row with printf, and the time to build systems of 8000 and 16000\n"
            "components (a chain of null FMUs). Prints a table with each target and whether it is met.\n"
            "Exit 0 when every measurement ran, whether or not the targets are met.",
            specs);
        return 0;
    }
    if (!args.positional.empty())
        throw error(errc::usage, "usage: " + usage);
    const fs::path null_fmu = args.text("null-fmu").value_or(default_null_fmu().string());
    const long long steps = whole_number(args, "steps", 1'000'000, 1);
    const int repeat = static_cast<int>(whole_number(args, "repeat", 5, 1));
    const long long long_steps = whole_number(args, "long-steps", 10'000'000, 10);
    const auto load_variables =
        static_cast<std::size_t>(whole_number(args, "model-load-variables", 100'000, 10));
    const long long csv_rows = whole_number(args, "csv-rows", 1'000'000, 1);
    const long long yardstick_steps = whole_number(args, "yardstick-steps", 100'000, 1);
    const auto system_components =
        static_cast<std::size_t>(whole_number(args, "system-components", 16000, 4));
    std::vector<unsigned> paper_jobs = {1, 2};
    if (auto j = args.text("paper-jobs")) {
        paper_jobs.clear();
        std::size_t begin = 0;
        while (begin <= j->size()) {
            const std::size_t end = std::min(j->find(',', begin), j->size());
            const std::string item = j->substr(begin, end - begin);
            char* stop = nullptr;
            const unsigned long n = std::strtoul(item.c_str(), &stop, 10);
            if (item.empty() || *stop != '\0' || n < 1 || n > 256)
                throw error(errc::usage, "--paper-jobs: '" + item + "' is not a whole number from 1 to 256");
            paper_jobs.push_back(static_cast<unsigned>(n));
            begin = end + 1;
        }
    }
    std::error_code ec;
    if (!fs::is_regular_file(null_fmu, ec))
        throw error(errc::bad_archive, null_fmu.string() +
                                           ": no such FMU file (the null FMU is built with the tests: cmake "
                                           "--build build --target flm_master_fixtures; or give --null-fmu)");
    scratch_dir scratch(args.text("out"));
    const fs::path dahlquist_fmu =
        args.text("dahlquist-fmu").value_or((null_fmu.parent_path() / "dahlquist.fmu").string());
    const fs::path c_loop =
        args.text("c-loop").value_or((self_exe().parent_path() / "flm-dahlquist-loop").string());

    std::printf("flm-cosim bench on %s\n", bench::machine_description().c_str());
    std::printf("null FMU: %s\n\n", null_fmu.string().c_str());
    std::fflush(stdout);
    const bench::null_loop loop(null_fmu);
    std::vector<row> rows;

    // Long runs first, while the process is small: the peak is reset before each run anyway.
    {
        const auto shorter =
            bench::measure_long_run(loop, long_steps / 10, 1000, scratch.path() / "long_short.csv");
        const auto longer = bench::measure_long_run(loop, long_steps, 1000, scratch.path() / "long.csv");
        const long long growth = longer.peak_kib - shorter.peak_kib;
        const std::string kind = longer.peak_was_reset ? "peak RSS" : "process peak RSS (no reset)";
        rows.push_back({kind + ", " + std::to_string(shorter.steps) + " steps, CSV every 1000th",
                        mib(shorter.peak_kib), "-", "-"});
        rows.push_back({kind + ", " + std::to_string(longer.steps) + " steps, CSV every 1000th",
                        mib(longer.peak_kib) + fmt(" (+%.1f MiB)", static_cast<double>(growth) / 1024.0),
                        "growth < " + mib(memory_growth_kib),
                        growth < memory_growth_kib ? "met" : "not met"});
    }

    bench::loop_options memory;
    memory.steps = steps;
    memory.record_every = 20;
    memory.kind = bench::sink::memory;
    rows.push_back(overhead_row(loop, memory, repeat, "master overhead, memory recorder every 20th step",
                                overhead_target_ns));
    bench::loop_options none = memory;
    none.kind = bench::sink::none;
    rows.push_back(overhead_row(loop, none, repeat, "master overhead, no observer", std::nullopt));
    bench::loop_options csv = memory;
    csv.kind = bench::sink::csv;
    csv.csv_file = scratch.path() / "overhead.csv";
    rows.push_back(overhead_row(loop, csv, repeat, "CSV streaming every 20th step", std::nullopt));
    bench::loop_options csv_all = csv;
    csv_all.record_every = 1;
    rows.push_back(overhead_row(loop, csv_all, repeat, "CSV streaming every step", std::nullopt));
    fs::remove(csv.csv_file, ec);

    // Loading a generated modelDescription.xml of N and 2N variables (reader and name lookups).
    {
        const auto smaller = bench::measure_model_load(load_variables, scratch.path() / "model.xml", repeat);
        const auto larger =
            bench::measure_model_load(2 * load_variables, scratch.path() / "model.xml", repeat);
        const double ratio = smaller.cpu_seconds > 0 ? larger.cpu_seconds / smaller.cpu_seconds : 0.0;
        auto label = [](const bench::load_result& r) {
            return "modelDescription.xml load, " + std::to_string(r.variables) + " variables";
        };
        rows.push_back({label(smaller),
                        fmt("%.2f s CPU", smaller.cpu_seconds) + fmt(" (wall %.2f)", smaller.seconds), "-",
                        "-"});
        const bool at_200k = larger.variables == 200'000;
        const bool met =
            ratio <= model_load_scaling && (!at_200k || larger.cpu_seconds < model_load_target_s);
        rows.push_back(
            {label(larger),
             fmt("%.2f s CPU", larger.cpu_seconds) + fmt(" (wall %.2f, ", larger.seconds) +
                 fmt("%.2fx the smaller)", ratio),
             fmt("<= %.1fx", model_load_scaling) + (at_200k ? fmt(", < %.0f s", model_load_target_s) : ""),
             met ? "met" : "not met"});
    }
    // The CSV writer alone, on the most common row (time and one Real), beside the formatting floor
    // for the same rows; run in turns, so that both see the same load.
    {
        std::vector<double> cpu, wall, floor_cpu;
        for (int i = 0; i < repeat; ++i) {
            const fs::path file = scratch.path() / "rows.csv";
            floor_cpu.push_back(bench::measure_format_floor(file, csv_rows).cpu_ns_per_row);
            fs::remove(file, ec);
            const auto r = bench::measure_csv_rows(file, csv_rows);
            cpu.push_back(r.cpu_ns_per_row);
            wall.push_back(r.wall_ns_per_row);
            fs::remove(file, ec);
        }
        const double m = median(cpu), floor_m = median(floor_cpu);
        rows.push_back(
            {"CSV writer alone, rows of time + 1 Real (" + std::to_string(csv_rows) + " rows)",
             fmt("%.1f ns/row", m) + fmt(" (wall min %.1f)", *std::min_element(wall.begin(), wall.end())),
             fmt("<= %.0f ns/row", csv_row_target_ns), m <= csv_row_target_ns ? "met" : "not met"});
        rows.push_back({"the same rows: 2 std::to_chars + write(2) per 64 KiB, nothing else (the floor)",
                        fmt("%.1f ns/row", floor_m) + fmt(" (writer / floor %.2f)", m / floor_m), "-", "-"});
    }
    // The whole process against a plain C loop over the same binary.
    if (fs::is_regular_file(dahlquist_fmu, ec) && fs::is_regular_file(c_loop, ec)) {
        const auto y = bench::measure_dahlquist_yardstick(self_exe(), c_loop, dahlquist_fmu, scratch.path(),
                                                          yardstick_steps, repeat);
        rows.push_back({"simulate dahlquist, " + std::to_string(y.steps) +
                            " steps to CSV, / C loop with printf (whole processes, CPU)",
                        fmt("%.2fx", y.cpu_ratio()) + fmt(" (%.1f ms", 1e3 * y.simulate_cpu_seconds) +
                            fmt(" / %.1f ms)", 1e3 * y.loop_cpu_seconds),
                        fmt("<= %.1fx", yardstick_target),
                        y.cpu_ratio() <= yardstick_target ? "met" : "not met"});
        rows.push_back({"the same, wall time",
                        fmt("%.2fx", y.wall_ratio()) + fmt(" (%.1f ms", 1e3 * y.simulate_seconds) +
                            fmt(" / %.1f ms)", 1e3 * y.loop_seconds),
                        "-", "-"});
    } else {
        rows.push_back({"simulate dahlquist / C loop",
                        "not measured: " + dahlquist_fmu.string() + " or " + c_loop.string() +
                            " missing (built with the tests)",
                        "-", "-"});
    }
    {
        const auto half = bench::measure_system_build(null_fmu, scratch.path(), system_components / 2, 3);
        const auto full = bench::measure_system_build(null_fmu, scratch.path(), system_components, 3);
        auto measured = [](const bench::system_build_result& r) {
            return fmt("CPU %.3f s", r.cpu_seconds) + fmt(" (wall %.3f: read ", r.seconds) +
                   fmt("%.3f, ", r.read_seconds) + fmt("build %.3f, ", r.build_seconds) +
                   fmt("setup %.3f)", r.setup_seconds);
        };
        const std::string n = std::to_string(full.components);
        const std::string n2 = std::to_string(half.components);
        rows.push_back({"system build, chain of " + n2 + " null-FMU components", measured(half), "-", "-"});
        // The target is for 16,000 components; a smaller system is reported without one.
        const bool has_target = full.components >= 16000;
        rows.push_back({"system build, chain of " + n + " null-FMU components", measured(full),
                        has_target ? fmt("CPU < %.0f s", system_build_target_s) : "-",
                        has_target ? (full.cpu_seconds < system_build_target_s ? "met" : "not met") : "-"});
        const double ratio = full.cpu_seconds / half.cpu_seconds;
        rows.push_back({"system build scaling, " + n + " / " + n2 + " components", fmt("%.2fx", ratio),
                        fmt("<= %.1fx", system_build_scaling),
                        ratio <= system_build_scaling ? "met" : "not met"});
    }

    bool paper_failed = false;
    if (!args.flag("no-paper")) {
        for (unsigned jobs : paper_jobs) {
            const fs::path out = scratch.path() / ("paper_jobs" + std::to_string(jobs));
            const fs::path log = scratch.path() / ("paper_jobs" + std::to_string(jobs) + ".log");
            std::vector<std::string> pargs = {"paper", "--no-figures", "--jobs", std::to_string(jobs),
                                              "--out", out.string()};
            for (const auto& o : args.all("paper-option"))
                pargs.push_back(o);
            const auto r = bench::run_timed(self_exe(), pargs, log);
            row pr{"flm-cosim paper --no-figures --jobs " + std::to_string(jobs) +
                       " (simulation and metrics)",
                   fmt("%.2f s", r.seconds) + fmt(" (CPU %.2f s)", r.cpu_seconds), "-", "-"};
            if (r.exit_code != 0) {
                paper_failed = true;
                pr.measured = "failed (exit " + std::to_string(r.exit_code) + ")";
                std::fprintf(stderr, "flm-cosim bench: flm-cosim paper --jobs %u failed; its last lines:\n%s",
                             jobs, bench::tail_of(log, 8).c_str());
            } else if (jobs == 2) {
                pr.target = fmt("< %.0f s", paper_target_s);
                pr.verdict = r.seconds < paper_target_s ? "met" : "not met";
            }
            rows.push_back(pr);
        }
    }
    print_table(rows);
    std::printf(
        "\nns/step: median CPU time of this thread per step over %d runs (wall-clock minimum beside it); the "
        "CSV\n"
        "streaming rows record 2 null instances x 4 Reals (time + 8 Reals a row).\n"
        "ns/row: the CSV writer's sample() calls alone, median CPU time per row; the last flush, fsync and\n"
        "rename are not in it. simulate / C loop: medians of the whole processes (start-up, extraction and\n"
        "XML included for flm-cosim), the C loop printing every row with printf(\"%%.16g\").\n"
        "paper: wall time of the child process, its CPU time (all threads) beside it; the target is on wall "
        "time.\n"
        "modelDescription.xml load: least CPU time of this thread over %d loads (wall beside it); the "
        "targets "
        "are on CPU time.\n"
        "system build: read_system_file + build_system + the algorithm's setup, minimum CPU time of 3 runs "
        "(instances made\noutside it; the wall time of the fastest run beside it); the targets are on CPU "
        "time.\n"
        "FMU steps (plant, controllers): the Google Benchmark programs of tests/bench "
        "(bash tests/bench/run.sh runs everything).\n",
        repeat, repeat);
    if (paper_failed)
        throw error(errc::model_error, "flm-cosim paper failed; the table above is incomplete");
    return 0;
}

subcommand bench_command() {
    return {"bench", "measure the master's overhead, the FMUs' steps and the paper suite", run_bench};
}

} // namespace flm::cosim_app
