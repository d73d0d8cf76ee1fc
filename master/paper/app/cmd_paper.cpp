// `flm-cosim paper`: the paper's study end to end. Runs the generated SSP systems
// build/examples/paper/<run_id>.ssp with the master's own machinery (ssp_reader, system_structure,
// fmu_slave, fixed_step_algorithm, csv_writer, memory_recorder), then writes metrics.csv, coupling.csv,
// report.md and the figures. If any run fails, metrics.csv and report.md are not written:
// metrics.partial.csv names the failed runs and the exit code is 4.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "flm/cli/arguments.hpp"
#include "flm/cli/common.hpp"
#include "flm/cli/paper_command.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/fixed_step_algorithm.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/observers.hpp"
#include "flm/master/ssp_reader.hpp"
#include "flm/paper/figures.hpp"
#include "flm/paper/metrics.hpp"
#include "flm/paper/paper_values.hpp"
#include "flm/paper/reference_loops.hpp"
#include "flm/paper/report.hpp"
#include "flm/paper/scenarios.hpp"

namespace flm::cosim_app {

using namespace flm::master;
namespace fs = std::filesystem;

namespace {

// Bound of the coupling error against the exact sampled-data loop: CVODE's error alone
// (README: measured <= 4.2e-9 rad for the LQR loop). The continuous-loop bound is per run
// (run_result::coupling_continuous_bound_rad).
constexpr double sampled_data_bound_rad = 1e-6;

// Columns of results/<run_id>.csv, in this order, and where each comes from.
const std::pair<const char*, const char*> result_columns[] = {
    {"r", "reference.r"},
    {"theta", "plant.theta"},
    {"alpha", "plant.alpha"},
    {"theta_dot", "plant.theta_dot"},
    {"alpha_dot", "plant.alpha_dot"},
    {"tip", "plant.tip"},
    {"V_m", "controller.V_m"},
};

// The FMUs inside the 24 .ssp archives are byte-identical copies of build/fmus/*.fmu, but at different
// paths, so fmu_cache (keyed by path) would extract and dlopen each of them 24 times. This cache keys
// by content: each distinct FMU is extracted and loaded once and shared by all runs (fmu is immutable
// and its instances are independent; the FMUs have no mutable globals).
class fmu_by_content {
public:
    std::shared_ptr<const fmu> get(const fs::path& file) {
        std::ifstream in(file, std::ios::binary);
        if (!in)
            throw error(errc::bad_archive, file.string() + ": cannot read the FMU");
        std::ostringstream bytes;
        bytes << in.rdbuf();
        auto& slot = loaded_[bytes.str()];
        if (!slot)
            slot = fmu::load(file);
        return slot;
    }

private:
    std::map<std::string, std::shared_ptr<const fmu>> loaded_;
};

struct prepared_run {
    paper::paper_run run;
    fs::path ssp;
    system_structure sys;
    std::vector<std::shared_ptr<const fmu>> fmus; // per instance
    double step_size = 1e-4;
    double stop_time = 5.0;
};

struct settings {
    fs::path out;
    double output_interval = 2e-3;
    std::optional<double> step_size;
    std::optional<double> stop_time;
    slave_options options;
};

struct run_outcome {
    bool ok = false;
    std::string message;
    paper::run_result result;
    std::vector<std::complex<double>> eigenvalues;
    std::vector<std::string> designed_lines;
    std::string lqr_gain_text;
    double seconds = 0.0;
};

std::vector<std::string> split_list(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ','))
        if (!item.empty())
            out.push_back(item);
    return out;
}

fs::path default_ssp_dir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec)
        return "examples/paper";
    return exe.parent_path().parent_path() / "examples" / "paper"; // build/bin/.. /examples/paper
}

std::size_t index_of(const model_description& md, const std::string& name, const std::string& instance) {
    for (std::size_t i = 0; i < md.variables.size(); ++i)
        if (md.variables[i].name == name)
            return i;
    throw error(errc::model_error, instance + ": the FMU has no variable '" + name + "' to read back");
}

