// `flm-cosim bench`: a table of measurements, each a row or a few of "what, measured, target, met?".
// Timings are reported, never asserted: a benchmark on a shared machine measures the machine too, so the
// table names it. A new measurement is a function here (its work in a file of master/bench/src) and one
// line in measurements().

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "flm/bench/child_process.hpp"
#include "flm/bench/csv_rows.hpp"
#include "flm/bench/dahlquist_yardstick.hpp"
#include "flm/bench/long_run.hpp"
#include "flm/bench/machine.hpp"
#include "flm/bench/model_load.hpp"
#include "flm/bench/null_loop.hpp"
#include "flm/bench/sweep_bench.hpp"
#include "flm/bench/system_build.hpp"
#include "flm/cli/arguments.hpp"
#include "flm/cli/bench_command.hpp"
#include "flm/master/errors.hpp"
#include "flm/study/files.hpp"

namespace flm::cosim_app {

namespace fs = std::filesystem;
using master::errc;
using master::error;

namespace {

constexpr double overhead_target_ns = 100.0;       // target: at most 0.1 us per step
constexpr double paper_target_s = 2.0;             // target: paper suite with --jobs 2 under 2 s, no figures
constexpr double paper_figures_target_s = 3.0;     // ... and under 3 s with the figures
constexpr long long memory_growth_kib = 4096;      // "constant": less than 4 MiB more for 10x the steps
constexpr long long sweep_growth_kib = 5LL * 1024; // RSS after 10^4 and 10^3 runs differ by less than 5 MB
constexpr long long long_run_peak_kib = 20LL * 1024; // one 200 s run at 0.1 ms under 20 MB
constexpr double model_load_target_s = 2.0;          // target: 200,000 variables load in under 2 s
constexpr double model_load_scaling = 2.5;           // O(n log n): twice the variables at most 2.5x the time
constexpr double csv_row_target_ns = 100.0;          // target: a row of time + one Real in at most 100 ns
constexpr double yardstick_target = 0.7;             // target: simulate at most 0.7x the plain C loop
constexpr double system_build_target_s = 1.0;        // a system of 16,000 components built in under 1 s
constexpr double system_build_scaling = 2.5;         // twice the components: at most 2.5x the time

fs::path self_exe() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path("flm-cosim") : exe;
}

long long whole_number(const parsed_args& args, const std::string& name, long long fallback, long long min) {
    const auto x = args.real(name);
    if (!x)
        return fallback;
    if (*x != std::floor(*x) || *x < static_cast<double>(min) || *x > 1e12)
        throw error(errc::usage, "--" + name + ": expected a whole number >= " + std::to_string(min));
    return static_cast<long long>(*x);
}

std::vector<long long> whole_list(const parsed_args& args, const std::string& name,
                                  std::vector<long long> fallback) {
    const auto text = args.text(name);
    if (!text)
        return fallback;
    std::vector<long long> out;
    std::size_t begin = 0;
    while (begin <= text->size()) {
        const std::size_t end = std::min(text->find(',', begin), text->size());
        const std::string item = text->substr(begin, end - begin);
        char* stop = nullptr;
        const long long n = std::strtoll(item.c_str(), &stop, 10);
        if (item.empty() || *stop != '\0' || n < 1)
            throw error(errc::usage, "--" + name + ": '" + item + "' is not a whole number >= 1");
        out.push_back(n);
        begin = end + 1;
    }
    return out;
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
    std::string target = "-";
    std::string verdict = "-"; ///< "met", "not met", or "-" (no target)
};

std::string fmt(const char* format, double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, x);
    return buf;
}

std::string mib(long long kib) {
    return fmt("%.1f MiB", static_cast<double>(kib) / 1024.0);
}

