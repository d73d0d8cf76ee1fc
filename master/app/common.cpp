#include "flm/cli/common.hpp"

#include <cmath>
#include <iostream>
#include <sstream>
#include <unordered_set>

#include "flm/master/errors.hpp"
#include "flm/master/input_file.hpp"
#include "flm/master/isolated_slave.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/observers.hpp"

namespace flm::cosim_app {

using namespace flm::master;

std::vector<option_spec> common_options() {
    return {
        {"start-time", "T", "start time (default: the file's DefaultExperiment, else 0)"},
        {"stop-time", "T", "stop time"},
        {"step-size", "H", "communication step size"},
        {"output-file", "FILE",
         "result CSV (default: <name>_out.csv in the current folder; - is standard output; devices and FIFOs "
         "are written through, symlinks followed)"},
        {"output-interval", "DT", "record every DT (a whole multiple of the step size; default: every step)"},
        {"output-variables", "A,B,...", "columns to record (default: every output)"},
        {"set", "NAME=VALUE", "set a parameter or input before initialisation", true},
        {"input-file", "FILE",
         "input CSV: a 'time' column and one column per input (`variable` for simulate, `instance.variable` "
         "for run)"},
        {"input-interpolation", "MODE",
         "Real inputs between the rows of --input-file: linear (default) or hold (the last row at or before "
         "t)"},
        {"no-aliases", nullptr,
         "record one name of outputs that share a value reference (default: every name)"},
        {"log-level", "LEVEL", "FMU messages shown: error, warning (default), info, debug"},
        {"trace-fmi", nullptr, "print every fmi2 call with its arguments and status on stdout"},
        {"timeout", "SECONDS",
         "stop with exit code 6 after this much wall-clock time (checked between steps; with --isolate also "
         "inside every fmi2 call)"},
        {"isolate", nullptr,
         "run each FMU instance in its own child process: a crash or hang of its code is reported, not "
         "shared"},
        {"allow-nonfinite", nullptr,
         "record and pass on NaN and +-Inf values (said once) instead of stopping with exit code 4"},
    };
}

slave_options slave_options_from(const parsed_args& args) {
    slave_options o;
    if (auto level = args.text("log-level")) {
        auto parsed = parse_log_level(*level);
        if (!parsed)
            throw error(errc::usage,
                        "--log-level: '" + *level + "' is not one of error, warning, info, debug");
        o.level = *parsed;
    }
    o.trace_fmi = args.flag("trace-fmi");
    return o;
}

std::shared_ptr<const fmu> fmu_cache::get(const std::filesystem::path& file) {
    std::error_code ec;
    auto key = std::filesystem::weakly_canonical(file, ec);
    if (ec)
        key = file;
    auto it = loaded_.find(key);
    if (it != loaded_.end())
        return it->second;
    check_input_file(file, errc::bad_archive, "an FMU file");
    auto f = fmu::load(file);
    loaded_[key] = f;
    return f;
}

instance_factory::instance_factory(const parsed_args& args)
    : options_(slave_options_from(args)), isolated_(args.flag("isolate")), timeout_(args.real("timeout")) {
    if (timeout_ && !(*timeout_ > 0))
        throw error(errc::usage, "--timeout: must be a positive number of seconds");
}

std::shared_ptr<const model_description> instance_factory::description(const std::filesystem::path& file) {
    if (!isolated_) {
        auto f = cache_.get(file);
        return std::shared_ptr<const model_description>(f, &f->description());
    }
    std::error_code ec;
    auto key = std::filesystem::weakly_canonical(file, ec);
    if (ec)
        key = file;
    auto it = descriptions_.find(key);
    if (it != descriptions_.end())
        return it->second;
    check_input_file(file, errc::bad_archive, "an FMU file");
    auto md = read_fmu_description(file);
    descriptions_[key] = md;
    return md;
}

std::unique_ptr<slave> instance_factory::make(const std::filesystem::path& file,
                                              const std::string& instance) {
    if (!isolated_)
        return make_fmu_slave(cache_.get(file), instance, options_);
    isolation_options iso;
    if (timeout_)
        iso.call_timeout = std::chrono::duration<double>(*timeout_);
    return make_isolated_slave(file, description(file), instance, options_, iso);
}

std::vector<recorded_variable> choose_recorded(const system_structure& sys, const parsed_args& args,
                                               bool single) {
    std::vector<recorded_variable> out;
    auto header = [&](const variable_ref& r) {
        return single ? sys.variable(r).name : sys.name_of(r);
    };
    if (auto list = args.text("output-variables")) {
        std::stringstream in(*list);
        std::string name;
        while (std::getline(in, name, ',')) {
            if (name.empty())
                continue;
            variable_ref r;
            try {
                r = single ? sys.resolve({sys.instances().front().name, name})
                           : sys.resolve(variable_id::parse(name));
            } catch (const error& e) {
                throw error(errc::usage, std::string("--output-variables: ") + e.what());
            }
            out.push_back({r, header(r)});
        }
        if (out.empty())
            throw error(errc::usage, "--output-variables: no variable named");
        return out;
    }
    const bool aliases = !args.flag("no-aliases");
    for (std::size_t i = 0; i < sys.instances().size(); ++i) {
        const auto& vars = sys.instances()[i].description->variables;
        std::unordered_set<std::size_t> recorded_sets; // alias_of of the outputs recorded so far
        for (std::size_t v = 0; v < vars.size(); ++v)
            if (vars[v].causality_ == causality::output &&
                (aliases || recorded_sets.insert(vars[v].alias_of).second))
                out.push_back({{i, v}, header({i, v})});
    }
    return out;
}

void apply_sets(system_structure& sys, const parsed_args& args, const std::string& single_instance) {
    for (const auto& s : args.all("set")) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0)
            throw error(errc::usage, "--set '" + s + "': expected NAME=VALUE");
        const std::string name = s.substr(0, eq);
        const std::string text = s.substr(eq + 1);
        const variable_id id =
            single_instance.empty() ? variable_id::parse(name) : variable_id{single_instance, name};
        bool structural = false;
        try {
            const variable_ref r = sys.resolve(id);
            const auto& md = *sys.instances()[r.instance].description;
            structural = sys.variable(r).structural;
            if (!structural)
                sys.set_parameter(id, parse_value(sys.variable(r), md, text, "--set " + name));
        } catch (const error& e) {
            throw error(errc::usage, std::string(e.what()).rfind("--set", 0) == 0
                                         ? e.what()
                                         : "--set " + name + ": " + e.what());
        }
        if (structural) // FMI 3.0: a size of arrays, changed only in Configuration Mode
            throw error(
                errc::invalid_connection,
                "--set " + name +
                    ": a structural parameter cannot be set: that needs FMI 3.0 Configuration Mode, "
                    "which flm-cosim does not use (the arrays it sizes keep the size of its start value)");
    }
}