// Reads `names` (reals) from a slave (allowed after fmi2Terminate: FMI 2.0 CS state "terminated").
std::map<std::string, double> read_back(slave& s, const std::vector<std::string>& names) {
    std::vector<std::size_t> idx;
    for (const auto& n : names)
        idx.push_back(index_of(s.description(), n, s.name()));
    std::vector<value> vals(idx.size());
    s.get(idx, vals);
    std::map<std::string, double> out;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (const auto* d = std::get_if<double>(&vals[i]))
            out[names[i]] = *d;
        else if (const auto* k = std::get_if<int>(&vals[i]))
            out[names[i]] = *k;
        else
            throw error(errc::model_error, s.name() + ": '" + names[i] + "' is not a number");
    }
    return out;
}

paper::value_lookup lookup_in(const std::map<std::string, double>& m) {
    return [&m](const std::string& name) {
        return m.at(name);
    };
}

bool has_variable(const model_description& md, const std::string& name) {
    return std::any_of(md.variables.begin(), md.variables.end(),
                       [&](const auto& v) { return v.name == name; });
}

run_outcome execute(const prepared_run& p, const settings& st) {
    run_outcome o;
    const auto began = std::chrono::steady_clock::now();
    const auto& sys = p.sys;
    std::vector<std::unique_ptr<slave>> slaves;
    std::vector<slave*> raw;
    for (std::size_t i = 0; i < sys.instances().size(); ++i) {
        slaves.push_back(make_fmu_slave(p.fmus[i], sys.instances()[i].name, st.options));
        raw.push_back(slaves.back().get());
    }
    experiment ex;
    ex.start_time = 0.0;
    ex.stop_time = st.stop_time.value_or(p.stop_time);
    ex.step_size = st.step_size.value_or(p.step_size);
    ex.output_interval = st.output_interval;
    fixed_step_algorithm algo(sys, raw, ex);
    std::vector<recorded_variable> rec;
    for (const auto& [header, var] : result_columns)
        rec.push_back({sys.resolve(variable_id::parse(var)), header});
    algo.set_recorded(rec);
    csv_writer csv(st.out / (p.run.run_id + ".csv"));
    memory_recorder mem;
    algo.add_observer(&csv);
    algo.add_observer(&mem);
    algo.run();

    slave& controller = *slaves[sys.instance_index("controller")];
    slave& plant = *slaves[sys.instance_index("plant")];
    auto plant_names = paper::plant_readback_names();
    plant_names.push_back("disturbance_time");
    plant_names.push_back("disturbance_angle");
    const auto pv = read_back(plant, plant_names);
    auto c_names = paper::controller_readback_names(p.run.controller_fmu);
    for (const char* extra : {"L_design", "gamma", "gamma_opt"})
        if (has_variable(controller.description(), extra))
            c_names.push_back(extra);
    const auto cv = read_back(controller, c_names);

    // Metrics (master/paper metrics library).
    const auto time = mem.times();
    const auto r = mem.column("r");
    const auto theta = mem.column("theta");
    const auto alpha = mem.column("alpha");
    const auto V_m = mem.column("V_m");
    const std::optional<double> t_d =
        pv.at("disturbance_angle") != 0.0 ? std::optional<double>(pv.at("disturbance_time")) : std::nullopt;
    if (t_d.has_value() != p.run.disturbance)
        throw error(errc::bad_system,
                    p.ssp.string() + ": the plant's disturbance_angle does not match run " + p.run.run_id);
    o.result.run = p.run;
    try {
        o.result.metrics = paper::compute_run_metrics({p.run.run_id, p.run.controller, p.run.L_m},
                                                      {time, r, theta, alpha, V_m}, t_d);
    } catch (const std::invalid_argument& e) {
        throw error(errc::model_error, std::string("metrics: ") + e.what());
    }

    // Coupling errors against the reference loops built from the read-back values.
    const auto params = paper::plant_from_fmu(lookup_in(pv));
    const auto k = paper::controller_from_fmu(p.run.controller_fmu, lookup_in(cv));
    const auto cl = paper::continuous_loop(params, k);
    std::optional<paper::theta_jump> jump;
    if (t_d)
        jump = paper::theta_jump{*t_d, pv.at("disturbance_angle")};
    const double r_value = r.back();
    const auto ct = paper::continuous_response(cl, time, r_value, jump);
    const auto& plan = algo.plan();
    const paper::sampled_plan sp{plan.h, plan.full_steps, plan.last_step, plan.output_every};
    const auto sd = paper::sampled_data_response(params, k, sp, r_value, jump);
    o.result.coupling_continuous_rad = paper::max_state_difference(theta, alpha, ct);
    o.result.coupling_sampled_data_rad = paper::max_state_difference(theta, alpha, sd);
    double rate = 0.0;
    for (const auto& col : {mem.column("theta_dot"), mem.column("alpha_dot")})
        for (const double x : col)
            rate = std::max(rate, std::abs(x));
    o.result.coupling_continuous_bound_rad = plan.h * rate;
    o.eigenvalues = paper::closed_loop_eigenvalues(cl);
    char line[200];
    if (p.run.controller_fmu == "flm_lqr") {
        std::snprintf(line, sizeof line, "[%.6g %.6g %.6g %.6g]", cv.at("K_1"), cv.at("K_2"), cv.at("K_3"),
                      cv.at("K_4"));
        o.lqr_gain_text = line;
    }
    if (cv.count("gamma")) {
        std::snprintf(line, sizeof line, "read back from %s: L_design = %g m, gamma = %.6g, gamma_opt = %.6g",
                      p.run.controller_fmu.c_str(), cv.at("L_design"), cv.at("gamma"), cv.at("gamma_opt"));
        o.designed_lines.push_back(line);
    }
    o.ok = true;
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return o;
}

