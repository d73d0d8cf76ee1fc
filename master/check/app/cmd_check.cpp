// `flm-cosim check MODEL.fmu [--schema DIR] [--stop-time T] [--step-size H] [--format text|json]`.
// Exit 0 when no rule reports an error, 5 when any does (warnings alone keep 0).

#include <iostream>

#include "flm/check/check.hpp"
#include "flm/cli/arguments.hpp"
#include "flm/cli/check_command.hpp"
#include "flm/master/errors.hpp"

namespace flm::cosim_app {

int run_check(const std::vector<std::string>& argv) {
    using master::errc;
    using master::error;
    const std::vector<option_spec> specs = {
        {"schema", "DIR", "also validate modelDescription.xml against DIR/fmi2ModelDescription.xsd"},
        {"stop-time", "T", "run the FMU to T (default: a few steps of its DefaultExperiment)"},
        {"step-size", "H", "communication step (default: the DefaultExperiment's stepSize)"},
        {"format", "text|json", "report format (default text)"},
        {"list-rules", nullptr, "print the rule catalogue (Markdown) and exit"},
    };
    const auto args = parse_args(argv, specs);
    const std::string usage =
        "flm-cosim check MODEL.fmu [--schema DIR] [--stop-time T] [--step-size H] [--format json]";
    if (args.help) {
        std::cout << help_text(
            usage,
            "Validates an FMI 2.0 co-simulation FMU against a numbered rule catalogue\n"
            "(archive, XSD, model description, model structure, capabilities, binary,\n"
            "and a short run: instantiate, initialise, steps, terminate). One line per\n"
            "finding, then a summary. Exit 0 when clean, 5 when any rule reports an error.\n"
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
    return {"check", "validate an FMU against the FMI 2.0 co-simulation rules (exit 5 on violations)",
            run_check};
}

} // namespace flm::cosim_app
