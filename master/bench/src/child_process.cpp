#include "flm/bench/child_process.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <deque>
#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include "flm/master/errors.hpp"
#include "flm/master/interruption.hpp"

extern char** environ;

namespace flm::bench {

namespace {

double now_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

} // namespace

child_process::child_process(const std::filesystem::path& program, const std::vector<std::string>& args,
                             const std::filesystem::path& log) {
    std::vector<std::string> owned;
    owned.push_back(program.string());
    owned.insert(owned.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : owned)
        argv.push_back(a.data());
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    master::interruption::reset_signals(attr);
    began_ = now_seconds();
    const int rc = posix_spawn(&pid_, program.c_str(), &actions, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    if (rc != 0)
        throw master::error(master::errc::io_error,
                            program.string() + ": cannot start: " + std::strerror(rc));
    master::interruption::add_child(pid_);
}

child_process::~child_process() {
    if (pid_ > 0) {
        ::kill(pid_, SIGKILL);
        try {
            (void)wait();
        } catch (...) { // nothing can be reported from a destructor; the child is killed and reaped
        }
    }
}

namespace {
// A field of /proc/<pid>/status in KiB ("VmRSS:", "VmHWM:"), 0 when it cannot be read.
long long status_kib(pid_t pid, const std::string& field) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(field, 0) == 0)
            return std::stoll(line.substr(field.size()));
    return 0;
}
} // namespace

long long child_process::rss_kib() const {
    return pid_ > 0 ? status_kib(pid_, "VmRSS:") : 0;
}

long long child_process::peak_rss_kib() const {
    return pid_ > 0 ? status_kib(pid_, "VmHWM:") : 0;
}

bool child_process::running() const {
    if (pid_ <= 0)
        return false;
    siginfo_t info{};
    info.si_pid = 0;
    return ::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
           info.si_pid == 0;
}

void child_process::send(int signal) const {
    if (pid_ > 0)
        ::kill(pid_, signal);
}

child_result child_process::wait() {
    child_result r;
    int status = 0;
    rusage usage{};
    while (wait4(pid_, &status, 0, &usage) < 0)
        if (errno != EINTR) {
            master::interruption::forget_child(pid_);
            pid_ = -1;
            throw master::error(master::errc::io_error, std::string("wait4: ") + std::strerror(errno));
        }
    master::interruption::forget_child(pid_);
    pid_ = -1;
    r.seconds = now_seconds() - began_;
    auto secs = [](const timeval& tv) {
        return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
    };
    r.cpu_seconds = secs(usage.ru_utime) + secs(usage.ru_stime);
    r.max_rss_kib = usage.ru_maxrss; // KiB on Linux
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    return r;
}

child_result run_timed(const std::filesystem::path& program, const std::vector<std::string>& args,
                       const std::filesystem::path& log) {
    child_process c(program, args, log);
    return c.wait();
}

std::string tail_of(const std::filesystem::path& file, std::size_t max_lines) {
    std::ifstream in(file);
    std::deque<std::string> lines;
    std::string line;
    while (std::getline(in, line)) {
        lines.push_back(line);
        if (lines.size() > max_lines)
            lines.pop_front();
    }
    std::string out;
    for (const auto& l : lines)
        out += "  " + l + "\n";
    return out;
}

} // namespace flm::bench
