#pragma once
// Pieces shared by `simulate` and `run`.

#include <filesystem>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flm/cli/arguments.hpp"
#include "flm/master/fixed_step_algorithm.hpp"
#include "flm/master/input_csv.hpp"
#include "flm/master/safe_output.hpp"
#include "flm/master/slave.hpp"
#include "flm/master/ssp_reader.hpp"
#include "flm/master/system.hpp"

namespace flm::cosim_app {

/// --log-level and --trace-fmi.
master::slave_options slave_options_from(const parsed_args& args);

/// Loads each FMU file once, however many instances use it.
class fmu_cache {
public:
    std::shared_ptr<const master::fmu> get(const std::filesystem::path& file);

private:
    std::map<std::filesystem::path, std::shared_ptr<const master::fmu>> loaded_;
};

/// Makes the instances of `run` and `simulate`: in this process (the default, which trusts the FMUs'
/// native code), or with --isolate one child process each (isolated_slave.hpp), where --timeout S
/// also bounds every fmi2 call to S seconds.
class instance_factory {
public:
    /// Reads --isolate, --timeout, --log-level and --trace-fmi.
    explicit instance_factory(const parsed_args& args);
    bool isolated() const noexcept { return isolated_; }
    /// The model description of `file`, read once. Isolated: without loading the FMU's code here.
    std::shared_ptr<const master::model_description> description(const std::filesystem::path& file);
    /// One instance of `file` named `instance`.
    std::unique_ptr<master::slave> make(const std::filesystem::path& file, const std::string& instance);

private:
    fmu_cache cache_;
    std::map<std::filesystem::path, std::shared_ptr<const master::model_description>> descriptions_;
    master::slave_options options_;
    bool isolated_ = false;
    std::optional<double> timeout_;
};

/// Columns: every output of every instance (every name of outputs that share a value reference,
/// as fmusim records them; with --no-aliases only the first output of each such set), or
/// `--output-variables a,b` (names as in the headers). `single`: headers are `<variable>`, else
/// `<instance>.<variable>`.
std::vector<master::recorded_variable> choose_recorded(const master::system_structure& sys,
                                                       const parsed_args& args, bool single);

/// Applies every `--set name=value`: `instance.variable=value`, or `variable=value` when
/// `single_instance` is non-empty.
void apply_sets(master::system_structure& sys, const parsed_args& args, const std::string& single_instance);

/// The --output-file (default: default_output(input)), inspected before any FMU is loaded: a missing
/// or unwritable folder is error(io_error) naming it, a folder or block device error(usage).
master::output_target output_before_loading(const parsed_args& args, const std::filesystem::path& input);

/// Runs with a CSV writer at `output` and a progress bar; prints the algorithm's notices and reports a
/// partial result on stderr.
void run_to_csv(master::fixed_step_algorithm& algo, const master::output_target& output);

/// `<stem of input>_out.csv` in the current folder.
std::filesystem::path default_output(const std::filesystem::path& input);

/// The communication step of a system file and where it comes from, in this order: --step-size;
/// the file's org.flm-fmu stepSize annotation; OSP's osp:FixedStepAlgorithm baseStepSize; the FMUs'
/// DefaultExperiment stepSize if they all agree. A usage error otherwise. A component whose
/// osp:StepSizeHint asks for a step-size factor above 1 is refused (error(bad_system)): every
/// component steps with the same communication step.
struct step_choice {
    double step_size = 0.0;
    std::string source; ///< e.g. "--step-size", "the OSP annotation (osp:FixedStepAlgorithm baseStepSize)"
};
step_choice choose_step_and_source(const parsed_args& args, const master::system_file& sf,
                                   const master::system_structure& sys);
/// choose_step_and_source's step size.
double choose_step(const parsed_args& args, const master::system_file& sf,
                   const master::system_structure& sys);

/// Usage errors of the times, before anything is instantiated: a stop time so close to the start
/// that no step would be taken (the result would hold only t = start), and a step larger than the
/// interval when an FMU cannot shorten it (canHandleVariableCommunicationStepSize=false).
void check_interval(const master::experiment& ex, const master::system_structure& sys);

/// --input-file and --input-interpolation: the schedule of the CSV's inputs, if a file is given.
/// `single`: columns name the variables of instance 0 (simulate), else `instance.variable` (run).
std::optional<master::input_schedule> input_schedule_from(const parsed_args& args,
                                                          const master::system_structure& sys, bool single);

/// `info` on a .ssd or .ssp: the system (components, connections with their transforms, times) and
/// the step size it would run with and where that comes from. Runs no FMU code.
void print_system_info(const std::filesystem::path& file, std::ostream& out);

/// Options common to simulate and run.
std::vector<option_spec> common_options();

} // namespace flm::cosim_app
