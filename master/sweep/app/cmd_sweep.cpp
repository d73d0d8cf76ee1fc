// `flm-cosim sweep SYSTEM.ssd|.ssp --vary inst.var=START:STOP:COUNT ... --out DIR`: option handling.
// The checks against the system, the streaming run and the folder rules are flm_sweep's
// (sweep_plan.hpp, sweep_run.hpp); the runs are the study engine's.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include "flm/cli/arguments.hpp"
#include "flm/cli/common.hpp"
#include "flm/cli/sweep_commands.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/interruption.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/ssp_reader.hpp"
#include "flm/study/files.hpp"
#include "flm/study/system_loader.hpp"
#include "flm/sweep/manifest.hpp"
#include "flm/sweep/sweep_definition.hpp"
#include "flm/sweep/sweep_plan.hpp"
#include "flm/sweep/sweep_run.hpp"

namespace flm::cosim_app {

using namespace flm::master;
using namespace flm::sweep;
namespace fs = std::filesystem;

namespace {

const char* const description_text =
    "Runs one system many times over varied parameters and writes DIR/sweep.csv: run_index, one column\n"
    "per varied instance.variable, status, then the paper's metrics (Tr_s, Ts_s, OS_pct, ess_rad, RMSE_rad,\n"
    "RI, vib_p2p_rad, vib_stable_s, dist_*, V_peak_V; definitions in docs/paper-notes.md) of the signals\n"
    "chosen by --signals, and DIR/sweep.manifest (the sweep's definition, for merge and --resume).\n"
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
    "  the shards' folders. RI (Eq. 19) is against the --nominal run, which runs first (0 for itself; empty\n"
    "  without --nominal, and in shards that do not hold it until merged).\n"
    "Status: ok; diverged (r, theta, alpha or V_m not finite or beyond --divergence-bound: a result, the\n"
    "  metrics empty, the run stopped there); failed (an FMU error: sweep.csv is not written).\n"
    "Streaming: each row goes to DIR/sweep.partial.csv as soon as the runs before it are done; when every\n"
    "  run is done the file becomes DIR/sweep.csv. An interrupted or failed sweep leaves sweep.partial.csv\n"
    "  (ending in a '# INCOMPLETE:' line); --resume runs only what is missing or failed.\n"
    "Each run has its own FMU instances; the FMU files are extracted and loaded once and shared. FMUs\n"
    "declaring canBeInstantiatedOnlyOncePerProcess are refused with --jobs > 1 (use --jobs 1, or shards\n"
    "in separate processes).\n"
    "SIGINT, SIGTERM, SIGHUP: no new run starts, the running ones stop, every finished row is kept in\n"
    "  sweep.partial.csv (its last line '# INCOMPLETE: interrupted by ...'); exit 128 + the signal.\n"
    "Exit codes: 0 every run ok or diverged; 4 a run failed (sweep.partial.csv names it); 2 usage (also a\n"
    "non-empty --out without --resume or --overwrite); 3 bad system file, or a sweep.partial.csv --resume\n"
    "cannot continue; 1 output not written; 128 + signal interrupted.";

std::vector<option_spec> sweep_options() {
    return {
        {"vary", "SPEC", "inst.var[,inst.var]=START:STOP:COUNT (grid) or =LO:HI (with --samples)", true},
        {"samples", "K", "K random samples instead of a grid (needs --seed)"},
        {"seed", "S", "seed of the samples (a whole number from 0 to 2^64-1)"},
        {"out", "DIR", "output folder (required; absent or empty, unless --resume or --overwrite)"},
        {"resume", nullptr, "continue the interrupted sweep in DIR (same system, grid and options)"},
        {"overwrite", nullptr, "remove DIR's sweep.csv, sweep.partial.csv, sweep.manifest and series/ first"},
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
        {"divergence-bound", "B",
         "a run whose r, theta, alpha or V_m exceeds B in magnitude (or is not finite) has diverged (default "
         "1e6)"},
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

folder_mode mode_of(const parsed_args& args) {
    if (args.flag("resume") && args.flag("overwrite"))
        throw error(errc::usage, "--resume and --overwrite exclude each other");
    return args.flag("resume") ? folder_mode::resume
                               : (args.flag("overwrite") ? folder_mode::overwrite : folder_mode::fresh);
}

sweep_definition definition_of(const parsed_args& args) {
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
    return def;
}

// The times and step, checked like `run` checks them (a bad --step-size is a usage error).
experiment experiment_of(const parsed_args& args, const system_file& sf, const system_structure& sys) {
    experiment ex;
    ex.start_time = args.real("start-time").value_or(sf.start_time.value_or(0.0));
    const auto stop = args.real("stop-time") ? args.real("stop-time") : sf.stop_time;
    if (!stop)
        throw error(errc::usage,
                    "no stop time: give --stop-time or ssd:DefaultExperiment stopTime in " + sf.display);
    ex.stop_time = *stop;
    ex.step_size = choose_step(args, sf, sys);
    ex.output_interval = args.real("output-interval");
    ex.jacobi = args.flag("jacobi");
    if (auto t = args.real("timeout")) {
        if (!(*t > 0))
            throw error(errc::usage, "--timeout: must be a positive number of seconds");
        ex.timeout = std::chrono::duration<double>(*t);
    }
    bool all_variable = true;
    std::string fixed;
    for (const auto& inst : sys.instances())
        if (!inst.description->co_simulation.can_handle_variable_communication_step_size) {
            all_variable = false;
            fixed = inst.name;
        }
    try {
        (void)plan_steps(ex, all_variable, fixed);
        if (!ex.jacobi)
            (void)sys.gauss_seidel_order();
    } catch (const error& e) {
        throw error(e.code() == errc::bad_scenario ? errc::usage : e.code(), sf.display + ": " + e.what());
    }
    return ex;
}

manifest manifest_of(const parsed_args& args, const fs::path& file, const sweep_plan& p,
                     const signal_names& sig) {
    manifest m;
    m.add("system", file.string());
    m.add("system_fnv1a64", fnv1a64_hex(flm::study::read_file(file)));
    m.add("mode", p.definition.mode == sweep_mode::grid ? "grid" : "samples");
    for (const auto& v : p.definition.varies)
        m.add("vary", v.text);
    m.add("samples", p.definition.mode == sweep_mode::samples ? std::to_string(p.definition.samples) : "");
    m.add("seed", p.definition.mode == sweep_mode::samples ? std::to_string(p.definition.seed) : "");
    m.add("runs", std::to_string(p.runs));
    m.add("nominal", p.nominal ? std::to_string(*p.nominal) : "");
    m.add("signals", sig.str());
    const auto& sys = p.system.structure;
    m.add("disturbance",
          p.disturbance ? sys.name_of((*p.disturbance)[0]) + "," + sys.name_of((*p.disturbance)[1]) : "none");
    for (const auto& s : args.all("set"))
        m.add("set", s);
    m.add("start_time", format_real(p.experiment.start_time));
    m.add("stop_time", format_real(p.experiment.stop_time));
    m.add("step_size", format_real(p.experiment.step_size));
    m.add("output_interval", p.experiment.output_interval ? format_real(*p.experiment.output_interval) : "");
    m.add("jacobi", p.experiment.jacobi ? "1" : "0");
    m.add("divergence_bound", format_real(p.divergence_bound));
    m.add("shard", p.holder.str());
    m.add("save_series", p.save_series ? "1" : "0");
    return m;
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
    interruption::install();                     // idempotent; before any thread exists
    const interruption::graceful_scope graceful; // a signal stops the work cleanly, what is done is kept
    const auto out_text = args.text("out");
    if (!out_text || out_text->empty())
        throw error(errc::usage, "--out DIR is required");
    sweep_run_options ro;
    ro.out = *out_text;
    ro.mode = mode_of(args);
    check_output_folder(ro.out, ro.mode); // before any FMU is loaded

    sweep_plan plan;
    plan.definition = definition_of(args);
    plan.runs = plan.definition.run_count();
    plan.holder = args.text("shard") ? parse_shard(*args.text("shard")) : shard{};
    ro.jobs = std::max(1u, std::thread::hardware_concurrency());
    if (args.flag("jobs"))
        ro.jobs = whole_option(args, "jobs", 1.0, 256.0);
    const signal_names signals = parse_signals(args.text("signals").value_or(""));
    if (auto b = args.real("divergence-bound")) {
        if (!(*b > 0.0))
            throw error(errc::usage, "--divergence-bound: must be a positive number");
        plan.divergence_bound = *b;
    }
    plan.save_series = args.flag("save-series");

    const fs::path file = args.positional.front();
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw error(errc::bad_system, file.string() + ": no such file");
    flm::study::fmu_library library;
    auto loaded = flm::study::load_system(file, library);
    plan.system = std::move(loaded.system);
    auto& sys = plan.system.structure;
    apply_sets(sys, args, "");
    plan.slave = slave_options_from(args);

    // Everything a run could trip over that is the command line's fault is checked before any run.
    plan.targets = check_varied(sys, plan.definition);
    for (const auto& s : args.all("set"))
        for (const auto& t : plan.targets)
            if (s.rfind(t.str() + "=", 0) == 0)
                throw error(errc::usage, "--set " + s + ": " + t.str() + " is also varied");
    plan.signals = resolve_signals(sys, signals);
    plan.disturbance = resolve_disturbance(sys, args.text("disturbance"));
    if (ro.jobs > 1)
        for (const auto& inst : sys.instances())
            if (inst.description->co_simulation.can_be_instantiated_only_once_per_process)
                throw error(errc::usage,
                            "instance '" + inst.name +
                                "': its FMU declares canBeInstantiatedOnlyOncePerProcess, so runs "
                                "cannot share a process in parallel; use --jobs 1 (or --shard in "
                                "separate processes)");
    if (auto n = args.text("nominal"))
        plan.nominal = resolve_nominal(*n, plan.definition, plan.runs);
    plan.experiment = experiment_of(args, loaded.file, sys);
    plan.definition_manifest = manifest_of(args, file, plan, signals);

    ro.progress = &std::cerr;
    const auto o = flm::sweep::run_sweep(plan, ro);
    const std::string where = (ro.out / (o.complete ? "sweep.csv" : "sweep.partial.csv")).string();
    if (o.already_complete) {
        std::cerr << "flm-cosim sweep: " << where << " is complete already: nothing to resume\n";
        return 0;
    }
    if (o.failed > 0 && o.not_run == 0) {
        std::cerr << "flm-cosim sweep: " << o.failed << " of " << o.runs
                  << " runs failed; sweep.csv not written; see " << where
                  << " (flm-cosim sweep ... --resume runs them again)\n";
        return 4;
    }
    if (!o.complete) {
        std::cerr << "flm-cosim sweep: "
                  << (o.signal != 0 ? "interrupted by " + interruption::signal_name(o.signal)
                                    : std::string("stopped"))
                  << " with " << o.not_run << " of " << o.runs << " runs not done; see " << where
                  << " (continue with --resume)\n";
        return o.signal != 0 ? 128 + o.signal : 1;
    }
    if (plan.nominal && !plan.holder.holds(*plan.nominal))
        std::cerr << "flm-cosim sweep: RI left empty: the nominal run " << *plan.nominal
                  << " is in another shard (flm-cosim merge fills it)\n";
    std::fprintf(stderr, "flm-cosim sweep: %zu runs (%zu kept, %zu diverged) in %.2f s wall time; %s\n",
                 o.runs, o.kept, o.diverged, o.seconds, where.c_str());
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