output_target output_before_loading(const parsed_args& args, const std::filesystem::path& input) {
    return output_target(args.text("output-file").value_or(default_output(input).string()));
}

void run_to_csv(fixed_step_algorithm& algo, const output_target& output) {
    csv_writer csv(output);
    progress_bar bar;
    algo.add_observer(&csv);
    algo.add_observer(&bar);
    algo.set_notice_sink([](const std::string& line) { std::cerr << "flm-cosim: " << line << "\n"; });
    try {
        algo.run();
    } catch (const error&) {
        if (csv.wrote_partial() && output.is_stream())
            std::cerr << "flm-cosim: the run did not complete; the rows written to " << output.display()
                      << " end with a '# INCOMPLETE:' line\n";
        else if (csv.wrote_partial())
            std::cerr << "flm-cosim: the run did not complete; what was recorded is in "
                      << csv.partial_path().string() << "\n";
        throw;
    }
}

std::filesystem::path default_output(const std::filesystem::path& input) {
    return input.stem().string() + "_out.csv";
}

step_choice choose_step_and_source(const parsed_args& args, const system_file& sf,
                                   const system_structure& sys) {
    step_choice choice;
    if (auto given = args.real("step-size")) {
        choice = {*given, "--step-size"};
    } else if (sf.step_size) {
        choice = {*sf.step_size, "the org.flm-fmu annotation (stepSize) of " + sf.display};
    } else if (sf.osp_step_size) {
        choice = {*sf.osp_step_size,
                  "the OSP annotation (osp:FixedStepAlgorithm baseStepSize) of " + sf.display};
    } else {
        std::optional<double> agreed;
        std::string first;
        std::size_t giving = 0;
        for (const auto& inst : sys.instances()) {
            const auto& h = inst.description->experiment.step_size;
            if (!h)
                continue;
            ++giving;
            if (agreed && *agreed != *h)
                throw error(
                    errc::usage,
                    "no step size given: SSP 1.0 has none, " + sf.display +
                        " has neither an org.flm-fmu stepSize nor an OSP baseStepSize annotation, and "
                        "the FMUs' DefaultExperiment step sizes differ ('" +
                        first + "' " + format_real(*agreed) + ", '" + inst.name + "' " + format_real(*h) +
                        "); use --step-size");
            if (!agreed) {
                agreed = h;
                first = inst.name;
            }
        }
        if (!agreed)
            throw error(errc::usage,
                        "no step size given: SSP 1.0 has none, " + sf.display +
                            " has neither an org.flm-fmu stepSize nor an OSP baseStepSize "
                            "annotation, and no FMU has a DefaultExperiment stepSize; use --step-size");
        choice = {*agreed, "the FMUs' DefaultExperiment stepSize (" +
                               (giving == 1 ? "given by '" + first + "' only"
                                            : "the " + std::to_string(giving) + " that give one agree") +
                               ")"};
    }
    // OSP's per-component step size hint means a step-size factor (a multiple of the base step).
    for (const auto& c : sf.components) {
        if (!c.osp_step_size_hint)
            continue;
        const double factor = std::max(1.0, std::round(*c.osp_step_size_hint / choice.step_size));
        if (factor > 1.0)
            throw error(errc::bad_system,
                        sf.display + ":" + std::to_string(c.line) + ": component '" + c.name +
                            "' asks for a step of " + format_real(*c.osp_step_size_hint) +
                            " (osp:StepSizeHint), a step-size factor of " + format_real(factor) +
                            " over the communication step " + format_real(choice.step_size) + " from " +
                            choice.source +
                            ": multi-rate stepping is not supported (every component steps with the same "
                            "communication step)");
    }
    return choice;
}