std::string verdict(bool met) {
    return met ? "met" : "not met";
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// What every measurement may use.
struct context {
    const parsed_args& args;
    fs::path scratch;
    fs::path ssp_dir;
    bool failed = false; ///< a child process failed: the table is incomplete
    /// Notes printed under the table.
    std::vector<std::string> notes;

    void child_failed(const std::string& what, const bench::child_result& r, const fs::path& log) {
        failed = true;
        std::fprintf(stderr, "flm-cosim bench: %s failed (exit %d); its last lines:\n%s", what.c_str(),
                     r.exit_code, bench::tail_of(log, 8).c_str());
    }
};

struct measurement {
    const char* name;
    const char* summary;
    std::function<std::vector<row>(context&)> run;
};

// --- The null FMU: the master's own cost per step, and the memory of a long run.

fs::path null_fmu_of(const context& c) {
    fs::path f =
        c.args.text("null-fmu")
            .value_or(
                flm::study::data_file("bench/null_fmu.fmu", "share/flm-fmu/bench/null_fmu.fmu").string());
    std::error_code ec;
    if (!fs::is_regular_file(f, ec))
        throw error(errc::bad_archive, f.string() +
                                           ": no such FMU file (the build makes it: cmake --build build "
                                           "--target flm_bench_null; or give --null-fmu)");
    return f;
}

/// Runs the loop `repeat` times; the figure is the median CPU time per step (CPU time, because on a shared
/// machine wall time also counts the other processes' turns), the minimum wall time beside it.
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
    row out{what + " (" + std::to_string(o.steps) + " steps, " + std::to_string(samples) + " samples)",
            fmt("%.1f ns/step", m) + fmt(" (wall min %.1f)", best_wall)};
    if (target_ns) {
        out.target = fmt("<= %.0f ns/step", *target_ns);
        out.verdict = verdict(m <= *target_ns);
    }
    return out;
}

std::vector<row> null_memory(context& c) {
    const bench::null_loop loop(null_fmu_of(c));
    const long long long_steps = whole_number(c.args, "long-steps", 10'000'000, 10);
    const auto shorter = bench::measure_long_run(loop, long_steps / 10, 1000, c.scratch / "long_short.csv");
    const auto longer = bench::measure_long_run(loop, long_steps, 1000, c.scratch / "long.csv");
    const long long growth = longer.peak_kib - shorter.peak_kib;
    const std::string kind = longer.peak_was_reset ? "peak RSS" : "process peak RSS (no reset)";
    return {{kind + ", " + std::to_string(shorter.steps) + " steps, CSV every 1000th", mib(shorter.peak_kib)},
            {kind + ", " + std::to_string(longer.steps) + " steps, CSV every 1000th",
             mib(longer.peak_kib) + fmt(" (+%.1f MiB)", static_cast<double>(growth) / 1024.0),
             "growth < " + mib(memory_growth_kib), verdict(growth < memory_growth_kib)}};
}

std::vector<row> overhead(context& c) {
    const bench::null_loop loop(null_fmu_of(c));
    const int repeat = static_cast<int>(whole_number(c.args, "repeat", 5, 1));
    bench::loop_options memory;
    memory.steps = whole_number(c.args, "steps", 1'000'000, 1);
    memory.record_every = 20;
    memory.kind = bench::sink::memory;
    std::vector<row> rows;
    rows.push_back(overhead_row(loop, memory, repeat, "master overhead, memory recorder every 20th step",
                                overhead_target_ns));
    bench::loop_options none = memory;
    none.kind = bench::sink::none;
    rows.push_back(overhead_row(loop, none, repeat, "master overhead, no observer", std::nullopt));
    bench::loop_options csv = memory;
    csv.kind = bench::sink::csv;
    csv.csv_file = c.scratch / "overhead.csv";
    rows.push_back(overhead_row(loop, csv, repeat, "CSV streaming every 20th step", std::nullopt));
    bench::loop_options csv_all = csv;
    csv_all.record_every = 1;
    rows.push_back(overhead_row(loop, csv_all, repeat, "CSV streaming every step", std::nullopt));
    std::error_code ec;
    fs::remove(csv.csv_file, ec);
    c.notes.push_back("ns/step: median CPU time of this thread per step over " + std::to_string(repeat) +
                      " runs (wall-clock minimum beside it).");
    return rows;
}

// --- Reading files: a large modelDescription.xml, a large system.

