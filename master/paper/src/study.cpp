// The paper's study on the study engine (study.hpp).
#include "flm/paper/study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>

#include "flm/master/errors.hpp"
#include "flm/master/fixed_step_algorithm.hpp"
#include "flm/master/interruption.hpp"
#include "flm/master/observers.hpp"
#include "flm/master/safe_output.hpp"
#include "flm/paper/figures.hpp"
#include "flm/paper/reference_loops.hpp"
#include "flm/study/batch.hpp"
#include "flm/study/system_loader.hpp"

namespace flm::paper {

using namespace flm::master;
namespace fs = std::filesystem;
using study::run_status;

namespace {

// Columns of DIR/<run_id>.csv, in this order, and where each comes from.
const std::pair<const char*, const char*> result_columns[] = {
    {"r", "reference.r"},
    {"theta", "plant.theta"},
    {"alpha", "plant.alpha"},
    {"theta_dot", "plant.theta_dot"},
    {"alpha_dot", "plant.alpha_dot"},
    {"tip", "plant.tip"},
    {"V_m", "controller.V_m"},
};
constexpr std::array<std::size_t, 4> metric_signals{0, 1, 2, 6}; // r, theta, alpha, V_m

struct prepared_run {
    paper_run run;
    study::prepared_system system;
    double step_size = 1e-4;
    double stop_time = 5.0;
};

std::size_t index_of(const model_description& md, const std::string& name, const std::string& instance) {
    for (std::size_t i = 0; i < md.variables.size(); ++i)
        if (md.variables[i].name == name)
            return i;
    throw error(errc::model_error, instance + ": the FMU has no variable '" + name + "' to read back");
}

// Reads `names` (numbers) from a slave (allowed after fmi2Terminate: FMI 2.0 CS state "terminated").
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

std::string read_text(slave& s, const std::string& name) {
    const std::size_t idx[] = {index_of(s.description(), name, s.name())};
    value v[1];
    s.get(idx, v);
    if (const auto* text = std::get_if<std::string>(&v[0]))
        return *text;
    return to_string(v[0]);
}

value_lookup lookup_in(const std::map<std::string, double>& m) {
    return [&m](const std::string& name) {
        return m.at(name);
    };
}

bool has_variable(const model_description& md, const std::string& name) {
    return std::any_of(md.variables.begin(), md.variables.end(),
                       [&](const auto& v) { return v.name == name; });
}

// After a complete run: the values the reference loops need, read back from the FMUs; the coupling errors
// against the continuous and the exact sampled-data loops; what the report says of the designs.
void read_back_and_couple(const study::run_context& c, const memory_recorder& mem, study_run& out) {
    const auto& sys = c.system;
    slave& controller = *c.slaves[sys.instance_index("controller")];
    slave& plant = *c.slaves[sys.instance_index("plant")];
    auto plant_names = plant_readback_names();
    plant_names.push_back("disturbance_angle");
    const auto pv = read_back(plant, plant_names);
    auto c_names = controller_readback_names(out.run.controller_fmu);
    for (const char* extra : {"L_design", "gamma", "gamma_opt"})
        if (has_variable(controller.description(), extra))
            c_names.push_back(extra);
    const auto cv = read_back(controller, c_names);
    if (has_variable(plant.description(), "solver"))
        out.plant_solver = read_text(plant, "solver");
    if (c.disturbance_time.has_value() != out.run.disturbance)
        throw error(errc::bad_system, "the plant's disturbance_angle does not match run " + out.run.run_id);

    const auto& time = mem.times();
    const auto theta = mem.column("theta");
    const auto alpha = mem.column("alpha");
    const auto params = plant_from_fmu(lookup_in(pv));
    const auto k = controller_from_fmu(out.run.controller_fmu, lookup_in(cv));
    const auto cl = continuous_loop(params, k);
    std::optional<theta_jump> jump;
    if (c.disturbance_time)
        jump = theta_jump{*c.disturbance_time, pv.at("disturbance_angle")};
    const double r_value = mem.column("r").back();
    const auto ct = continuous_response(cl, time, r_value, jump);
    const auto& plan = c.algorithm.plan();
    const sampled_plan sp{plan.h, plan.full_steps, plan.last_step, plan.output_every};
    const auto sd = sampled_data_response(params, k, sp, r_value, jump);
    out.result.coupling_continuous_rad = max_state_difference(theta, alpha, ct);
    out.result.coupling_sampled_data_rad = max_state_difference(theta, alpha, sd);
    double rate = 0.0;
    for (const auto& col : {mem.column("theta_dot"), mem.column("alpha_dot")})
        for (const double x : col)
            rate = std::max(rate, std::abs(x));
    out.result.coupling_continuous_bound_rad = plan.h * rate;
    out.eigenvalues = closed_loop_eigenvalues(cl);
    char line[200];
    if (out.run.controller_fmu == "flm_lqr") {
        std::snprintf(line, sizeof line, "[%.6g %.6g %.6g %.6g]", cv.at("K_1"), cv.at("K_2"), cv.at("K_3"),
                      cv.at("K_4"));
        out.lqr_gain_text = line;
    }
    if (cv.count("gamma")) {
        std::snprintf(line, sizeof line, "read back from %s: L_design = %g m, gamma = %.6g, gamma_opt = %.6g",
                      out.run.controller_fmu.c_str(), cv.at("L_design"), cv.at("gamma"), cv.at("gamma_opt"));
        out.designed_lines.push_back(line);
    }
}

study_run execute(const prepared_run& p, const study_settings& s) {
    study_run out;
    out.run = p.run;
    out.step_size = s.step_size.value_or(p.step_size);
    out.stop_time = s.stop_time.value_or(p.stop_time);
    const auto& sys = p.system.structure;
    study::scenario sc;
    sc.id = {p.run.run_id, p.run.controller, p.run.L_m};
    sc.experiment.start_time = 0.0;
    sc.experiment.stop_time = out.stop_time;
    sc.experiment.step_size = out.step_size;
    sc.experiment.output_interval = s.output_interval;
    sc.slave = s.slave;
    for (const auto& [header, var] : result_columns)
        sc.columns.push_back({sys.resolve(variable_id::parse(var)), header});
    sc.signals = metric_signals;
    sc.disturbance = std::array<variable_ref, 2>{sys.resolve({"plant", "disturbance_angle"}),
                                                 sys.resolve({"plant", "disturbance_time"})};
    sc.series_file = s.out / (p.run.run_id + ".csv");
    sc.divergence_bound = study_divergence_bound;
    memory_recorder mem; // the coupling errors need the whole (2501-sample) series
    sc.observers.push_back(&mem);
    sc.after_run = [&](const study::run_context& c) {
        read_back_and_couple(c, mem, out);
    };
    const auto r = study::run_scenario(p.system, sc);
    out.status = r.status;
    out.message = r.status == run_status::diverged ? "diverged: " + r.message : r.message;
    out.seconds = r.seconds;
    out.result.run = p.run;
    if (r.metrics)
        out.result.metrics = *r.metrics;
    return out;
}

std::string metrics_csv(const std::vector<run_result>& runs) {
    std::string s(metrics_csv_header);
    s += "\n";
    for (const auto& r : runs)
        s += format_metrics_row(r.metrics) + "\n";
    return s;
}

std::string coupling_csv(const std::vector<run_result>& runs) {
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

std::string eigenvalues_csv(const std::vector<design_eigenvalues>& eig) {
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

// "cvode", or "cvode (16 runs), exact_hold (8 runs)" when the runs differ.
std::string solvers_text(const std::vector<study_run>& runs) {
    std::map<std::string, std::size_t> count;
    for (const auto& r : runs)
        ++count[r.plant_solver.empty() ? "(no solver parameter)" : r.plant_solver];
    if (count.size() == 1)
        return count.begin()->first;
    std::string s;
    for (const auto& [name, n] : count)
        s += (s.empty() ? "" : ", ") + name + " (" + std::to_string(n) + " runs)";
    return s;
}

report_inputs report_of(const study_outcome& o, const std::vector<run_result>& results) {
    report_inputs in;
    in.runs = results;
    std::map<std::pair<std::string, long>, bool> seen;
    for (const bool dist_pass : {false, true})
        for (const auto& r : o.runs) {
            if (r.run.disturbance != dist_pass)
                continue;
            auto& s = seen[{r.run.controller, std::lround(r.run.L_m * 100.0)}];
            if (s)
                continue;
            s = true;
            in.eigenvalues.push_back({r.run.controller, r.run.L_m, r.eigenvalues});
            if (in.designed_controller_lines.empty())
                in.designed_controller_lines = r.designed_lines;
            if (in.lqr_gain_text.empty())
                in.lqr_gain_text = r.lqr_gain_text;
        }
    std::sort(in.eigenvalues.begin(), in.eigenvalues.end(), [](const auto& a, const auto& b) {
        const auto& order = paper_controllers();
        const auto ia = std::find(order.begin(), order.end(), a.controller);
        const auto ib = std::find(order.begin(), order.end(), b.controller);
        return ia != ib ? ia < ib : a.L_m < b.L_m;
    });
    in.step_size = o.runs.front().step_size;
    in.stop_time = o.runs.front().stop_time;
    in.sampled_data_bound_rad = sampled_data_bound_rad;
    in.plant_solver = solvers_text(o.runs);
    return in;
}

} // namespace

void check_study_times(const study_settings& s) {
    experiment ex;
    ex.stop_time = s.stop_time.value_or(5.0);
    ex.step_size = s.step_size.value_or(1e-4);
    ex.output_interval = s.output_interval;
    try {
        (void)plan_steps(ex, true, "");
    } catch (const error& e) {
        throw error(errc::usage, e.what());
    }
    const bool any_dist =
        std::any_of(s.runs.begin(), s.runs.end(), [](const auto& r) { return r.disturbance; });
    if (any_dist && !(ex.stop_time > paper_disturbance_time + s.output_interval))
        throw error(errc::usage, "--stop-time must be later than the disturbance at t = 2 s (plus one output "
                                 "interval) for the disturbance runs to be measured");
}

study_outcome run_study(const study_settings& s, std::ostream& progress) {
    check_study_times(s);
    std::error_code ec;
    fs::create_directories(s.out, ec);
    if (ec)
        throw error(errc::io_error, "output not written: " + s.out.string() +
                                        ": cannot create the output folder (" + ec.message() + ")");
    (void)output_target(s.out / "metrics.csv"); // the folder is writable, before any FMU is loaded
    for (const char* stale :
         {"metrics.csv", "report.md", "coupling.csv", "eigenvalues.csv", "metrics.partial.csv"})
        fs::remove(s.out / stale, ec); // a failed invocation must not leave an older complete-looking result

    // Every system loaded on this thread (each distinct FMU once), then the runs in parallel.
    study::fmu_library library;
    std::vector<prepared_run> prepared;
    for (const auto& run : s.runs) {
        const fs::path ssp = s.ssp_dir / (run.run_id + ".ssp");
        if (!fs::is_regular_file(ssp, ec))
            throw error(errc::bad_system, ssp.string() +
                                              ": no such file (the build generates it: cmake --build build "
                                              "--target flm_paper_ssp; or give --ssp-dir)");
        auto loaded = study::load_system(ssp, library); // the .ssp's extracted folder goes with `loaded`
        prepared_run p{run, std::move(loaded.system), loaded.file.step_size.value_or(1e-4),
                       loaded.file.stop_time.value_or(5.0)};
        if (s.configure)
            s.configure(p.system.structure);
        prepared.push_back(std::move(p));
    }

    study_outcome o;
    const auto began = std::chrono::steady_clock::now();
    const std::size_t jobs = std::max<std::size_t>(1, std::min(s.jobs, prepared.size()));
    progress << "flm-cosim paper: " << prepared.size() << " runs, " << jobs << " in parallel, results in "
             << s.out.string() << "\n";
    std::size_t next = 0;
    std::size_t done = 0;
    study::batch_options bo;
    bo.jobs = jobs;
    bo.stop = [] {
        return interruption::requested() != 0;
    };
    study::run_batch<study_run>(
        bo,
        [&]() -> std::optional<std::uint64_t> {
            return next < prepared.size() ? std::optional(next++) : std::nullopt;
        },
        [&](std::uint64_t i) { return execute(prepared[i], s); },
        [&](std::uint64_t, const study_run& r) {
            if (r.status == run_status::interrupted)
                return;
            char line[300];
            std::snprintf(line, sizeof line, "flm-cosim paper: [%zu/%zu] %s %s", ++done, prepared.size(),
                          r.run.run_id.c_str(), r.status == run_status::ok ? "done" : "FAILED");
            progress << line;
            if (r.status == run_status::ok) {
                std::snprintf(line, sizeof line, " (%.1f s)\n", r.seconds);
                progress << line;
            } else {
                progress << ": " << r.message << "\n";
            }
        },
        [&](std::uint64_t, study_run&& r) {
            if (r.status != run_status::interrupted)
                o.runs.push_back(std::move(r));
        });
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    o.signal = interruption::requested();
    return o;
}

study_files write_study(const study_settings& s, const study_outcome& o, const paper_values& values) {
    study_files f;
    std::vector<std::string> failed;
    for (const auto& r : o.runs) {
        if (r.status == run_status::ok)
            f.results.push_back(r.result);
        else
            failed.push_back(r.run.run_id + ": " + r.message);
    }
    f.failed = failed.size();
    f.missing = s.runs.size() - o.runs.size();
    std::vector<run_metrics> m;
    for (const auto& r : f.results)
        m.push_back(r.metrics);
    try {
        fill_robustness_indices(m);
    } catch (const std::invalid_argument& e) {
        throw error(errc::model_error, e.what());
    }
    for (std::size_t i = 0; i < m.size(); ++i)
        f.results[i].metrics = m[i];
    if (!failed.empty() || f.missing > 0) {
        std::string text = metrics_csv(f.results);
        for (const auto& why : failed) {
            std::string line = why;
            std::replace(line.begin(), line.end(), '\n', ' ');
            text += "# FAILED: " + line + "\n";
        }
        std::string reason = o.signal != 0 ? "interrupted by " + interruption::signal_name(o.signal) + ": " +
                                                 std::to_string(f.missing) + " of " +
                                                 std::to_string(s.runs.size()) + " runs not run"
                                           : std::string();
        if (!failed.empty())
            reason += (reason.empty() ? "" : "; ") + std::to_string(failed.size()) + " of " +
                      std::to_string(s.runs.size()) + " runs failed";
        text += incomplete_line(reason);
        write_output(s.out / "metrics.partial.csv", text);
        return f;
    }
    const auto in = report_of(o, f.results);
    write_output(s.out / "metrics.csv", metrics_csv(f.results));
    write_output(s.out / "coupling.csv", coupling_csv(f.results));
    write_output(s.out / "eigenvalues.csv", eigenvalues_csv(in.eigenvalues));
    write_output(s.out / "report.md", make_report(in, values));
    f.complete = true;
    return f;
}

int draw_study_figures(const fs::path& out, const std::vector<run_result>& runs, std::size_t processes) {
    const fs::path dir = out / "figures";
    fs::create_directories(dir);
    auto have = [&](const std::string& id) {
        return std::any_of(runs.begin(), runs.end(), [&](const auto& r) { return r.run.run_id == id; });
    };
    // Figs. 7-18: theta (odd) and alpha (even) per length, without (7-12) and with (13-18) the disturbance,
    // both paper controllers overlaid; then the same with our designed controller next to the LQR.
    std::vector<figure_job> jobs;
    int fig = 7;
    for (const bool dist : {false, true}) {
        for (const double L : {0.50, 0.75, 1.00}) {
            for (const bool position : {true, false}) {
                const int number = fig++;
                for (const bool designed : {false, true}) {
                    const std::vector<std::string> ctrls =
                        designed ? std::vector<std::string>{"Hinf-designed", "LQR"}
                                 : std::vector<std::string>{"PD-Hinf", "LQR"};
                    figure_spec spec;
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
                        const auto id = make_run_id(c, L, dist);
                        if (!have(id))
                            complete = false;
                        spec.series.push_back({out / (id + ".csv"), position ? "theta" : "alpha", c});
                    }
                    if (!complete)
                        continue;
                    if (position)
                        spec.series.push_back(
                            {out / (make_run_id(ctrls.front(), L, dist) + ".csv"), "r", "reference r"});
                    char name[120];
                    std::snprintf(name, sizeof name, "fig%02d_%s_%s_%s%s.png", number,
                                  position ? "theta" : "alpha", length_tag(L).c_str(),
                                  dist ? "dist" : "nodist", designed ? "_designed" : "");
                    jobs.push_back({std::move(spec), dir / name});
                }
            }
        }
    }
    draw_figures(jobs, {}, processes);
    return static_cast<int>(jobs.size());
}

} // namespace flm::paper
