#include "flm/bench/sweep_bench.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <thread>

namespace flm::bench {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> sweep_args(const sweep_setup& s, const std::string& vary, std::size_t jobs,
                                    const fs::path& out) {
    std::vector<std::string> a = {"sweep",  s.system.string(),    "--vary", vary,
                                  "--jobs", std::to_string(jobs), "--out",  out.string()};
    a.insert(a.end(), s.options.begin(), s.options.end());
    return a;
}

fs::path fresh(const fs::path& dir) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    return dir;
}

// Counts the lines of a growing file, reading only what was added since the last call.
class line_counter {
public:
    explicit line_counter(fs::path file) : file_(std::move(file)) {}
    std::size_t count() {
        if (!in_.is_open()) {
            in_.open(file_, std::ios::binary);
            if (!in_.is_open())
                return 0;
        }
        in_.clear();
        char buf[65536];
        while (in_.read(buf, sizeof buf) || in_.gcount() > 0) {
            for (std::streamsize i = 0; i < in_.gcount(); ++i)
                lines_ += buf[i] == '\n' ? 1 : 0;
            if (!in_)
                break;
        }
        return lines_;
    }

private:
    fs::path file_;
    std::ifstream in_;
    std::size_t lines_ = 0;
};

} // namespace

sweep_timing time_sweep(const sweep_setup& s, std::size_t runs, std::size_t jobs, const std::string& name) {
    sweep_timing t;
    t.runs = runs;
    t.jobs = jobs;
    const fs::path out = fresh(s.scratch / name);
    const std::string vary = runs == 1 ? "plant.L=0.5:0.5:1" : "plant.L=0.3:1.2:" + std::to_string(runs);
    t.child = run_timed(s.flm_cosim, sweep_args(s, vary, jobs, out), s.scratch / (name + ".log"));
    return t;
}

sweep_memory measure_sweep_memory(const sweep_setup& s, std::size_t points, std::size_t first,
                                  std::size_t second, std::size_t jobs) {
    sweep_memory m;
    m.first = first;
    m.second = second;
    const fs::path out = fresh(s.scratch / "sweep_memory");
    child_process c(s.flm_cosim, sweep_args(s, "plant.L=0.3:1.2:" + std::to_string(points), jobs, out),
                    s.scratch / "sweep_memory.log");
    line_counter rows(out / "sweep.partial.csv");
    bool have_first = false;
    while (c.running()) {
        const std::size_t done = rows.count(); // the header is one line
        if (!have_first && done >= first + 1) {
            m.first_kib = c.rss_kib();
            have_first = true;
        }
        if (have_first && done >= second + 1) {
            m.second_kib = c.rss_kib();
            m.reached = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    c.send(SIGTERM);
    m.child = c.wait();
    return m;
}

child_result one_run(const sweep_setup& s, const std::string& name) {
    // The peak is VmHWM polled while the child runs: wait4's ru_maxrss of a spawned child also counts
    // the bench's own peak memory (posix_spawn's child starts in the parent's address space), which
    // after the model-load and system-build measurements is far larger than a sweep run's.
    const fs::path out = fresh(s.scratch / name);
    child_process c(s.flm_cosim, sweep_args(s, "plant.L=0.5:0.5:1", 1, out), s.scratch / (name + ".log"));
    long long peak = 0;
    while (c.running()) {
        peak = std::max(peak, c.peak_rss_kib());
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    child_result r = c.wait();
    r.max_rss_kib = peak;
    return r;
}

} // namespace flm::bench