std::vector<row> model_load(context& c) {
    const auto n = static_cast<std::size_t>(whole_number(c.args, "model-load-variables", 100'000, 10));
    const int repeat = static_cast<int>(whole_number(c.args, "repeat", 5, 1));
    const auto smaller = bench::measure_model_load(n, c.scratch / "model.xml", repeat);
    const auto larger = bench::measure_model_load(2 * n, c.scratch / "model.xml", repeat);
    const double ratio = smaller.cpu_seconds > 0 ? larger.cpu_seconds / smaller.cpu_seconds : 0.0;
    auto label = [](const bench::load_result& r) {
        return "modelDescription.xml load, " + std::to_string(r.variables) + " variables";
    };
    // The absolute target is for 200,000 variables; other sizes are held to the scaling only.
    const bool at_200k = larger.variables == 200'000;
    c.notes.push_back("modelDescription.xml load: least CPU time of this thread over " +
                      std::to_string(repeat) + " loads (wall beside it); the targets are on CPU time.");
    return {{label(smaller), fmt("%.2f s CPU", smaller.cpu_seconds) + fmt(" (wall %.2f)", smaller.seconds)},
            {label(larger),
             fmt("%.2f s CPU", larger.cpu_seconds) + fmt(" (wall %.2f, ", larger.seconds) +
                 fmt("%.2fx the smaller)", ratio),
             fmt("<= %.1fx", model_load_scaling) + (at_200k ? fmt(", < %.0f s", model_load_target_s) : ""),
             verdict(ratio <= model_load_scaling && (!at_200k || larger.cpu_seconds < model_load_target_s))}};
}

std::vector<row> system_build(context& c) {
    const auto n = static_cast<std::size_t>(whole_number(c.args, "system-components", 16000, 4));
    const fs::path null_fmu = null_fmu_of(c);
    const auto half = bench::measure_system_build(null_fmu, c.scratch, n / 2, 3);
    const auto full = bench::measure_system_build(null_fmu, c.scratch, n, 3);
    auto measured = [](const bench::system_build_result& r) {
        return fmt("CPU %.3f s", r.cpu_seconds) + fmt(" (wall %.3f: read ", r.seconds) +
               fmt("%.3f, ", r.read_seconds) + fmt("build %.3f, ", r.build_seconds) +
               fmt("setup %.3f)", r.setup_seconds);
    };
    const std::string n1 = std::to_string(full.components);
    const std::string n2 = std::to_string(half.components);
    // The target is for 16,000 components; a smaller system is reported without one.
    const bool has_target = full.components >= 16000;
    const double ratio = full.cpu_seconds / half.cpu_seconds;
    c.notes.push_back("system build: read_system_file + build_system + the algorithm's setup, minimum CPU "
                      "time of 3 runs (instances made outside it; the wall time of the fastest run beside "
                      "it); the targets are on CPU time.");
    return {{"system build, chain of " + n2 + " null-FMU components", measured(half)},
            {"system build, chain of " + n1 + " null-FMU components", measured(full),
             has_target ? fmt("CPU < %.0f s", system_build_target_s) : "-",
             has_target ? verdict(full.cpu_seconds < system_build_target_s) : "-"},
            {"system build scaling, " + n1 + " / " + n2 + " components", fmt("%.2fx", ratio),
             fmt("<= %.1fx", system_build_scaling), verdict(ratio <= system_build_scaling)}};
}

// --- Writing results: the CSV writer alone, and simulate against a plain C loop.

std::vector<row> csv_writer(context& c) {
    const long long rows_n = whole_number(c.args, "csv-rows", 1'000'000, 1);
    const int repeat = static_cast<int>(whole_number(c.args, "repeat", 5, 1));
    // Run in turns with the formatting floor for the same rows, so that both see the same load.
    std::vector<double> cpu, wall, floor_cpu;
    std::error_code ec;
    for (int i = 0; i < repeat; ++i) {
        const fs::path file = c.scratch / "rows.csv";
        floor_cpu.push_back(bench::measure_format_floor(file, rows_n).cpu_ns_per_row);
        fs::remove(file, ec);
        const auto r = bench::measure_csv_rows(file, rows_n);
        cpu.push_back(r.cpu_ns_per_row);
        wall.push_back(r.wall_ns_per_row);
        fs::remove(file, ec);
    }
    const double m = median(cpu), floor_m = median(floor_cpu);
    c.notes.push_back("ns/row: the CSV writer's sample() calls alone, median CPU time per row; the last "
                      "flush, fsync and rename are not in it.");
    return {{"CSV writer alone, rows of time + 1 Real (" + std::to_string(rows_n) + " rows)",
             fmt("%.1f ns/row", m) + fmt(" (wall min %.1f)", *std::min_element(wall.begin(), wall.end())),
             fmt("<= %.0f ns/row", csv_row_target_ns), verdict(m <= csv_row_target_ns)},
            {"the same rows: 2 std::to_chars + write(2) per 64 KiB, nothing else (the floor)",
             fmt("%.1f ns/row", floor_m) + fmt(" (writer / floor %.2f)", m / floor_m)}};
}

std::vector<row> yardstick(context& c) {
    // The dahlquist fixture is built with the tests (build/tests/.../fixtures/out); or give its path.
    const fs::path fmu = c.args.text("dahlquist-fmu")
                             .value_or((self_exe().parent_path().parent_path() / "tests" / "unit" / "master" /
                                        "fixtures" / "out" / "dahlquist.fmu")
                                           .string());
    const fs::path c_loop =
        c.args.text("c-loop").value_or((self_exe().parent_path() / "flm-dahlquist-loop").string());
    const long long steps = whole_number(c.args, "yardstick-steps", 100'000, 1);
    const int repeat = static_cast<int>(whole_number(c.args, "repeat", 5, 1));
    std::error_code ec;
    if (!fs::is_regular_file(fmu, ec) || !fs::is_regular_file(c_loop, ec))
        return {{"simulate dahlquist / C loop", "not measured: " + fmu.string() + " or " + c_loop.string() +
                                                    " missing (built with the tests)"}};
    const auto y = bench::measure_dahlquist_yardstick(self_exe(), c_loop, fmu, c.scratch, steps, repeat);
    c.notes.push_back("simulate / C loop: medians of the whole processes (start-up, extraction and XML "
                      "included for flm-cosim), the C loop printing every row with printf(\"%.16g\").");
    return {{"simulate dahlquist, " + std::to_string(y.steps) +
                 " steps to CSV, / C loop with printf (whole processes, CPU)",
             fmt("%.2fx", y.cpu_ratio()) + fmt(" (%.1f ms", 1e3 * y.simulate_cpu_seconds) +
                 fmt(" / %.1f ms)", 1e3 * y.loop_cpu_seconds),
             fmt("<= %.1fx", yardstick_target), verdict(y.cpu_ratio() <= yardstick_target)},
            {"the same, wall time", fmt("%.2fx", y.wall_ratio()) +
                                        fmt(" (%.1f ms", 1e3 * y.simulate_seconds) +
                                        fmt(" / %.1f ms)", 1e3 * y.loop_seconds)}};
}

// --- The paper's study as shipped, with the figures, and with each plant solver.

std::vector<row> paper(context& c) {
    struct variant {
        std::string label;
        unsigned jobs;
        bool figures;
        std::vector<std::string> options;
    };
    std::vector<variant> variants;
    for (const long long jobs : whole_list(c.args, "paper-jobs", {1, 2}))
        variants.push_back({"shipped defaults, --no-figures", static_cast<unsigned>(jobs), false, {}});
    variants.push_back({"shipped defaults, with the figures", 2, true, {}});
    for (const char* solver : {"cvode", "exact_hold"})
        variants.push_back({std::string("--set plant.solver=") + solver + ", --no-figures",
                            2,
                            false,
                            {"--set", std::string("plant.solver=") + solver}});
    std::vector<row> rows;
    std::optional<double> without_figures;
    int k = 0;
    for (const auto& v : variants) {
        const std::string tag = "paper_" + std::to_string(k++);
        const fs::path out = c.scratch / tag;
        const fs::path log = c.scratch / (tag + ".log");
        std::vector<std::string> a = {"paper", "--jobs", std::to_string(v.jobs), "--out", out.string()};
        if (!v.figures)
            a.push_back("--no-figures");
        a.insert(a.end(), v.options.begin(), v.options.end());
        for (const auto& o : c.args.all("paper-option"))
            a.push_back(o);
        const auto r = bench::run_timed(self_exe(), a, log);
        row pr{"flm-cosim paper --jobs " + std::to_string(v.jobs) + ", " + v.label,
               fmt("%.2f s", r.seconds) + fmt(" (CPU %.2f s)", r.cpu_seconds)};
        if (r.exit_code != 0) {
            c.child_failed("flm-cosim paper (" + v.label + ")", r, log);
            pr.measured = "failed (exit " + std::to_string(r.exit_code) + ")";
        } else if (v.jobs == 2 && v.options.empty()) {
            const double target = v.figures ? paper_figures_target_s : paper_target_s;
            pr.target = fmt("< %.0f s", target);
            pr.verdict = verdict(r.seconds < target);
            if (!v.figures)
                without_figures = r.seconds;
            else if (without_figures)
                pr.measured += fmt(", figures %+.2f s", r.seconds - *without_figures);
        }
        rows.push_back(pr);
    }
    c.notes.push_back(
        "paper: wall time of the child process, its CPU time (all threads) beside it; the targets are "
        "on wall time.");
    return rows;
}

// --- Sweeps on the paper's LQR system.

bench::sweep_setup sweep_setup_of(const context& c, const std::string& solver,
                                  std::vector<std::string> more = {}) {
    bench::sweep_setup s{self_exe(), c.ssp_dir / "LQR_L050_nodist.ssp", c.scratch, {}};
    std::error_code ec;
    if (!fs::is_regular_file(s.system, ec))
        throw error(errc::bad_system,
                    s.system.string() + ": no such file (the build generates it; or give --ssp-dir)");
    if (!solver.empty())
        s.options = {"--set", "plant.solver=" + solver};
    s.options.insert(s.options.end(), more.begin(), more.end());
    return s;
}

std::vector<row> sweep_throughput(context& c) {
    const auto runs = static_cast<std::size_t>(whole_number(c.args, "sweep-runs", 8, 2));
    std::vector<row> rows;
    for (const char* solver : {"cvode", "exact_hold"}) {
        const auto s = sweep_setup_of(c, solver, {"--output-interval", "0.002"});
        std::optional<double> one;
        for (const std::size_t jobs : {1u, 2u}) {
            const std::string name = std::string("throughput_") + solver + "_" + std::to_string(jobs);
            const auto t = bench::time_sweep(s, runs, jobs, name);
            row r{"sweep, LQR system, plant.solver=" + std::string(solver) + ", " + std::to_string(runs) +
                      " runs of 5 s, --jobs " + std::to_string(jobs),
                  fmt("%.2f runs/s", t.runs_per_second()) + fmt(" (%.2f s, ", t.child.seconds) +
                      fmt("CPU %.2f s)", t.child.cpu_seconds)};
            if (t.child.exit_code != 0) {
                c.child_failed(r.what, t.child, c.scratch / (name + ".log"));
                r.measured = "failed (exit " + std::to_string(t.child.exit_code) + ")";
            } else if (jobs == 1) {
                one = t.child.seconds;
                r.measured += fmt(", %.2f runs/s per core", static_cast<double>(runs) / t.child.cpu_seconds);
            } else if (one) {
                r.measured += fmt(", %.2fx the --jobs 1 rate", *one / t.child.seconds);
            }
            rows.push_back(r);
        }
    }
    c.notes.push_back(
        "sweep throughput: wall time of the child; per core = runs per CPU-second; the --jobs 2 scaling "
        "is the wall-time ratio of one run of each (it was 1.94x on an idle machine).");
    return rows;
}

std::vector<row> sweep_memory(context& c) {
    const auto counts = whole_list(c.args, "memory-runs", {1000, 10000});
    if (counts.size() != 2 || counts[0] >= counts[1])
        throw error(errc::usage, "--memory-runs: expected A,B with A < B");
    const auto s = sweep_setup_of(c, "", {"--stop-time", "0.01"});
    const auto m = bench::measure_sweep_memory(s, 10'000'000, static_cast<std::size_t>(counts[0]),
                                               static_cast<std::size_t>(counts[1]), 2);
    const std::string what = "sweep RSS, 10^7-point grid (LQR, 0.01 s runs, --jobs 2), after " +
                             std::to_string(counts[0]) + " and " + std::to_string(counts[1]) + " runs";
    if (!m.reached) {
        c.child_failed(what, m.child, c.scratch / "sweep_memory.log");
        return {{what, "failed before the second reading"}};
    }
    const long long growth = m.second_kib - m.first_kib;
    return {{what,
             mib(m.first_kib) + ", " + mib(m.second_kib) +
                 fmt(" (%+.2f MiB)", static_cast<double>(growth) / 1024.0),
             "difference < " + mib(sweep_growth_kib), verdict(std::llabs(growth) < sweep_growth_kib)}};
}

std::vector<row> long_sweep_run(context& c) {
    const long long seconds = whole_number(c.args, "long-run-time", 200, 1);
    const auto s = sweep_setup_of(c, "exact_hold", {"--stop-time", std::to_string(seconds)});
    const auto r = bench::one_run(s, "long_run");
    const std::string what = "one sweep run of " + std::to_string(seconds) +
                             " s at 0.1 ms, every step recorded (" + std::to_string(seconds * 10000) +
                             " samples), peak RSS";
    if (r.exit_code != 0) {
        c.child_failed(what, r, c.scratch / "long_run.log");
        return {{what, "failed (exit " + std::to_string(r.exit_code) + ")"}};
    }
    return {{what, mib(r.max_rss_kib) + fmt(" (%.1f s)", r.seconds), "< " + mib(long_run_peak_kib),
             verdict(r.max_rss_kib < long_run_peak_kib)}};
}

const std::vector<measurement>& measurements() {
    static const std::vector<measurement> table = {
        {"null-memory", "peak memory of a long null-FMU run against one ten times shorter", null_memory},
        {"overhead", "the master's cost per step on two null-FMU instances, in memory and to CSV", overhead},
        {"model-load", "load time of generated modelDescription.xml files of N and 2N variables", model_load},
        {"system-build", "time to read and build chains of N/2 and N null-FMU components", system_build},
        {"csv-writer", "the CSV writer alone on rows of time + 1 Real, beside the formatting floor",
         csv_writer},
        {"yardstick", "flm-cosim simulate of the dahlquist fixture against a plain C loop over its binary",
         yardstick},
        {"paper", "flm-cosim paper: --jobs 1 and 2, with the figures, and with each plant solver", paper},
        {"sweep-throughput",
         "sweep runs per second of the paper's LQR system with each plant solver, 1 and 2 jobs",
         sweep_throughput},
        {"sweep-memory", "sweep RSS after 10^3 and 10^4 runs of a 10^7-point grid (stopped with SIGTERM)",
         sweep_memory},
        {"long-sweep-run", "peak memory of one 200 s sweep run at 0.1 ms", long_sweep_run},
    };
    return table;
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

std::string measurement_list() {
    std::string s;
    for (const auto& m : measurements())
        s += "  " + std::string(m.name) + ": " + m.summary + "\n";
    return s;
}

} // namespace

int run_bench(const std::vector<std::string>& argv) {
    const std::vector<option_spec> specs = {
        {"only", "A,B,...", "run only these measurements (names below; default: all)"},
        {"skip", "A,B,...", "leave these measurements out"},
        {"no-paper", nullptr, "skip the flm-cosim paper timing (as --skip paper)"},
        {"null-fmu", "FILE", "the null FMU (default: the build's bench/null_fmu.fmu, or the installed one)"},
        {"ssp-dir", "DIR", "folder of the paper's generated systems (default: as flm-cosim paper finds it)"},
        {"steps", "N", "overhead: steps of each run (default 1000000)"},
        {"repeat", "R", "overhead: runs per figure; the median is reported (default 5)"},
        {"long-steps", "N", "null-memory: steps of the long run; the short run has N/10 (default 10000000)"},
        {"model-load-variables", "N",
         "model-load: variables of the smaller generated modelDescription.xml; the larger has 2N (default "
         "100000)"},
        {"system-components", "N", "system-build: components of the larger chain (default 16000)"},
        {"csv-rows", "N", "csv-writer: rows written (default 1000000)"},
        {"dahlquist-fmu", "FILE", "yardstick: the dahlquist fixture FMU (default: the build's test fixture)"},
        {"c-loop", "FILE", "yardstick: the plain C loop (default: flm-dahlquist-loop beside flm-cosim)"},
        {"yardstick-steps", "N", "yardstick: steps (default 100000)"},
        {"paper-jobs", "A,B,...", "paper: --jobs values to time the shipped defaults with (default 1,2)"},
        {"paper-option", "OPTION",
         "paper: extra option passed to flm-cosim paper, e.g. --paper-option=--lengths=0.5", true},
        {"sweep-runs", "N", "sweep-throughput: runs of each timed sweep (default 8)"},
        {"memory-runs", "A,B", "sweep-memory: finished runs at the two readings (default 1000,10000)"},
        {"long-run-time", "T", "long-sweep-run: seconds simulated (default 200)"},
        {"out", "DIR",
         "keep the scratch files (CSV, results and logs) in DIR (default: a temporary folder, removed)"},
    };
    const auto args = parse_args(argv, specs);
    const std::string usage = "flm-cosim bench [options]";
    if (args.help) {
        std::cout << help_text(
            usage,
            "Runs the measurements below and prints a table with each target and whether it is "
            "met. Exit 0 when\nevery measurement ran, whether or not the targets are met.\n\n"
            "measurements:\n" +
                measurement_list(),
            specs);
        return 0;
    }
    if (!args.positional.empty())
        throw error(errc::usage, "usage: " + usage);
    const auto names = [&](const char* option) {
        std::vector<std::string> out;
        const auto text = args.text(option);
        if (!text)
            return out;
        std::size_t begin = 0;
        while (begin <= text->size()) {
            const std::size_t end = std::min(text->find(',', begin), text->size());
            out.push_back(text->substr(begin, end - begin));
            const bool known = std::any_of(measurements().begin(), measurements().end(),
                                           [&](const auto& m) { return out.back() == m.name; });
            if (!known)
                throw error(errc::usage, std::string("--") + option + ": no measurement '" + out.back() +
                                             "' (flm-cosim bench --help lists them)");
            begin = end + 1;
        }
        return out;
    };
    const auto only = names("only");
    auto skip = names("skip");
    if (args.flag("no-paper"))
        skip.push_back("paper");
    const auto wanted = [&](const measurement& m) {
        return (only.empty() || std::find(only.begin(), only.end(), m.name) != only.end()) &&
               std::find(skip.begin(), skip.end(), m.name) == skip.end();
    };
    for (const char* n : {"steps", "repeat", "long-steps", "sweep-runs", "long-run-time",
                          "model-load-variables", "system-components", "csv-rows", "yardstick-steps"})
        (void)whole_number(args, n, 1, 1); // every size checked before the first measurement
    (void)whole_list(args, "paper-jobs", {1});
    const bool need_null = std::any_of(measurements().begin(), measurements().end(), [&](const auto& m) {
        const std::string name = m.name;
        return wanted(m) && (name == "null-memory" || name == "overhead" || name == "system-build");
    });
    scratch_dir scratch(args.text("out"));
    context c{args,
              scratch.path(),
              args.text("ssp-dir").value_or(
                  flm::study::data_file("examples/paper", "share/flm-fmu/paper").string()),
              false,
              {}};
    if (need_null)
        (void)null_fmu_of(c);

    std::printf("flm-cosim bench on %s\n\n", bench::machine_description().c_str());
    std::fflush(stdout);
    std::vector<row> rows;
    for (const auto& m : measurements()) {
        if (!wanted(m))
            continue;
        std::fprintf(stderr, "flm-cosim bench: %s ...\n", m.name);
        for (auto& r : m.run(c))
            rows.push_back(std::move(r));
    }
    print_table(rows);
    std::printf("\n");
    for (const auto& n : c.notes)
        std::printf("%s\n", n.c_str());
    std::printf("FMU steps (plant, controllers): the Google Benchmark programs of tests/bench "
                "(bash tests/bench/run.sh runs everything).\n");
    if (c.failed)
        throw error(errc::model_error, "a measured run failed; the table above is incomplete");
    return 0;
}

subcommand bench_command() {
    return {"bench", "measure the master's overhead, sweeps and the paper suite", run_bench};
}

} // namespace flm::cosim_app