void write_text(const fs::path& file, const std::string& text) {
    const fs::path tmp = file.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out)
            throw error(errc::io_error, tmp.string() + ": cannot write");
    }
    std::error_code ec;
    fs::rename(tmp, file, ec);
    if (ec)
        throw error(errc::io_error, file.string() + ": cannot write (" + ec.message() + ")");
}

std::string metrics_csv(const std::vector<paper::run_result>& runs) {
    std::string s(paper::metrics_csv_header);
    s += "\n";
    for (const auto& r : runs)
        s += paper::format_metrics_row(r.metrics) + "\n";
    return s;
}

std::string coupling_csv(const std::vector<paper::run_result>& runs) {
    std::string s = "run_id,coupling_continuous_rad,coupling_continuous_bound_rad,coupling_sampled_data_rad,"
                    "coupling_sampled_data_bound_rad\n";
    char buf[200];
    for (const auto& r : runs) {
        std::snprintf(buf, sizeof buf, "%s,%.6g,%.6g,%.6g,%.6g\n", r.run.run_id.c_str(),
                      r.coupling_continuous_rad.value_or(NAN), r.coupling_continuous_bound_rad.value_or(NAN),
                      r.coupling_sampled_data_rad.value_or(NAN), sampled_data_bound_rad);
        s += buf;
    }
    return s;
}

std::string eigenvalues_csv(const std::vector<paper::design_eigenvalues>& eig) {
    std::string s = "controller,L_m,re,im\n";
    char buf[160];
    for (const auto& d : eig)
        for (const auto& z : d.eigenvalues) {
            std::snprintf(buf, sizeof buf, "%s,%.2f,%.9g,%.9g\n", d.controller.c_str(), d.L_m, z.real(),
                          z.imag());
            s += buf;
        }
    return s;
}

