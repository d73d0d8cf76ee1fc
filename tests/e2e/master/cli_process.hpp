#pragma once
// flm-cosim as a child process of a test: started with posix_spawn in a given folder with extra
// environment variables, stdout and stderr captured in files of a separate log folder (so that the
// working folder holds only what flm-cosim wrote), signalled, and waited for with a time limit.

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <spawn.h>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace flm::master::test {

struct process_result {
    int code = -1;   ///< exit status, or -1 when ended by a signal
    int signal = 0;  ///< the signal that ended it
    std::string out; ///< stdout
    std::string err; ///< stderr
    std::chrono::duration<double> took{};
};

class cli_process {
public:
    /// Starts `argv` (argv[0] is the program) in `cwd`, with `env` added to (or replacing in) this
    /// process's environment; stdout and stderr go to `log_dir`/stdout.txt and stderr.txt.
    cli_process(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
                const std::filesystem::path& log_dir, const std::map<std::string, std::string>& env = {})
        : log_dir_(log_dir), began_(std::chrono::steady_clock::now()) {
        std::vector<std::string> args = argv;
        std::vector<char*> cargv;
        for (auto& a : args)
            cargv.push_back(a.data());
        cargv.push_back(nullptr);
        std::vector<std::string> envs;
        for (char** e = environ; *e != nullptr; ++e) {
            const std::string entry = *e;
            if (env.count(entry.substr(0, entry.find('='))) == 0)
                envs.push_back(entry);
        }
        for (const auto& [k, v] : env)
            envs.push_back(k + "=" + v);
        std::vector<char*> cenv;
        for (auto& e : envs)
            cenv.push_back(e.data());
        cenv.push_back(nullptr);
        const std::string out = (log_dir / "stdout.txt").string(), err = (log_dir / "stderr.txt").string();
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
        const int rc = ::posix_spawn(&pid_, cargv[0], &actions, nullptr, cargv.data(), cenv.data());
        posix_spawn_file_actions_destroy(&actions);
        if (rc != 0)
            throw std::runtime_error("cannot start " + argv.front());
    }
    ~cli_process() {
        if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
    }
    cli_process(const cli_process&) = delete;
    cli_process& operator=(const cli_process&) = delete;

    pid_t pid() const noexcept { return pid_; }
    void send(int sig) const { ::kill(pid_, sig); }

    /// Waits up to `limit`; then kills it (the result says signal SIGKILL).
    process_result wait(std::chrono::duration<double> limit = std::chrono::seconds(120)) {
        const auto until = began_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(limit);
        int status = 0;
        for (;;) {
            const pid_t w = ::waitpid(pid_, &status, WNOHANG);
            if (w == pid_)
                break;
            if (std::chrono::steady_clock::now() > until) {
                ::kill(pid_, SIGKILL);
                ::waitpid(pid_, &status, 0);
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        pid_ = -1;
        process_result r;
        r.took = std::chrono::steady_clock::now() - began_;
        if (WIFEXITED(status))
            r.code = WEXITSTATUS(status);
        if (WIFSIGNALED(status))
            r.signal = WTERMSIG(status);
        r.out = slurp(log_dir_ / "stdout.txt");
        r.err = slurp(log_dir_ / "stderr.txt");
        return r;
    }

private:
    static std::string slurp(const std::filesystem::path& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    }
    std::filesystem::path log_dir_;
    std::chrono::steady_clock::time_point began_;
    pid_t pid_ = -1;
};

/// Runs and waits.
inline process_result run_process(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
                                  const std::filesystem::path& log_dir,
                                  const std::map<std::string, std::string>& env = {}) {
    cli_process p(argv, cwd, log_dir, env);
    return p.wait();
}

} // namespace flm::master::test
