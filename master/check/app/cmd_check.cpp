// `flm-cosim check MODEL.fmu [--schema DIR] [--stop-time T] [--step-size H] [--max-steps N]
// [--timeout S] [--glibc-floor VERSION] [--format text|json]`.
// Exit 0 when no rule reports an error, 5 when any does (warnings alone keep 0).

#include <cmath>
#include <iostream>

#include "flm/check/check.hpp"
#include "flm/cli/arguments.hpp"
#include "flm/cli/check_command.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/platform_binaries.hpp"

namespace flm::cosim_app {

int run_check(const std::vector<std::string>& argv) {
    using master::errc;
    using master::error;
    const std::vector<option_spec> specs = {
        {"schema", "DIR",
         "also validate modelDescription.xml against DIR/fmi2ModelDescription.xsd (FMI 3.0: "
         "DIR/fmi3ModelDescription.xsd)"},
        {"stop-time", "T", "run the FMU to T (default: the DefaultExperiment's stopTime, else start + 1)"},
        {"step-size", "H", "communication step (default: the DefaultExperiment's stepSize)"},
        {"max-steps", "N", "stop the run stage after N steps, and say so (default 1000000)"},
        {"timeout", "S",
         "stop the run stage after S seconds of wall time, checked between steps, and say so"},
        {"glibc-floor", "VERSION",
         "a linux binary needing a newer GLIBC symbol version (e.g. 2.28) is an error naming the symbols"},
        {"format", "text|json", "report format (default text)"},
        {"list-rules", nullptr, "print the rule catalogue (Markdown) and exit"},
    };
    const auto args = parse_args(argv, specs);
    const std::string usage = "flm-cosim check MODEL.fmu [--schema DIR] [--stop-time T] [--step-size H] "
                              "[--max-steps N] [--timeout S] [--glibc-floor VERSION] [--format json]";
    if (args.help) {
        std::cout << help_text(
            usage,
            "Validates an FMI 2.0 or FMI 3.0 co-simulation FMU against a numbered rule catalogue\n"
            "(archive, XSD, model description, model structure, capabilities, platforms,\n"
            "binary, and a run of the whole default experiment: instantiate, initialise,\n"
            "steps, terminate). One line per finding, NOTE lines for skipped stages and\n"
            "limits, then a summary. Exit 0 when clean, 5 when any rule reports an error.\n"
            "An FMI 3.0 FMU gets the FMI 3.0 rules (ids of the FMI 2.0 rule plus 300).\n"
            "The FMU's code runs in this process.",
            specs);
        return 0;
    }
    if (args.flag("list-rules")) {
        check::write_catalogue_markdown(std::cout);
        return 0;
    }
    if (args.positional.size() != 1)
        throw error(errc::usage, "check takes exactly one MODEL.fmu (usage: " + usage + ")");
    const std::string format = args.text("format").value_or("text");
    if (format != "text" && format != "json")
        throw error(errc::usage, "--format: '" + format + "' is neither 'text' nor 'json'");
    check::options opts;
    if (auto dir = args.text("schema"))
        opts.schema_dir = *dir;
    opts.stop_time = args.real("stop-time");
    opts.step_size = args.real("step-size");
    if (opts.step_size && !(*opts.step_size > 0))
        throw error(errc::usage, "--step-size must be positive");
    if (auto n = args.real("max-steps")) {
        if (!(*n >= 1) || *n != std::floor(*n) || *n > 1e15)
            throw error(errc::usage, "--max-steps must be a whole number >= 1");
        opts.max_steps = static_cast<std::size_t>(*n);
    }
    opts.timeout = args.real("timeout");
    if (opts.timeout && !(*opts.timeout > 0))
        throw error(errc::usage, "--timeout must be positive");
    if (auto floor = args.text("glibc-floor")) {
        opts.glibc_floor = master::glibc_version(*floor);
        if (!opts.glibc_floor)
            throw error(errc::usage, "--glibc-floor: '" + *floor + "' is not a version like 2.28");
    }
    const std::filesystem::path file = args.positional.front();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw error(errc::bad_input_file, file.string() + ": no such file");
    const check::report r = check::run_check(file, opts);
    if (format == "json")
        check::write_json(std::cout, r);
    else
        check::write_text(std::cout, r);
    std::cout << std::flush;
    return r.clean() ? 0 : 5;
}

subcommand check_command() {
    return {"check", "validate an FMU against the FMI 2.0 or 3.0 co-simulation rules (exit 5 on violations)",
            run_check};
}

} // namespace flm::cosim_app