// Figs. 7-18: theta (odd) and alpha (even) per length, without (7-12) and with (13-18) the disturbance,
// both paper controllers overlaid; then the same with our designed controller next to the LQR.
int draw_figures(const fs::path& out, const std::vector<paper::run_result>& runs) {
    const fs::path dir = out / "figures";
    fs::create_directories(dir);
    auto have = [&](const std::string& id) {
        return std::any_of(runs.begin(), runs.end(), [&](const auto& r) { return r.run.run_id == id; });
    };
    int drawn = 0;
    int fig = 7;
    for (const bool dist : {false, true}) {
        for (const double L : {0.50, 0.75, 1.00}) {
            for (const bool position : {true, false}) {
                const int number = fig++;
                for (const bool designed : {false, true}) {
                    const std::vector<std::string> ctrls =
                        designed ? std::vector<std::string>{"Hinf-designed", "LQR"}
                                 : std::vector<std::string>{"PD-Hinf", "LQR"};
                    paper::figure_spec spec;
                    const std::string cond = std::string(dist ? "with" : "without") + " the disturbance";
                    char title[200];
                    std::snprintf(title, sizeof title, "Fig. %d%s: %s, L = %.0f cm, %s", number,
                                  designed ? " (with our designed controller)" : "",
                                  position ? "position tracking theta" : "vibration alpha", L * 100.0,
                                  cond.c_str());
                    spec.title = title;
                    spec.x_label = "time (s)";
                    spec.y_label = position ? "theta (rad)" : "alpha (rad)";
                    bool complete = true;
                    for (const auto& c : ctrls) {
                        const auto id = paper::make_run_id(c, L, dist);
                        if (!have(id))
                            complete = false;
                        spec.series.push_back({out / (id + ".csv"), position ? "theta" : "alpha", c});
                    }
                    if (!complete)
                        continue;
                    if (position)
                        spec.series.push_back({out / (paper::make_run_id(ctrls.front(), L, dist) + ".csv"),
                                               "r", "reference r"});
                    char name[120];
                    std::snprintf(name, sizeof name, "fig%02d_%s_%s_%s%s.png", number,
                                  position ? "theta" : "alpha", paper::length_tag(L).c_str(),
                                  dist ? "dist" : "nodist", designed ? "_designed" : "");
                    paper::draw_figure(spec, dir / name);
                    ++drawn;
                }
            }
        }
    }
    return drawn;
}

} // namespace

