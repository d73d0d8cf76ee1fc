#pragma once
// Interruption: what SIGINT, SIGTERM and SIGHUP do to flm-cosim (Ctrl-C, `timeout`, a batch
// scheduler's time limit, a closed terminal).
//
// install() blocks the three signals in the calling thread (so in every thread started after it)
// and starts one thread that takes them with sigwait(). No code runs in a signal handler, so
// nothing here has to be async-signal-safe except what that thread does before _exit, which is
// ordinary code on its own thread.
//
//  * While a graceful_scope lives (run, simulate, sweep, paper), the first signal only records a
//    stop request: requested() returns the signal, and the run loops stop between two steps
//    (fixed_step_algorithm throws interrupted_error), write their partial results, free their
//    instances, remove their temporaries through the normal unwinding and exit with 128 + signal.
//  * Without a graceful_scope (info, check, merge, ...), or on a second signal, flm-cosim exits at
//    once: it kills every registered child process (SIGKILL, then reaps it), removes every
//    registered temporary (extracted FMUs, output temporaries), writes one line on stderr and calls
//    _exit(128 + signal).
//
// The registry of temporaries and children is process-wide by nature (a signal is sent to the
// process), guarded by a mutex. temp_dir, output_file and the isolation layer register themselves;
// code that creates other temporaries or starts other processes registers them too.
//
// Children started with posix_spawn inherit the blocked mask: give them reset_signals() so that
// they start with the dispositions and mask this process had before install().

#include <csignal>
#include <filesystem>
#include <functional>
#include <spawn.h>
#include <string>
#include <sys/types.h>

namespace flm::master::interruption {

/// Blocks SIGINT, SIGTERM and SIGHUP and starts the thread that receives them. Call once from main
/// before any other thread exists; later calls do nothing.
void install();

/// True once install() ran in this process.
bool installed() noexcept;

/// While one lives, the first signal is a stop request instead of an immediate exit. Nestable.
class graceful_scope {
public:
    graceful_scope();
    ~graceful_scope();
    graceful_scope(const graceful_scope&) = delete;
    graceful_scope& operator=(const graceful_scope&) = delete;
};

/// The signal of a pending stop request, or 0. One relaxed atomic load: cheap enough for every step.
int requested() noexcept;

/// Records a stop request for `signal` as the first signal would (no exit). For tests and for code
/// that stops a run for its own reasons.
void request(int signal) noexcept;

/// Forgets a pending stop request (tests).
void clear_request() noexcept;

/// "SIGTERM" (or "signal 42").
std::string signal_name(int signal);

/// Runs `create` (which makes the temporary and returns its path, or an empty path when it made
/// none) with the registry locked, then registers the path: so an immediate exit either sees the
/// temporary or finds that it was never made. A folder is removed recursively.
std::filesystem::path create_temporary(const std::function<std::filesystem::path()>& create);
/// Forgets a temporary (call before or after removing it yourself).
void forget_temporary(const std::filesystem::path& path) noexcept;

/// Registers a child process to be killed and reaped by an immediate exit.
void add_child(pid_t pid);
/// Forgets a child (after reaping it yourself).
void forget_child(pid_t pid) noexcept;

/// Sets `attr` so that a child starts with the signal mask and dispositions of SIGINT, SIGTERM and
/// SIGHUP that this process had before install(). Returns 0 or an errno value.
int reset_signals(posix_spawnattr_t& attr) noexcept;

} // namespace flm::master::interruption
