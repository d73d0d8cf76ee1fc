// `flm-cosim paper`: option handling. The study itself (systems, runs on the study engine, read-back,
// coupling errors, the files) is flm/paper/study.hpp's; the figures are drawn here after it.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include "flm/cli/arguments.hpp"
#include "flm/cli/common.hpp"
#include "flm/cli/paper_command.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/interruption.hpp"
#include "flm/master/number_format.hpp"
#include "flm/paper/paper_values.hpp"
#include "flm/paper/report.hpp"
#include "flm/paper/scenarios.hpp"
#include "flm/paper/study.hpp"
#include "flm/study/files.hpp"

namespace flm::cosim_app {

using namespace flm::master;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split_list(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ','))
        if (!item.empty())
            out.push_back(item);
    return out;
}

std::vector<paper::paper_run> selected_runs(const parsed_args& args) {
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
    return runs;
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
         "folder of the generated <run_id>.ssp (default: <folder of flm-cosim>/../examples/paper in a build, "
         "../share/flm-fmu/paper installed)"},
        {"fmi", "2|3",
         "run the systems of the FMI 2.0 FMUs (2, default) or of their FMI 3.0 twins (3: the systems in the "
         "fmi3 folder of the default --ssp-dir; not with --ssp-dir)"},
        {"paper-values", "FILE",
         "the paper's printed values (default: <ssp-dir>/paper_values.csv; with --fmi 3 that of the FMI "
         "2.0 folder)"},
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
            "DIR/<run_id>.csv, metrics.csv, coupling.csv, eigenvalues.csv, report.md and figures/.\n"
            "If a run fails or diverges (a recorded signal not finite or beyond 1e6 in its unit),\n"
            "metrics.partial.csv names it and why, metrics.csv and report.md are not written, exit code 4.\n"
            "SIGINT, SIGTERM, SIGHUP: the running runs stop, metrics.partial.csv holds the finished ones,\n"
            "exit 128 + the signal.",
            specs);
        return 0;
    }
    if (!args.positional.empty())
        throw error(errc::usage, "usage: " + usage);
    interruption::install();                     // idempotent; before any thread exists
    const interruption::graceful_scope graceful; // a signal stops the work cleanly, what is done is kept
    paper::study_settings st;
    st.out = args.text("out").value_or("results");
    st.output_interval = args.real("output-interval").value_or(2e-3);
    st.step_size = args.real("step-size");
    st.stop_time = args.real("stop-time");
    st.slave = slave_options_from(args);
    st.jobs = std::max(1u, std::thread::hardware_concurrency());
    if (auto j = args.real("jobs")) {
        if (!(*j >= 1.0) || *j != std::floor(*j) || *j > 256.0)
            throw error(errc::usage, "--jobs: expected a whole number from 1 to 256");
        st.jobs = static_cast<std::size_t>(*j);
    }
    st.runs = selected_runs(args);
    const std::string fmi = args.text("fmi").value_or("2");
    if (fmi != "2" && fmi != "3")
        throw error(errc::usage, "--fmi: expected 2 or 3, not '" + fmi + "'");
    if (fmi == "3" && args.text("ssp-dir"))
        throw error(errc::usage, "--fmi 3 selects the default --ssp-dir's fmi3 folder; give one of them");
    const fs::path default_dir = flm::study::data_file("examples/paper", "share/flm-fmu/paper");
    st.ssp_dir = args.text("ssp-dir").value_or(default_dir.string());
    if (fmi == "3")
        st.ssp_dir = default_dir / "fmi3"; // the same systems on the FMI 3.0 FMUs
    const fs::path values_dir = fmi == "3" ? default_dir : st.ssp_dir;
    st.configure = [&args](system_structure& sys) {
        apply_sets(sys, args, "");
    };
    const fs::path values_file =
        args.text("paper-values").value_or((values_dir / "paper_values.csv").string());
    std::optional<paper::paper_values> values;
    try {
        values = paper::paper_values::load(values_file);
    } catch (const paper::paper_values_error& e) {
        throw error(errc::bad_input_file, e.what());
    }
    paper::check_study_times(st);

    const auto outcome = paper::run_study(st, std::cerr);
    const auto files = paper::write_study(st, outcome, *values);
    if (!files.complete) {
        std::cerr << "flm-cosim paper: " << files.failed << " of " << st.runs.size() << " runs failed"
                  << (files.missing > 0 ? ", " + std::to_string(files.missing) + " not run" : std::string())
                  << "; metrics.csv and report.md not written; see "
                  << (st.out / "metrics.partial.csv").string() << "\n";
        return outcome.signal != 0 ? 128 + outcome.signal : 4;
    }
    if (!args.flag("no-figures")) {
        try {
            const int n = paper::draw_study_figures(st.out, files.results, st.jobs);
            std::cerr << "flm-cosim paper: " << n << " figures in " << (st.out / "figures").string() << "\n";
        } catch (const std::exception& e) {
            std::cerr << "flm-cosim paper: warning: figures not drawn: " << e.what() << "\n";
        }
    }
    std::cerr << "\n" << paper::summary_table(files.results);
    std::fprintf(
        stderr,
        "\nflm-cosim paper: %zu runs in %.1f s wall time; metrics.csv, coupling.csv, report.md in %s\n",
        files.results.size(), outcome.seconds, st.out.string().c_str());
    return 0;
}

subcommand paper_command() {
    return {"paper", "run the paper's study: 24 scenarios, metrics, report and figures", run_paper};
}

} // namespace flm::cosim_app
