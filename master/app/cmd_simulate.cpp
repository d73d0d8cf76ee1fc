// `flm-cosim simulate MODEL.fmu`: one FMU alone, like fmusim.

#include <iostream>
#include <optional>

#include "flm/cli/common.hpp"
#include "flm/cli/core_commands.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/input_csv.hpp"
#include "flm/master/interruption.hpp"

namespace flm::cosim_app {

using namespace flm::master;

int run_simulate(const std::vector<std::string>& argv) {
    auto specs = common_options();
    const auto args = parse_args(argv, specs);
    const std::string usage = "flm-cosim simulate MODEL.fmu [options]";
    if (args.help) {
        std::cout << help_text(
            usage,
            "Simulates one co-simulation FMU alone. Defaults: start and stop time and step size from the\n"
            "FMU's DefaultExperiment, else 0, 1 and (stop - start)/500. The CSV has `time` and one column\n"
            "per output (`<variable>`; outputs sharing a value reference under every name unless\n"
            "--no-aliases). Inputs from --input-file: Real ones interpolated linearly between rows\n"
            "(--input-interpolation hold: the last row at or before t), others held; a time given twice is\n"
            "a jump; after the last row the last values stay, before the first row the start values.\n"
            "A stop time less than 1e-9 steps after the start, or a step larger than the interval when the\n"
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
    const output_target output = output_before_loading(args, file);
    std::vector<std::filesystem::path> input_files = {file};
    if (auto in = args.text("input-file"))
        input_files.emplace_back(*in);
    output.refuse_inputs(input_files); // before the FMU is loaded
    instance_factory instances(args);
    const auto description = instances.description(file);
    const auto& md = *description;
    const std::string instance = md.co_simulation.model_identifier;

    system_structure sys;
    sys.add_instance(instance, description);
    apply_sets(sys, args, instance);

    experiment ex;
    ex.start_time = args.real("start-time").value_or(md.experiment.start_time.value_or(0.0));
    ex.stop_time = args.real("stop-time").value_or(md.experiment.stop_time.value_or(ex.start_time + 1.0));
    ex.step_size = args.real("step-size")
                       .value_or(md.experiment.step_size.value_or((ex.stop_time - ex.start_time) / 500.0));
    ex.output_interval = args.real("output-interval");
    if (auto t = args.real("timeout"))
        ex.timeout = std::chrono::duration<double>(*t);
    ex.allow_nonfinite = args.flag("allow-nonfinite");
    check_interval(ex, sys);
    auto inputs = input_schedule_from(args, sys, true);

    const auto recorded = choose_recorded(sys, args, true);

    auto s = instances.make(file, instance);
    fixed_step_algorithm algo(sys, {s.get()}, ex);
    algo.set_recorded(recorded);
    if (inputs)
        algo.set_external_inputs([&](double t, bool) { inputs->apply(*s, t); });
    run_to_csv(algo, output);
    return 0;
}

} // namespace flm::cosim_app
