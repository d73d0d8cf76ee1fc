#include "flm/master/interruption.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <pthread.h>
#include <set>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace flm::master::interruption {

namespace {

constexpr int handled[] = {SIGINT, SIGTERM, SIGHUP};

// Process-wide by nature: signals go to the process. Never destroyed, because the signal thread
// may still use it while static destructors run at exit.
struct process_state {
    std::mutex mutex;
    /// Each with the process that registered it: a child made by a bare fork() inherits this list
    /// but must not remove its parent's files.
    std::set<std::pair<std::filesystem::path, pid_t>> temporaries;
    std::set<std::pair<pid_t, pid_t>> children; ///< (child, the process that started it)
    std::atomic<int> graceful{0};
    std::atomic<int> requested{0};
    std::atomic<bool> installed{false};
    std::once_flag install_once;
    sigset_t mask_before{}; ///< the signal mask before install()
    sigset_t defaulted{};   ///< the signals install() took over (not ignored on entry)
    bool mask_known = false;
};

process_state& the() {
    static process_state* s = new process_state; // intentionally never deleted (see above)
    return *s;
}

void say(const std::string& line) noexcept {
    const char* p = line.data();
    std::size_t left = line.size();
    while (left > 0) {
        const ssize_t n = ::write(STDERR_FILENO, p, left);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return;
        p += n;
        left -= static_cast<std::size_t>(n);
    }
}

[[noreturn]] void exit_now(int sig) {
    auto& s = the();
    s.mutex.lock(); // held until _exit: nothing can register a new temporary meanwhile
    const pid_t self = ::getpid();
    for (const auto& [pid, parent] : s.children)
        if (parent == self)
            ::kill(pid, SIGKILL);
    for (const auto& [pid, parent] : s.children)
        while (parent == self && ::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
        }
    for (const auto& [p, owner] : s.temporaries)
        for (int attempt = 0; attempt < 5 && owner == self; ++attempt) {
            // The main thread may still be writing into a folder being removed: try again until it is gone.
            std::error_code ec;
            std::filesystem::remove_all(p, ec);
            if (!std::filesystem::exists(std::filesystem::symlink_status(p, ec)))
                break;
        }
    say("flm-cosim: " + signal_name(sig) + ": exiting at once; temporary files removed\n");
    ::_exit(128 + sig);
}

void watch(sigset_t set) {
    auto& s = the();
    for (;;) {
        int sig = 0;
        if (::sigwait(&set, &sig) != 0)
            continue;
        if (s.graceful.load() > 0 && s.requested.load() == 0) {
            s.requested.store(sig);
            say("flm-cosim: " + signal_name(sig) +
                ": stopping after the current step (send it again to stop at once)\n");
            continue;
        }
        exit_now(sig);
    }
}

} // namespace

void install() {
    auto& s = the();
    std::call_once(s.install_once, [&] {
        ::pthread_sigmask(SIG_SETMASK, nullptr, &s.mask_before);
        s.mask_known = true;
        sigset_t set;
        sigemptyset(&set);
        sigemptyset(&s.defaulted);
        for (int sig : handled) {
            struct sigaction old {};
            ::sigaction(sig, nullptr, &old);
            if (old.sa_handler == SIG_IGN) // ignored on entry (nohup, a background job): stays ignored
                continue;
            sigaddset(&set, sig);
            sigaddset(&s.defaulted, sig);
        }
        if (::pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0)
            return;
        try {
            std::thread(watch, set).detach();
        } catch (const std::system_error&) {
            ::pthread_sigmask(SIG_UNBLOCK, &set, nullptr); // no thread: the default actions stay
            return;
        }
        s.installed.store(true);
    });
}

bool installed() noexcept {
    return the().installed.load();
}

graceful_scope::graceful_scope() {
    the().graceful.fetch_add(1);
}

graceful_scope::~graceful_scope() {
    the().graceful.fetch_sub(1);
}

int requested() noexcept {
    return the().requested.load(std::memory_order_relaxed);
}

void request(int signal) noexcept {
    the().requested.store(signal);
}

void clear_request() noexcept {
    the().requested.store(0);
}

std::string signal_name(int signal) {
    const char* abbrev = ::sigabbrev_np(signal);
    return abbrev != nullptr ? "SIG" + std::string(abbrev) : "signal " + std::to_string(signal);
}

std::filesystem::path create_temporary(const std::function<std::filesystem::path()>& create) {
    auto& s = the();
    std::lock_guard lock(s.mutex);
    std::filesystem::path p = create();
    if (!p.empty())
        s.temporaries.insert({p, ::getpid()});
    return p;
}

void forget_temporary(const std::filesystem::path& path) noexcept {
    auto& s = the();
    try {
        std::lock_guard lock(s.mutex);
        s.temporaries.erase({path, ::getpid()});
    } catch (...) {
        // A mutex that cannot be locked: the entry stays, and an immediate exit removes nothing more.
    }
}

void add_child(pid_t pid) {
    auto& s = the();
    std::lock_guard lock(s.mutex);
    s.children.insert({pid, ::getpid()});
}

void forget_child(pid_t pid) noexcept {
    auto& s = the();
    try {
        std::lock_guard lock(s.mutex);
        s.children.erase({pid, ::getpid()});
    } catch (...) {
    }
}

int reset_signals(posix_spawnattr_t& attr) noexcept {
    auto& s = the();
    sigset_t mask;
    sigset_t defaults;
    sigemptyset(&defaults);
    if (s.mask_known) {
        mask = s.mask_before;
        defaults = s.defaulted;
    } else {
        ::pthread_sigmask(SIG_SETMASK, nullptr, &mask);
    }
    short flags = 0;
    if (int rc = posix_spawnattr_getflags(&attr, &flags); rc != 0)
        return rc;
    if (int rc = posix_spawnattr_setsigmask(&attr, &mask); rc != 0)
        return rc;
    if (int rc = posix_spawnattr_setsigdefault(&attr, &defaults); rc != 0)
        return rc;
    return posix_spawnattr_setflags(
        &attr, static_cast<short>(flags | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF));
}

} // namespace flm::master::interruption
