#pragma once
// Helpers of the isolation tests: the processes whose parent is this one (running or zombie), and
// ASAN_OPTIONS that let a deliberate SIGSEGV reach the default action in sanitizer builds.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace flm::master::test {

/// Pids whose parent is `parent`, from /proc/<pid>/stat (zombies included: state Z).
inline std::vector<pid_t> children_of(pid_t parent) {
    std::vector<pid_t> out;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
        const std::string name = e.path().filename().string();
        if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos)
            continue;
        std::ifstream in(e.path() / "stat");
        std::string stat;
        std::getline(in, stat);
        // pid (comm) state ppid ...; comm may hold spaces and parentheses, so parse after the last ')'.
        const auto close = stat.rfind(')');
        if (close == std::string::npos)
            continue;
        std::istringstream rest(stat.substr(close + 1));
        char state = 0;
        long ppid = 0;
        rest >> state >> ppid;
        if (ppid == parent)
            out.push_back(static_cast<pid_t>(std::stol(name)));
    }
    return out;
}

/// Sanitizer runtimes catch SIGSEGV themselves (and then abort); a test that wants the signal's own
/// death tells them not to. A no-op outside sanitizer builds.
inline void let_sigsegv_through() {
    const char* old = std::getenv("ASAN_OPTIONS");
    std::string v = old != nullptr ? old : "";
    if (v.find("handle_segv=0") == std::string::npos)
        v += std::string(v.empty() ? "" : ":") + "handle_segv=0";
    ::setenv("ASAN_OPTIONS", v.c_str(), 1);
}

} // namespace flm::master::test
