#include "flm/master/isolated_slave.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <functional>
#include <iostream>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/interruption.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/slave_protocol.hpp"

extern char** environ;

namespace flm::master {

std::shared_ptr<const model_description> read_fmu_description(const std::filesystem::path& fmu_file) {
    const extracted_archive archive(fmu_file, "modelDescription.xml");
    return std::make_shared<const model_description>(parse_model_description(
        archive.root() / "modelDescription.xml", fmu_file.string() + "/modelDescription.xml"));
}

namespace {

using namespace protocol;
using clock = std::chrono::steady_clock;

std::string this_executable() {
    std::error_code ec;
    auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("/proc/self/exe") : p.string();
}

std::string describe_status(int status) {
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        const char* abbrev = sigabbrev_np(sig);
        return "child process died: " +
               (abbrev != nullptr ? "SIG" + std::string(abbrev) : "signal " + std::to_string(sig)) + " (" +
               strsignal(sig) + ")";
    }
    if (WIFEXITED(status))
        return "child process exited with status " + std::to_string(WEXITSTATUS(status));
    return "child process ended (wait status " + std::to_string(status) + ")";
}

class isolated_slave final : public slave {
public:
    isolated_slave(const std::filesystem::path& fmu_file, std::shared_ptr<const model_description> md,
                   std::string instance_name, const slave_options& options, isolation_options isolation)
        : md_(std::move(md)), name_(std::move(instance_name)), iso_(std::move(isolation)),
          log_sink_(options.log_sink), trace_sink_(options.trace_sink) {
        if (!log_sink_)
            log_sink_ = [](log_level, const std::string& line) {
                std::cerr << line << '\n';
            };
        if (!trace_sink_)
            trace_sink_ = [](const std::string& line) {
                std::cout << line << '\n' << std::flush;
            };
        if (iso_.command.empty())
            iso_.command = {this_executable(), "slave"};
        start_child();
        try {
            instantiate_request q;
            q.fmu_file = std::filesystem::absolute(fmu_file).string();
            q.instance = name_;
            q.level = options.level;
            q.trace_fmi = options.trace_fmi;
            const reply r = call(q, 0.0);
            if (r.guid != md_->guid || r.variables != md_->variables.size())
                throw fmu_error(errc::model_error, name_, "fmi2Instantiate", 0.0,
                                "the child process read another model description from " + fmu_file.string() +
                                    " (guid " + r.guid + ", " + std::to_string(r.variables) +
                                    " variables; expected " + md_->guid + ", " +
                                    std::to_string(md_->variables.size()) + ")");
        } catch (...) {
            shut_down();
            throw;
        }
    }

    ~isolated_slave() override { shut_down(); }

    isolated_slave(const isolated_slave&) = delete;
    isolated_slave& operator=(const isolated_slave&) = delete;

    const std::string& name() const override { return name_; }
    const model_description& description() const override { return *md_; }

    void setup_experiment(double start, std::optional<double> stop,
                          std::optional<double> tolerance) override {
        time_ = start;
        call(setup_request{start, stop, tolerance}, start);
    }
    void enter_initialization_mode() override { call(enter_init_request{}, time_); }
    void exit_initialization_mode() override { call(exit_init_request{}, time_); }
    step_result do_step(double t, double h) override {
        const reply r = call(do_step_request{t, h}, t);
        if (r.terminated)
            return step_result::terminated;
        time_ = t + h;
        return step_result::done;
    }
    void terminate() override { call(terminate_request{}, time_); }

    void get(std::span<const std::size_t> indices, std::span<value> out) override {
        FLM_INPUT_CHECK(indices.size() == out.size());
        reply r = call(get_request{{indices.begin(), indices.end()}}, time_);
        if (r.values.size() != out.size()) {
            const std::string fn = call_name(get_request{{indices.begin(), indices.end()}}, *md_);
            kill_child();
            throw fmu_error(errc::model_error, name_, fn, time_,
                            "the child process answered " + std::to_string(r.values.size()) + " values for " +
                                std::to_string(out.size()) + " variables; child killed");
        }
        for (std::size_t k = 0; k < out.size(); ++k)
            out[k] = std::move(r.values[k]);
    }

