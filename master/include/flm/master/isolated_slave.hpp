#pragma once
// Isolation layer (--isolate): one FMU instance in a child process, behind the slave interface.
//
// In-process loading (make_fmu_slave) trusts the FMU's native code: a crash is the master's crash,
// a hang is the master's hang. An isolated_slave runs the same fmu_slave in a child (`flm-cosim slave`,
// started with posix_spawn: fork+exec, never a bare fork) and talks to it over the protocol of
// slave_protocol.hpp. Then:
//  * a crash of the child (EOF on the channel) becomes fmu_error(model_error, instance, call, t,
//    "child process died: SIGSEGV") after the child is reaped;
//  * with a call_timeout, a call without a reply in that time kills the child (SIGKILL), reaps it and becomes
//    fmu_error(timeout, instance, call, t, "no reply within the --timeout of S s; child killed");
//  * an fmu_error or error in the child is rethrown here with the same code and fields;
//  * the child's log and trace lines go to this process's sinks, as they happen.
// After a crash, timeout or malformed reply the instance is dead: every later call throws.
// The destructor frees the instance (fmi2Terminate/fmi2FreeInstance as fmu_slave does) with a bounded
// wait, then reaps the child; it never leaves a zombie or a running child behind.
//
// The parent reads only the model description (read_fmu_description): no FMU code runs here.

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flm/master/model_description.hpp"
#include "flm/master/slave.hpp"

namespace flm::master {

struct isolation_options {
    /// argv of the child; "--parent-pid <pid>" is appended. Empty: this executable's `slave`
    /// subcommand (/proc/self/exe slave).
    std::vector<std::string> command;
    /// Every call (instantiate included) must be answered within this time; nullopt: no limit.
    std::optional<std::chrono::duration<double>> call_timeout;
    /// Bound on the wait for fmi2FreeInstance in the destructor, before SIGKILL.
    std::chrono::duration<double> free_wait = std::chrono::seconds(5);
};

/// Extracts `fmu_file` to a temporary folder, parses its modelDescription.xml and removes the folder;
/// loads no code. Throws error(bad_archive | bad_model_description).
std::shared_ptr<const model_description> read_fmu_description(const std::filesystem::path& fmu_file);

/// Starts a child that loads `fmu_file` and instantiates it as `instance_name`. `md` is the parent's
/// reading of the same file; the child's GUID and variable count must match it. Throws what the child's
/// fmu::load / make_fmu_slave threw (same code), or fmu_error for a child that cannot start, dies or
/// times out.
std::unique_ptr<slave> make_isolated_slave(const std::filesystem::path& fmu_file,
                                           std::shared_ptr<const model_description> md,
                                           const std::string& instance_name,
                                           const slave_options& options = {},
                                           const isolation_options& isolation = {});

} // namespace flm::master
