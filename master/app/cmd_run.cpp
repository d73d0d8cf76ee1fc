// `flm-cosim run SYSTEM.ssd|.ssp`: a system of FMUs (SSP 1.0 subset).

#include <cmath>
#include <iostream>

#include "flm/cli/common.hpp"
#include "flm/cli/core_commands.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/input_file.hpp"
#include "flm/master/interruption.hpp"
#include "flm/master/ssp_reader.hpp"

namespace flm::cosim_app {

using namespace flm::master;

int run_run(const std::vector<std::string>& argv) {
    auto specs = common_options();
    specs.push_back({"jacobi", nullptr,
                     "Jacobi transfers (one-step delay on direct feedthrough; breaks algebraic loops)"});
    const auto args = parse_args(argv, specs);
    const std::string usage = "flm-cosim run SYSTEM.ssd|SYSTEM.ssp [options]";
    if (args.help) {
        std::cout << help_text(
            usage,
            "Runs a system of co-simulation FMUs described in SSP 1.0 (the subset in master/README.md).\n"
            "Times: --start-time/--stop-time, else the file's ssd:DefaultExperiment (start default 0).\n"
            "Step: --step-size, else the org.flm-fmu stepSize annotation, else OSP's osp:FixedStepAlgorithm\n"
            "baseStepSize, else the FMUs' DefaultExperiment stepSize if they agree (`flm-cosim info` on the\n"
            "file prints the choice). Columns are `<instance>.<variable>` (`sub.comp.var` in nested "
            "systems).\n"
            "Transfers are Gauss-Seidel in dependency order (no delay along direct feedthrough) unless\n"
            "--jacobi is given. --set takes instance.variable=value. --input-file columns are\n"
            "instance.variable; Real inputs are interpolated linearly between rows (--input-interpolation\n"
            "hold: the last row at or before t), others held; a time given twice is a jump.\n"
            "A stop time less than 1e-9 steps after the start, or a step larger than the interval when an\n"
            "FMU cannot shorten it, is a usage error.\n"
            "FMU code runs inside this process and is trusted; --isolate gives each instance a child "
            "process.",
            specs);
        return 0;
    }
    if (args.positional.size() != 1)
        throw error(errc::usage, "usage: " + usage);
    const interruption::graceful_scope graceful; // SIGINT/SIGTERM/SIGHUP stop the run between steps
    const std::filesystem::path file = args.positional.front();
    check_input_file(file, errc::bad_system, "a system file (.ssd or .ssp)");
    const output_target output = output_before_loading(args, file);
    instance_factory instances(args);
    const system_file sf = read_system_file(file);
    std::vector<std::filesystem::path> input_files = {file};
    for (const auto& c : sf.components)
        input_files.push_back(c.path);
    input_files.insert(input_files.end(), sf.parameter_files.begin(), sf.parameter_files.end());
    if (auto in = args.text("input-file"))
        input_files.emplace_back(*in);
    output.refuse_inputs(input_files); // before any FMU is loaded
    std::vector<std::string> notices = sf.notices;
    system_structure sys = build_system(
        sf, [&](const std::filesystem::path& p) { return instances.description(p); }, &notices);
    for (const auto& n : notices)
        std::cerr << n << "\n";
    apply_sets(sys, args, "");
    auto inputs = input_schedule_from(args, sys, false);

    experiment ex;
    ex.start_time = args.real("start-time").value_or(sf.start_time.value_or(0.0));
    auto stop = args.real("stop-time");
    if (!stop)
        stop = sf.stop_time;
    if (!stop)
        throw error(errc::usage,
                    "no stop time: give --stop-time or ssd:DefaultExperiment stopTime in " + sf.display);
    ex.stop_time = *stop;
    ex.step_size = choose_step(args, sf, sys);
    ex.output_interval = args.real("output-interval");
    ex.jacobi = args.flag("jacobi");
    ex.allow_nonfinite = args.flag("allow-nonfinite");
    if (auto t = args.real("timeout"))
        ex.timeout = std::chrono::duration<double>(*t);
    check_interval(ex, sys);

    const auto recorded = choose_recorded(sys, args, false);

    std::vector<std::unique_ptr<slave>> slaves;
    std::vector<slave*> raw;
    for (std::size_t i = 0; i < sys.instances().size(); ++i) {
        try { // a component of an .ssp is named inside it, not by its temporary path
            slaves.push_back(instances.make(sf.components[i].path, sys.instances()[i].name));
        } catch (const fmu_error& e) {
            throw fmu_error(e.code(), e.instance(), e.function(), e.time(),
                            sf.with_display_names(e.detail()));
        } catch (const error& e) {
            throw error(e.code(), sf.with_display_names(e.what()));
        }
        raw.push_back(slaves.back().get());
    }
    std::unique_ptr<fixed_step_algorithm> algo_ptr;
    try {
        algo_ptr = std::make_unique<fixed_step_algorithm>(sys, raw, ex);
    } catch (const error& e) {
        throw error(e.code(), sf.display + ": " + e.what()); // the loop or the times are the file's
    }
    fixed_step_algorithm& algo = *algo_ptr;
    algo.set_recorded(recorded);
    if (inputs)
        algo.set_external_inputs([&](double t, bool) { inputs->apply(raw, t); });
    run_to_csv(algo, output);
    return 0;
}

} // namespace flm::cosim_app