    void set(std::span<const std::size_t> indices, std::span<const value> values) override {
        FLM_INPUT_CHECK(indices.size() == values.size());
        call(set_request{{indices.begin(), indices.end()}, {values.begin(), values.end()}}, time_);
    }

private:
    void start_child() {
        int sv[2];
        if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
            throw cannot_start(std::string("socketpair: ") + std::strerror(errno));
        fd_ = sv[0];
        // Above the descriptors the child's file actions write (1, 3), so that dup2 never meets an
        // equal source and target (which would keep FD_CLOEXEC set).
        const int child_end = ::fcntl(sv[1], F_DUPFD_CLOEXEC, 10);
        const int dup_errno = errno;
        ::close(sv[1]);
        if (child_end < 0)
            throw cannot_start(std::string("fcntl: ") + std::strerror(dup_errno));

        std::vector<std::string> args = iso_.command;
        args.push_back("--parent-pid");
        args.push_back(std::to_string(::getpid()));
        std::vector<char*> argv;
        argv.reserve(args.size() + 1);
        for (auto& a : args)
            argv.push_back(a.data());
        argv.push_back(nullptr);

        // The child's TMPDIR is a folder of ours: whatever it extracts (or its FMU leaves there) is
        // removed with the folder after the child is reaped, also if it is killed, and by an
        // immediate exit on a signal (the folder is registered with the interruption facility).
        try {
            child_tmp_.emplace("flm-cosim-child-");
        } catch (const error& e) {
            ::close(child_end);
            throw cannot_start(e.what());
        }
        std::vector<std::string> env_text;
        for (char** e = environ; *e != nullptr; ++e)
            if (std::strncmp(*e, "TMPDIR=", 7) != 0)
                env_text.emplace_back(*e);
        env_text.push_back("TMPDIR=" + child_tmp_->path().string());
        std::vector<char*> envp;
        envp.reserve(env_text.size() + 1);
        for (auto& e : env_text)
            envp.push_back(e.data());
        envp.push_back(nullptr);

        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, child_end, slave_channel_fd);
        posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO); // FMU stdout -> stderr
        posix_spawn_file_actions_addclosefrom_np(&actions, slave_channel_fd + 1);
        posix_spawnattr_t attr;
        posix_spawnattr_init(&attr);
        int rc = interruption::reset_signals(attr); // not the master's blocked mask
        pid_t pid = -1;
        if (rc == 0)
            rc = ::posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), envp.data());
        posix_spawnattr_destroy(&attr);
        posix_spawn_file_actions_destroy(&actions);
        ::close(child_end);
        if (rc != 0)
            throw cannot_start(args.front() + ": " + std::strerror(rc));
        pid_ = pid;
        try {
            interruption::add_child(pid_);
        } catch (...) {
            kill_child();
            throw;
        }
    }

    fmu_error cannot_start(const std::string& why) {
        if (fd_ >= 0) {
            ::close(fd_);
            fd_ = -1;
        }
        return fmu_error(errc::model_error, name_, "fmi2Instantiate", 0.0,
                         "cannot start the isolation child process: " + why);
    }

    // One request, its log/trace lines, its reply. Rethrows the child's failure.
    reply call(const request& q, double t) { return call(q, t, iso_.call_timeout); }

    reply call(const request& q, double t, std::optional<std::chrono::duration<double>> bound) {
        const std::string fn = call_name(q, *md_);
        std::optional<clock::time_point> deadline;
        if (bound)
            deadline = clock::now() + std::chrono::duration_cast<clock::duration>(*bound);
        if (gone_)
            throw fmu_error(errc::model_error, name_, fn, t,
                            "the instance's child process is gone (" + why_gone_ + ")");
        if (!send_frame(fd_, encode(q)))
            died(fn, t);
        bytes in;
        for (;;) {
            read_status st = read_status::closed;
            child_message m;
            try {
                st = receive_frame(fd_, in, deadline);
                if (st == read_status::ok)
                    m = decode_child_message(in, q);
            } catch (const protocol_error& e) {
                kill_child();
                throw fmu_error(errc::model_error, name_, fn, t,
                                std::string("malformed message from the child process: ") + e.what() +
                                    "; child killed");
            }
            if (st == read_status::timed_out) {
                kill_child();
                throw fmu_error(errc::timeout, name_, fn, t,
                                "no reply within the --timeout of " +
                                    format_real(bound ? bound->count() : 0.0) + " s; child killed");
            }
            if (st == read_status::closed)
                died(fn, t);
            if (auto* log = std::get_if<log_message>(&m)) {
                log_sink_(log->level, log->line);
            } else if (auto* tr = std::get_if<trace_message>(&m)) {
                trace_sink_(tr->line);
            } else {
                auto& r = std::get<reply>(m);
                if (r.failed) {
                    const failure& f = *r.failed;
                    if (f.from_fmu)
                        throw fmu_error(f.code, f.instance, f.function, f.time, f.message);
                    throw error(f.code, f.message);
                }
                return std::move(r);
            }
        }
    }

    [[noreturn]] void died(const std::string& fn, double t) {
        reap(std::chrono::seconds(2));
        throw fmu_error(errc::model_error, name_, fn, t, why_gone_);
    }

    void kill_child() {
        if (pid_ > 0)
            ::kill(pid_, SIGKILL);
        if (why_gone_.empty())
            why_gone_ = "killed by the master after a timeout or a malformed message";
        reap(std::chrono::seconds(0));
    }

    // Waits up to `grace` for the child to end by itself, then kills it; always reaps it.
    void reap(std::chrono::duration<double> grace) noexcept {
        gone_ = true;
        if (fd_ >= 0) {
            ::close(fd_);
            fd_ = -1;
        }
        if (pid_ <= 0)
            return;
        const auto until = clock::now() + std::chrono::duration_cast<clock::duration>(grace);
        int status = 0;
        for (;;) {
            const pid_t w = ::waitpid(pid_, &status, WNOHANG);
            if (w == pid_)
                break;
            if (w < 0 && errno != EINTR) {
                why_gone_ = std::string("waitpid: ") + std::strerror(errno);
                interruption::forget_child(pid_);
                pid_ = -1;
                return;
            }
            if (clock::now() >= until) {
                if (why_gone_.empty())
                    why_gone_ = "child process closed its channel but did not exit; killed";
                ::kill(pid_, SIGKILL);
                while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
                }
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        if (why_gone_.empty())
            why_gone_ = describe_status(status);
        interruption::forget_child(pid_);
        pid_ = -1;
    }

    void shut_down() noexcept {
        if (!gone_ && fd_ >= 0) {
            try {
                call(free_request{}, time_, iso_.free_wait);
            } catch (...) {
                // Reported nowhere: the run's own error (if any) is the one that matters.
            }
        }
        reap(std::chrono::seconds(2));
    }

    std::shared_ptr<const model_description> md_;
    std::string name_;
    isolation_options iso_;
    std::function<void(log_level, const std::string&)> log_sink_;
    std::function<void(const std::string&)> trace_sink_;
    std::optional<temp_dir> child_tmp_; ///< the child's TMPDIR; removed after the child is reaped
    int fd_ = -1;
    pid_t pid_ = -1;
    bool gone_ = false;
    std::string why_gone_;
    double time_ = 0.0;
};

} // namespace

std::unique_ptr<slave> make_isolated_slave(const std::filesystem::path& fmu_file,
                                           std::shared_ptr<const model_description> md,
                                           const std::string& instance_name, const slave_options& options,
                                           const isolation_options& isolation) {
    FLM_INPUT_CHECK(md != nullptr);
    return std::make_unique<isolated_slave>(fmu_file, std::move(md), instance_name, options, isolation);
}

} // namespace flm::master