int run_paper(const std::vector<std::string>& argv) {
    const std::vector<option_spec> specs = {
        {"out", "DIR", "output folder (default: results)"},
        {"jobs", "N", "runs in parallel (default: the number of CPUs)"},
        {"step-size", "H", "communication step (default: the systems' 0.0001 s)"},
        {"stop-time", "T", "stop time (default: the systems' 5 s)"},
        {"output-interval", "DT", "record every DT (default 0.002 s, the paper's grid)"},
        {"controllers", "A,B,...", "only these of LQR, PD-Hinf, Hinf-designed, PD (default: all)"},
        {"lengths", "L,...", "only these link lengths in m, of 0.50, 0.75, 1.00 (default: all)"},
        {"ssp-dir", "DIR",
         "folder of the generated <run_id>.ssp (default: <folder of flm-cosim>/../examples/paper)"},
        {"paper-values", "FILE", "the paper's printed values (default: <ssp-dir>/paper_values.csv)"},
        {"no-figures", nullptr, "do not draw the figures"},
        {"set", "INSTANCE.NAME=VALUE",
         "set a parameter in every system before initialisation (repeatable), e.g. plant.solver=exact_hold",
         true},
        {"log-level", "LEVEL", "FMU messages shown: error, warning (default), info, debug"},
    };
    const auto args = parse_args(argv, specs);
    const std::string usage = "flm-cosim paper [--out DIR] [options]";
    if (args.help) {
        std::cout << help_text(
            usage,
            "Runs the paper's study: {LQR, PD-Hinf, Hinf-designed, PD} x L {0.50, 0.75, 1.00 m} x\n"
            "{no disturbance, theta +0.5 rad at 2 s}, the 24 generated SSP systems, and writes\n"
            "DIR/<run_id>.csv, metrics.csv, coupling.csv, report.md and figures/. If a run fails,\n"
            "metrics.partial.csv names it, metrics.csv and report.md are not written, exit code 4.",
            specs);
        return 0;
    }
    if (!args.positional.empty())
        throw error(errc::usage, "usage: " + usage);
    settings st;
    st.out = args.text("out").value_or("results");
    st.output_interval = args.real("output-interval").value_or(2e-3);
    st.step_size = args.real("step-size");
    st.stop_time = args.real("stop-time");
    st.options = slave_options_from(args);
    unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
    if (auto j = args.real("jobs")) {
        if (!(*j >= 1.0) || *j != std::floor(*j) || *j > 256.0)
            throw error(errc::usage, "--jobs: expected a whole number from 1 to 256");
        jobs = static_cast<unsigned>(*j);
    }
    std::vector<double> lengths;
    for (const auto& t : split_list(args.text("lengths").value_or(""))) {
        const auto x = parse_real(t);
        if (!x)
            throw error(errc::usage, "--lengths: '" + t + "' is not a number");
        lengths.push_back(*x);
    }
    std::vector<paper::paper_run> runs;
    try {
        runs = paper::select_runs(paper::paper_runs(), split_list(args.text("controllers").value_or("")),
                                  lengths);
    } catch (const std::invalid_argument& e) {
        throw error(errc::usage, std::string("--controllers/--lengths: ") + e.what());
    }
    if (runs.empty())
        throw error(errc::usage, "no run selected");
    const fs::path ssp_dir = args.text("ssp-dir").value_or(default_ssp_dir().string());
    const fs::path values_file = args.text("paper-values").value_or((ssp_dir / "paper_values.csv").string());
    std::optional<paper::paper_values> values;
    try {
        values = paper::paper_values::load(values_file);
    } catch (const paper::paper_values_error& e) {
        throw error(errc::bad_input_file, e.what());
    }
    // Checks the times before anything runs (a bad --step-size is a usage problem, not a failed run).
    {
        experiment ex;
        ex.stop_time = st.stop_time.value_or(5.0);
        ex.step_size = st.step_size.value_or(1e-4);
        ex.output_interval = st.output_interval;
        (void)plan_steps(ex, true, "");
        const bool any_dist =
            std::any_of(runs.begin(), runs.end(), [](const auto& r) { return r.disturbance; });
        if (any_dist && !(ex.stop_time > paper::paper_disturbance_time + st.output_interval))
            throw error(errc::usage,
                        "--stop-time must be later than the disturbance at t = 2 s (plus one output "
                        "interval) for the disturbance runs to be measured");
    }

    // Load every system on this thread (each distinct FMU once), then run them in parallel.
    std::error_code ec;
    fs::create_directories(st.out, ec);
    if (ec)
        throw error(errc::io_error,
                    st.out.string() + ": cannot create the output folder (" + ec.message() + ")");
    for (const char* stale :
         {"metrics.csv", "report.md", "coupling.csv", "eigenvalues.csv", "metrics.partial.csv"})
        fs::remove(st.out / stale, ec); // a failed invocation must not leave an older complete-looking result
    fmu_by_content cache;
    std::vector<prepared_run> prepared;
    for (const auto& run : runs) {
        const fs::path ssp = ssp_dir / (run.run_id + ".ssp");
        if (!fs::is_regular_file(ssp, ec))
            throw error(errc::bad_system,
                        ssp.string() + ": no such file (the build generates it: cmake --build build --target "
                                       "flm_paper_ssp; or give --ssp-dir)");
        const system_file sf = read_system_file(ssp);
        prepared_run p{run, ssp, {}, {}, sf.step_size.value_or(1e-4), sf.stop_time.value_or(5.0)};
        p.sys = build_system(sf, [&](const fs::path& f) {
            auto loaded = cache.get(f);
            return std::shared_ptr<const model_description>(loaded, &loaded->description());
        });
        for (const auto& c : sf.components)
            p.fmus.push_back(cache.get(c.path));
        apply_sets(p.sys, args, "");
        prepared.push_back(std::move(p));
    }

    const auto began = std::chrono::steady_clock::now();
    std::vector<run_outcome> outcomes(prepared.size());
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::mutex io;
    std::cerr << "flm-cosim paper: " << prepared.size() << " runs, "
              << std::min<std::size_t>(jobs, prepared.size()) << " in parallel, results in "
              << st.out.string() << "\n";
    auto worker = [&] {
        for (std::size_t i = next++; i < prepared.size(); i = next++) {
            run_outcome o;
            try {
                o = execute(prepared[i], st);
            } catch (const std::exception& e) {
                o.ok = false;
                o.message = e.what();
            }
            outcomes[i] = std::move(o);
            std::lock_guard lock(io);
            const auto& oi = outcomes[i];
            char line[300];
            std::snprintf(line, sizeof line, "flm-cosim paper: [%zu/%zu] %s %s", ++done, prepared.size(),
                          prepared[i].run.run_id.c_str(), oi.ok ? "done" : "FAILED");
            std::cerr << line;
            if (oi.ok)
                std::fprintf(stderr, " (%.1f s)\n", oi.seconds);
            else
                std::cerr << ": " << oi.message << "\n";
        }
    };
    {
        std::vector<std::thread> pool;
        const std::size_t n = std::min<std::size_t>(jobs, prepared.size());
        for (std::size_t t = 1; t < n; ++t)
            pool.emplace_back(worker);
        worker();
        for (auto& t : pool)
            t.join();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();

    std::vector<paper::run_result> results;
    std::vector<std::string> failed;
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
        if (outcomes[i].ok)
            results.push_back(outcomes[i].result);
        else
            failed.push_back(prepared[i].run.run_id + ": " + outcomes[i].message);
    }
    try {
        std::vector<paper::run_metrics> m;
        for (const auto& r : results)
            m.push_back(r.metrics);
        paper::fill_robustness_indices(m);
        for (std::size_t i = 0; i < m.size(); ++i)
            results[i].metrics = m[i];
    } catch (const std::invalid_argument& e) {
        throw error(errc::model_error, e.what());
    }
    if (!failed.empty()) {
        std::string s = metrics_csv(results);
        for (const auto& f : failed)
            s += "# FAILED: " + f + "\n";
        write_text(st.out / "metrics.partial.csv", s);
        std::cerr << "flm-cosim paper: " << failed.size() << " of " << prepared.size()
                  << " runs failed; metrics.csv and report.md not written; see "
                  << (st.out / "metrics.partial.csv").string() << "\n";
        return 4;
    }

    paper::report_inputs in;
    in.runs = results;
    std::map<std::pair<std::string, long>, bool> seen;
    for (bool dist_pass : {false, true})
        for (std::size_t i = 0; i < outcomes.size(); ++i) {
            const auto& run = prepared[i].run;
            if (run.disturbance != dist_pass)
                continue;
            auto& s = seen[{run.controller, std::lround(run.L_m * 100.0)}];
            if (s)
                continue;
            s = true;
            in.eigenvalues.push_back({run.controller, run.L_m, outcomes[i].eigenvalues});
            if (in.designed_controller_lines.empty())
                in.designed_controller_lines = outcomes[i].designed_lines;
            if (in.lqr_gain_text.empty())
                in.lqr_gain_text = outcomes[i].lqr_gain_text;
        }
    std::sort(in.eigenvalues.begin(), in.eigenvalues.end(), [](const auto& a, const auto& b) {
        const auto& order = paper::paper_controllers();
        const auto ia = std::find(order.begin(), order.end(), a.controller);
        const auto ib = std::find(order.begin(), order.end(), b.controller);
        return ia != ib ? ia < ib : a.L_m < b.L_m;
    });
    in.step_size = st.step_size.value_or(prepared.front().step_size);
    in.stop_time = st.stop_time.value_or(prepared.front().stop_time);
    in.output_interval = st.output_interval;
    in.sampled_data_bound_rad = sampled_data_bound_rad;
    write_text(st.out / "metrics.csv", metrics_csv(results));
    write_text(st.out / "coupling.csv", coupling_csv(results));
    write_text(st.out / "eigenvalues.csv", eigenvalues_csv(in.eigenvalues));
    write_text(st.out / "report.md", paper::make_report(in, *values));

    if (!args.flag("no-figures")) {
        try {
            const int n = draw_figures(st.out, results);
            std::cerr << "flm-cosim paper: " << n << " figures in " << (st.out / "figures").string() << "\n";
        } catch (const std::exception& e) {
            std::cerr << "flm-cosim paper: warning: figures not drawn: " << e.what() << "\n";
        }
    }
    std::cerr << "\n" << paper::summary_table(results);
    std::fprintf(
        stderr,
        "\nflm-cosim paper: %zu runs in %.1f s wall time; metrics.csv, coupling.csv, report.md in %s\n",
        results.size(), wall, st.out.string().c_str());
    return 0;
}

subcommand paper_command() {
    return {"paper", "run the paper's study: 24 scenarios, metrics, report and figures", run_paper};
}

} // namespace flm::cosim_app