double choose_step(const parsed_args& args, const system_file& sf, const system_structure& sys) {
    return choose_step_and_source(args, sf, sys).step_size;
}

void check_interval(const experiment& ex, const system_structure& sys) {
    if (!(ex.stop_time > ex.start_time) || !(ex.step_size > 0) || !std::isfinite(ex.step_size))
        return; // the algorithm refuses these with its own message
    const double steps = (ex.stop_time - ex.start_time) / ex.step_size;
    // The algorithm takes whole steps and a stop time within 1e-9 steps of the grid counts as on it.
    if (steps <= 1e-9)
        throw error(errc::usage, "the stop time " + format_real(ex.stop_time) + " is only " +
                                     format_real(ex.stop_time - ex.start_time) + " after the start time " +
                                     format_real(ex.start_time) + ", less than 1e-9 steps of " +
                                     format_real(ex.step_size) +
                                     ": no step would be taken and the result would hold only t = start");
    if (steps < 1.0 - 1e-9)
        for (const auto& inst : sys.instances())
            if (!inst.description->co_simulation.can_handle_variable_communication_step_size)
                throw error(
                    errc::usage,
                    "the step size " + format_real(ex.step_size) + " is larger than the interval " +
                        format_real(ex.stop_time - ex.start_time) + " from " + format_real(ex.start_time) +
                        " to " + format_real(ex.stop_time) + ", and FMU '" + inst.name +
                        "' cannot take the one shorter step instead (canHandleVariableCommunicationStepSize"
                        "=false); give a smaller --step-size");
}

std::optional<input_schedule> input_schedule_from(const parsed_args& args, const system_structure& sys,
                                                  bool single) {
    interpolation mode = interpolation::linear;
    if (auto text = args.text("input-interpolation")) {
        auto parsed = parse_interpolation(*text);
        if (!parsed)
            throw error(errc::usage, "--input-interpolation: '" + *text + "' is not one of linear, hold");
        mode = *parsed;
    }
    const auto file = args.text("input-file");
    if (!file) {
        if (args.flag("input-interpolation"))
            throw error(errc::usage, "--input-interpolation applies only with --input-file");
        return std::nullopt;
    }
    const input_table table = read_input_csv(*file);
    if (single)
        return input_schedule(table, *sys.instances().front().description, mode);
    return input_schedule(table, sys, mode);
}

} // namespace flm::cosim_app
