#pragma once
// Wall time of one `flm-cosim paper` invocation, run as a child process (its output to a log file).

#include <filesystem>
#include <string>
#include <vector>

namespace flm::bench {

struct child_result {
    int exit_code = -1;       ///< -1: did not exit normally (signal) or could not be started
    double seconds = 0.0;     ///< wall time
    double cpu_seconds = 0.0; ///< user + system CPU time of the child (all its threads)
};

/// Runs `program args...` with stdin from /dev/null and stdout and stderr appended to `log`, waits,
/// and measures its wall time. Throws master::error(io_error) when it cannot be started.
child_result run_timed(const std::filesystem::path& program, const std::vector<std::string>& args,
                       const std::filesystem::path& log);

/// The last `max_lines` lines of a text file (for error messages).
std::string tail_of(const std::filesystem::path& file, std::size_t max_lines);

} // namespace flm::bench
