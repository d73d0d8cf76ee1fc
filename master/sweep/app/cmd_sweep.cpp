// `flm-cosim sweep SYSTEM.ssd|.ssp --vary inst.var=START:STOP:COUNT ... --out DIR`: one system
// run many times over varied parameters, each run with its own FMU instances, runs in parallel
// (--jobs), the paper's metrics per run in DIR/sweep.csv. If any run fails, DIR/sweep.csv is not
// written: DIR/sweep.partial.csv has every row (failed ones with empty metrics), a `# FAILED:` line per
// failed run and a last `# INCOMPLETE:` line, and the exit code is 4.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>

#include "flm/cli/arguments.hpp"
#include "flm/cli/common.hpp"
#include "flm/cli/sweep_commands.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/ssp_reader.hpp"
#include "flm/sweep/manifest.hpp"
#include "flm/sweep/runner.hpp"
#include "flm/sweep/sweep_definition.hpp"
#include "flm/sweep/sweep_table.hpp"

namespace flm::cosim_app {

using namespace flm::master;
using namespace flm::sweep;
namespace fs = std::filesystem;

namespace {

const char* const description_text =
    "Runs one system many times over varied parameters and writes DIR/sweep.csv: run_index, one column\n"
    "per varied instance.variable, then the paper's metrics (Tr_s, Ts_s, OS_pct, ess_rad, RMSE_rad, RI,\n"
    "vib_p2p_rad, vib_stable_s, dist_*, V_peak_V; definitions in "
    "master/paper/include/flm/paper/metrics.hpp)\n"
    "of the signals chosen by --signals, and DIR/sweep.manifest (the sweep's definition, for merge).\n"
    "\n"
    "Grid: --vary inst.var=START:STOP:COUNT, COUNT points from START to STOP inclusive,\n"
    "  value_i = (START*(COUNT-1-i) + STOP*i)/(COUNT-1); COUNT 1 needs START == STOP. Several --vary make\n"
    "  the Cartesian product; the first --vary changes slowest, the last fastest (nested loops in the\n"
    "  order given). run_index counts from 0.\n"
    "Samples: --samples K --seed S with --vary inst.var=LO:HI: run i, range j (of V ranges, in order) is\n"
    "  LO + (HI-LO)*u, u = (x >> 11) * 2^-53 with x output k = i*V + j + 1 of SplitMix64 seeded with S:\n"
    "  x = mix(S + k*0x9E3779B97F4A7C15), mix(z): z = (z^(z>>30))*0xBF58476D1CE4E5B9;\n"
    "  z = (z^(z>>27))*0x94D049BB133111EB; z^(z>>31) (mod 2^64). So every shard and every --jobs draw the\n"
    "  same values.\n"
    "Linked: --vary plant.L,controller.L_design=0.5:1:6 gives both variables the same values (one axis).\n"
    "Shards: --shard i/n (1-based) runs only the runs with run_index % n == i-1; `flm-cosim merge` joins\n"
    "  the shards' folders. RI (Eq. 19) is against the --nominal run (0 for itself; empty without\n"
    "  --nominal, and in shards that do not hold it until merged).\n"
    "Each run has its own FMU instances; the FMU files are extracted and loaded once and shared. FMUs\n"
    "declaring canBeInstantiatedOnlyOncePerProcess are refused with --jobs > 1 (use --jobs 1, or shards\n"
    "in separate processes).\n"
    "Exit codes: 0 every run done; 4 a run failed (sweep.csv not written; sweep.partial.csv instead);\n"
    "2 usage; 3 bad system file; 1 output not written.";

std::vector<option_spec> sweep_options() {
    return {
        {"vary", "SPEC", "inst.var[,inst.var]=START:STOP:COUNT (grid) or =LO:HI (with --samples)", true},
        {"samples", "K", "K random samples instead of a grid (needs --seed)"},
        {"seed", "S", "seed of the samples (a whole number from 0 to 2^64-1)"},
        {"out", "DIR", "output folder (required)"},
        {"jobs", "N", "runs in parallel (default: the number of CPUs)"},
        {"shard", "i/n", "run only slice i of n (run_index % n == i-1)"},
        {"nominal", "INDEX|inst.var=V,...", "the run RI is measured against: its run_index, or its values"},
        {"signals", "ROLE=inst.var,...",
         "r, theta, alpha, V_m for the metrics (default: r=reference.r,theta=plant.theta,alpha=plant.alpha,"
         "V_m=controller.V_m)"},
        {"disturbance", "ANGLE,TIME|none",
         "variables read back after each run: a non-zero ANGLE makes it a disturbance run at TIME "
         "(default: plant.disturbance_angle,plant.disturbance_time when the system has them)"},
        {"set", "NAME=VALUE", "set inst.var=value in every run", true},
        {"start-time", "T", "start time (default: the file's, else 0)"},
        {"stop-time", "T", "stop time (default: the file's)"},
        {"step-size", "H", "communication step (default: the file's org.flm-fmu stepSize)"},
        {"output-interval", "DT", "sample the signals every DT (default: every step)"},
        {"timeout", "SECONDS", "wall-clock limit per run (a run over it fails)"},
        {"jacobi", nullptr, "Jacobi transfers (one-step delay on direct feedthrough)"},
        {"save-series", nullptr, "also write DIR/series/run_<index>.csv (time, r, theta, alpha, V_m)"},
        {"log-level", "LEVEL", "FMU messages shown: error, warning (default), info, debug"},
    };
}

std::uint64_t parse_seed(const std::string& text) {
    std::uint64_t x = 0;
    if (text.empty() || text.size() > 20)
        throw error(errc::usage, "--seed '" + text + "': expected a whole number from 0 to 2^64-1");
    for (const char c : text) {
        if (c < '0' || c > '9')
            throw error(errc::usage, "--seed '" + text + "': expected a whole number from 0 to 2^64-1");
        const auto d = static_cast<std::uint64_t>(c - '0');
        if (x > (UINT64_MAX - d) / 10)
            throw error(errc::usage, "--seed '" + text + "': larger than 2^64-1");
        x = x * 10 + d;
    }
    return x;
}

std::size_t whole_option(const parsed_args& args, const std::string& name, double lo, double hi) {
    const auto x = args.real(name);
    if (!(*x >= lo) || *x != std::floor(*x) || *x > hi)
        throw error(errc::usage, "--" + name + ": expected a whole number from " + format_real(lo) + " to " +
                                     format_real(hi));
    return static_cast<std::size_t>(*x);
}

variable_ref resolve_option(const system_structure& sys, const std::string& name, const std::string& option) {
    try {
        return sys.resolve(variable_id::parse(name));
    } catch (const error& e) {
        throw error(errc::usage, option + ": " + e.what());
    }
}

// --nominal INDEX, or inst.var=value[,inst.var=value]: the one run whose columns have these values
// (to 1e-9 relative), checked among all runs (not only this shard's).
std::size_t resolve_nominal(const std::string& text, const sweep_definition& def, std::size_t runs) {
    if (text.find('=') == std::string::npos) {
        const auto x = parse_real(text);
        if (!x || *x != std::floor(*x) || *x < 0.0 || *x >= static_cast<double>(runs))
            throw error(errc::usage,
                        "--nominal '" + text + "': not a run_index from 0 to " + std::to_string(runs - 1));
        return static_cast<std::size_t>(*x);
    }
    const auto columns = def.columns();
    std::vector<std::pair<std::size_t, double>> wanted;
    for (const auto& item : split_names(text)) {
        const auto eq = item.rfind('=');
        const auto value = eq == std::string::npos ? std::nullopt : parse_real(item.substr(eq + 1));
        const auto it = std::find(columns.begin(), columns.end(), item.substr(0, eq));
        if (!value || it == columns.end())
            throw error(errc::usage, "--nominal '" + item + "': expected a varied inst.var=value");
        wanted.push_back({static_cast<std::size_t>(it - columns.begin()), *value});
    }
    std::vector<std::size_t> found;
    for (std::size_t i = 0; i < runs && found.size() < 2; ++i) {
        const auto v = def.column_values(i);
        if (std::all_of(wanted.begin(), wanted.end(), [&](const auto& w) {
                return std::abs(v[w.first] - w.second) <= 1e-9 * std::max(1.0, std::abs(w.second));
            }))
            found.push_back(i);
    }
    if (found.size() != 1)
        throw error(errc::usage,
                    "--nominal '" + text + "': " +
                        (found.empty() ? "no run has these values" : "several runs have these values"));
    return found.front();
}

std::optional<std::array<variable_ref, 2>> choose_disturbance(const parsed_args& args,
                                                              const system_structure& sys) {
    const auto text = args.text("disturbance");
    if (text && *text == "none")
        return std::nullopt;
    const auto names = split_names(text.value_or("plant.disturbance_angle,plant.disturbance_time"));
    if (names.size() != 2)
        throw error(errc::usage, "--disturbance: expected ANGLE,TIME (two inst.var) or none");
    if (!text) { // the default applies only when the system has both variables
        try {
            (void)sys.resolve(variable_id::parse(names[0]));
            (void)sys.resolve(variable_id::parse(names[1]));
        } catch (const error&) {
            return std::nullopt;
        }
    }
    return std::array<variable_ref, 2>{resolve_option(sys, names[0], "--disturbance"),
                                       resolve_option(sys, names[1], "--disturbance")};
}

std::string relative_series_name(std::size_t run_index) {
    return "run_" + std::to_string(run_index) + ".csv";
}

} // namespace

int run_sweep(const std::vector<std::string>& argv) {
    const auto specs = sweep_options();
    const auto args = parse_args(argv, specs);
    const std::string usage =
        "flm-cosim sweep SYSTEM.ssd|SYSTEM.ssp --vary SPEC [--vary SPEC ...] --out DIR [options]";
    if (args.help) {
        std::cout << help_text(usage, description_text, specs);
        return 0;
    }
    if (args.positional.size() != 1)
        throw error(errc::usage, "usage: " + usage);
    const auto out_text = args.text("out");
    if (!out_text || out_text->empty())
        throw error(errc::usage, "--out DIR is required");
    const fs::path out = *out_text;

    sweep_definition def;
    if (args.flag("samples")) {
        def.mode = sweep_mode::samples;
        def.samples = whole_option(args, "samples", 1.0, static_cast<double>(max_runs));
        const auto seed = args.text("seed");
        if (!seed)
            throw error(errc::usage, "--samples needs --seed S (the draws are a function of the seed)");
        def.seed = parse_seed(*seed);
    } else if (args.flag("seed")) {
        throw error(errc::usage, "--seed applies only with --samples");
    }
    for (const auto& v : args.all("vary"))
        def.varies.push_back(parse_vary(v, def.mode));
    const std::size_t runs = def.run_count();
    const auto columns = def.columns();
    for (std::size_t i = 0; i < columns.size(); ++i)
        if (std::find(columns.begin(), columns.begin() + static_cast<std::ptrdiff_t>(i), columns[i]) !=
            columns.begin() + static_cast<std::ptrdiff_t>(i))
            throw error(errc::usage, "--vary: " + columns[i] + " is varied twice");
    const shard sh = args.text("shard") ? parse_shard(*args.text("shard")) : shard{};
    std::size_t jobs = std::max(1u, std::thread::hardware_concurrency());
    if (args.flag("jobs"))
        jobs = whole_option(args, "jobs", 1.0, 256.0);
    const signal_names signals = parse_signals(args.text("signals").value_or(""));

    const fs::path file = args.positional.front();
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw error(errc::bad_system, file.string() + ": no such file");
    const system_file sf = read_system_file(file);
    const auto options = slave_options_from(args);
    fmu_cache cache;
    sweep_system base;
    base.structure = build_system(sf, [&](const fs::path& p) {
        auto f = cache.get(p);
        return std::shared_ptr<const model_description>(f, &f->description());
    });
    apply_sets(base.structure, args, "");
    for (const auto& c : sf.components)
        base.fmus.push_back(cache.get(c.path));

    // Everything a run could trip over that is the command line's fault is checked before any run.
    std::vector<variable_id> targets;
    for (const auto& v : def.varies)
        targets.insert(targets.end(), v.targets.begin(), v.targets.end());
    for (const auto& s : args.all("set"))
        for (const auto& t : targets)
            if (s.rfind(t.str() + "=", 0) == 0)
                throw error(errc::usage, "--set " + s + ": " + t.str() + " is also varied");
    for (std::size_t j = 0; j < def.varies.size(); ++j) {
        for (const auto& t : def.varies[j].targets) {
            (void)resolve_option(base.structure, t.str(), "--vary " + def.varies[j].text);
            const auto& var = base.structure.variable(base.structure.resolve(t));
            if (def.mode == sweep_mode::samples && var.type != var_type::real)
                throw error(errc::usage, "--vary " + t.str() + ": only Real variables can be sampled");
            system_structure trial = base.structure;
            const std::size_t n = def.mode == sweep_mode::grid ? def.varies[j].count : 1;
            for (std::size_t i = 0; i < n; ++i) {
                const double x =
                    def.mode == sweep_mode::grid ? grid_value(def.varies[j], i) : def.varies[j].start;
                try {
                    trial.set_parameter(t, typed_value(trial, t, x));
                } catch (const error& e) {
                    throw error(errc::usage, "--vary " + def.varies[j].text + ": " + e.what());
                }
            }
        }
    }
    for (std::size_t k = 0; k < 4; ++k)
        base.signals[k] =
            resolve_option(base.structure, signals.variables[k], "--signals " + signals.roles[k]);
    base.disturbance = choose_disturbance(args, base.structure);
    if (jobs > 1)
        for (const auto& inst : base.structure.instances())
            if (inst.description->co_simulation.can_be_instantiated_only_once_per_process)
                throw error(errc::usage,
                            "instance '" + inst.name +
                                "': its FMU declares canBeInstantiatedOnlyOncePerProcess, so runs "
                                "cannot share a process in parallel; use --jobs 1 (or --shard in "
                                "separate processes)");
    std::optional<std::size_t> nominal;
    if (auto n = args.text("nominal"))
        nominal = resolve_nominal(*n, def, runs);

    run_options ro;
    ro.slave = options;
    ro.ex.start_time = args.real("start-time").value_or(sf.start_time.value_or(0.0));
    const auto stop = args.real("stop-time") ? args.real("stop-time") : sf.stop_time;
    if (!stop)
        throw error(errc::usage,
                    "no stop time: give --stop-time or ssd:DefaultExperiment stopTime in " + sf.display);
    ro.ex.stop_time = *stop;
    ro.ex.step_size = choose_step(args, sf, base.structure);
    ro.ex.output_interval = args.real("output-interval");
    ro.ex.jacobi = args.flag("jacobi");
    if (auto t = args.real("timeout"))
        ro.ex.timeout = std::chrono::duration<double>(*t);
    {
        bool all_variable = true;
        std::string fixed;
        for (const auto& inst : base.structure.instances())
            if (!inst.description->co_simulation.can_handle_variable_communication_step_size) {
                all_variable = false;
                fixed = inst.name;
            }
        try {
            (void)plan_steps(ro.ex, all_variable, fixed);
            if (!ro.ex.jacobi)
                (void)base.structure.gauss_seidel_order();
        } catch (const error& e) {
            throw error(e.code() == errc::bad_scenario ? errc::usage : e.code(),
                        sf.display + ": " + e.what());
        }
    }

    fs::create_directories(out, ec);
    if (ec)
        throw error(errc::io_error,
                    out.string() + ": cannot create the output folder (" + ec.message() + ")");
    for (const char* stale : {"sweep.csv", "sweep.partial.csv", "sweep.manifest"})
        fs::remove(out / stale, ec); // a failed invocation must not leave an older complete-looking result
    if (args.flag("save-series"))
        fs::create_directories(out / "series", ec);

    manifest m;
    m.add("system", file.string());
    m.add("system_fnv1a64", fnv1a64_hex(read_whole_file(file)));
    m.add("mode", def.mode == sweep_mode::grid ? "grid" : "samples");
    for (const auto& v : def.varies)
        m.add("vary", v.text);
    m.add("samples", def.mode == sweep_mode::samples ? std::to_string(def.samples) : "");
    m.add("seed", def.mode == sweep_mode::samples ? std::to_string(def.seed) : "");
    m.add("runs", std::to_string(runs));
    m.add("nominal", nominal ? std::to_string(*nominal) : "");
    m.add("signals", signals.str());
    m.add("disturbance", base.disturbance ? base.structure.name_of((*base.disturbance)[0]) + "," +
                                                base.structure.name_of((*base.disturbance)[1])
                                          : "none");
    for (const auto& s : args.all("set"))
        m.add("set", s);
    m.add("start_time", format_real(ro.ex.start_time));
    m.add("stop_time", format_real(ro.ex.stop_time));
    m.add("step_size", format_real(ro.ex.step_size));
    m.add("output_interval", ro.ex.output_interval ? format_real(*ro.ex.output_interval) : "");
    m.add("jacobi", ro.ex.jacobi ? "1" : "0");
    m.add("shard", sh.str());

    const auto mine = shard_runs(runs, sh);
    std::vector<sweep_row> rows(mine.size());
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::mutex io;
    const std::size_t threads = std::max<std::size_t>(1, std::min(jobs, mine.size()));
    std::cerr << "flm-cosim sweep: " << mine.size() << " of " << runs << " runs (shard " << sh.str() << "), "
              << threads << " in parallel, results in " << out.string() << "\n";
    const auto began = std::chrono::steady_clock::now();
    auto worker = [&] {
        for (std::size_t k = next++; k < mine.size(); k = next++) {
            const auto t0 = std::chrono::steady_clock::now();
            run_request req{mine[k], targets, def.column_values(mine[k])};
            run_options mine_ro = ro;
            if (args.flag("save-series"))
                mine_ro.series_file = out / "series" / relative_series_name(mine[k]);
            rows[k] = execute_run(base, req, mine_ro);
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::lock_guard lock(io);
            char line[160];
            std::snprintf(line, sizeof line, "flm-cosim sweep: [%zu/%zu] run %zu ", ++done, mine.size(),
                          mine[k]);
            std::cerr << line;
            if (rows[k].metrics)
                std::fprintf(stderr, "done (%.2f s)\n", s);
            else
                std::cerr << "FAILED: " << rows[k].failure << "\n";
        }
    };
    {
        std::vector<std::thread> pool;
        for (std::size_t t = 1; t < threads; ++t)
            pool.emplace_back(worker);
        worker();
        for (auto& t : pool)
            t.join();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    fill_ri(rows, nominal);

    std::string csv = sweep_header(columns) + "\n";
    std::vector<const sweep_row*> failed;
    for (const auto& r : rows) {
        csv += format_sweep_row(r) + "\n";
        if (!r.metrics)
            failed.push_back(&r);
    }
    write_file_atomically(out / "sweep.manifest", format_manifest(m));
    if (!failed.empty()) {
        for (const auto* r : failed) {
            std::string msg = r->failure;
            std::replace(msg.begin(), msg.end(), '\n', ' ');
            csv += "# FAILED: run " + std::to_string(r->run_index) + ": " + msg + "\n";
        }
        csv += "# INCOMPLETE: " + std::to_string(failed.size()) + " of " + std::to_string(rows.size()) +
               " runs failed\n";
        write_file_atomically(out / "sweep.partial.csv", csv);
        std::cerr << "flm-cosim sweep: " << failed.size() << " of " << rows.size()
                  << " runs failed; sweep.csv not written; see " << (out / "sweep.partial.csv").string()
                  << "\n";
        return 4;
    }
    write_file_atomically(out / "sweep.csv", csv);
    if (nominal && !sh.holds(*nominal))
        std::cerr << "flm-cosim sweep: RI left empty: the nominal run " << *nominal
                  << " is in another shard (flm-cosim merge fills it)\n";
    std::fprintf(stderr, "flm-cosim sweep: %zu runs in %.2f s wall time (%zu in parallel); %s\n", rows.size(),
                 wall, threads, (out / "sweep.csv").string().c_str());
    return 0;
}

int run_merge(const std::vector<std::string>& argv); // cmd_merge.cpp

std::span<const subcommand> sweep_commands() {
    static const subcommand table[] = {
        {"sweep", "run one system many times over varied parameters (grid or random samples, shards)",
         run_sweep},
        {"merge", "join the sweep.csv files of shards, checking for missing and duplicate runs", run_merge},
    };
    return table;
}

} // namespace flm::cosim_app
