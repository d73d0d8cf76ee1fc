#pragma once
// The benchmarks' child processes (`flm-cosim paper`, `flm-cosim sweep`, ...): started with stdin from
// /dev/null and stdout and stderr appended to a log file, with the signal mask flm-cosim had before its
// interruption thread, and registered with the interruption facility (a Ctrl-C on the bench ends them).

#include <filesystem>
#include <string>
#include <sys/types.h>
#include <vector>

namespace flm::bench {

struct child_result {
    int exit_code = -1;        ///< -1: did not exit normally (signal) or could not be started
    int signal = 0;            ///< the signal that ended it, when exit_code is -1
    double seconds = 0.0;      ///< wall time
    double cpu_seconds = 0.0;  ///< user + system CPU time of the child (all its threads)
    long long max_rss_kib = 0; ///< ru_maxrss: includes the spawning process's peak (see peak_rss_kib)
};

/// A running child.
class child_process {
public:
    /// Starts `program args...`. Throws master::error(io_error) when it cannot be started.
    child_process(const std::filesystem::path& program, const std::vector<std::string>& args,
                  const std::filesystem::path& log);
    ~child_process(); ///< kills and reaps a child that was not waited for
    child_process(const child_process&) = delete;
    child_process& operator=(const child_process&) = delete;

    [[nodiscard]] pid_t pid() const noexcept { return pid_; }
    /// Its resident set size now (VmRSS of /proc/<pid>/status), KiB; 0 once it has ended.
    [[nodiscard]] long long rss_kib() const;
    /// Its peak resident set size since its exec (VmHWM), KiB; 0 once it has ended. Unlike the
    /// ru_maxrss of wait4, it does not count the memory of the process that spawned it.
    [[nodiscard]] long long peak_rss_kib() const;
    /// True while it runs (not yet reaped and not a zombie).
    [[nodiscard]] bool running() const;
    void send(int signal) const;
    /// Waits for it to end.
    child_result wait();

private:
    pid_t pid_ = -1;
    double began_ = 0.0;
};

/// Runs `program args...` to its end and measures it.
child_result run_timed(const std::filesystem::path& program, const std::vector<std::string>& args,
                       const std::filesystem::path& log);

/// The last `max_lines` lines of a text file (for error messages).
std::string tail_of(const std::filesystem::path& file, std::size_t max_lines);

} // namespace flm::bench
