#pragma once
// Pieces shared by `simulate` and `run`.

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "flm/master/fixed_step_algorithm.hpp"
#include "flm/master/slave.hpp"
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

/// Columns: every output of every instance, or `--output-variables a,b` (names as in the
/// headers). `single`: headers are `<variable>`, else `<instance>.<variable>`.
std::vector<master::recorded_variable> choose_recorded(const master::system_structure& sys,
                                                       const parsed_args& args, bool single);

/// Applies every `--set name=value`: `instance.variable=value`, or `variable=value` when
/// `single_instance` is non-empty.
void apply_sets(master::system_structure& sys, const parsed_args& args, const std::string& single_instance);

/// Runs with a CSV writer at `output` and a progress bar; reports a partial result on stderr.
void run_to_csv(master::fixed_step_algorithm& algo, const std::filesystem::path& output);

/// `<stem of input>_out.csv` in the current folder.
std::filesystem::path default_output(const std::filesystem::path& input);

/// Options common to simulate and run.
std::vector<option_spec> common_options();

} // namespace flm::cosim_app
