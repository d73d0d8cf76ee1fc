// gnuplot figures: script on a file, gnuplot started with posix_spawnp (no shell).
#include "flm/paper/figures.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <memory>
#include <spawn.h>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

#include "flm/master/interruption.hpp"
#include "flm/master/safe_output.hpp"
#include "flm/paper/csv.hpp"

extern char** environ;

namespace flm::paper {
namespace {

void require_text(const std::string& s, const char* what) {
    for (const char c : s) {
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
            throw std::invalid_argument(std::string("draw_figure: ") + what +
                                        " contains a control character");
        }
    }
}

// A gnuplot single-quoted string: only '' is special.
std::string quoted(const std::string& s) {
    std::string out = "'";
    for (const char c : s) {
        out += c;
        if (c == '\'') {
            out += '\'';
        }
    }
    return out + "'";
}

std::vector<std::string> header_of(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::string line;
    if (!in || !std::getline(in, line)) {
        throw std::runtime_error("draw_figure: cannot read the header line of " + file.string());
    }
    try {
        return split_csv_line(line);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("draw_figure: " + file.string() + ":1: " + e.what());
    }
}

int column_index(const std::vector<std::string>& header, const std::string& name,
                 const std::filesystem::path& file) {
    for (std::size_t i = 0; i < header.size(); ++i) {
        if (header[i] == name) {
            return static_cast<int>(i) + 1;
        }
    }
    throw std::invalid_argument("draw_figure: column '" + name + "' not found in the header of " +
                                file.string());
}

std::string read_all(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::ostringstream buf;
    buf << in.rdbuf();
    std::string s = buf.str();
    constexpr std::size_t max_chars = 4000;
    if (s.size() > max_chars) {
        s = "..." + s.substr(s.size() - max_chars);
    }
    return s;
}

// Starts `exe script...` with stdin from /dev/null and stdout+stderr into log_fd, with the signal mask and
// dispositions flm-cosim had before its interruption thread (so that a Ctrl-C reaches gnuplot too).
pid_t start_gnuplot(const std::string& exe, const std::vector<std::filesystem::path>& scripts, int log_fd) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, log_fd, 1);
    posix_spawn_file_actions_adddup2(&actions, log_fd, 2);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    master::interruption::reset_signals(attr);
    std::vector<std::string> args{exe};
    for (const auto& s : scripts) {
        args.push_back(s.string());
    }
    std::vector<char*> argv;
    for (auto& a : args) {
        argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, exe.c_str(), &actions, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) {
        throw std::runtime_error("draw_figure: cannot run '" + exe + "' (" + std::strerror(rc) +
                                 "); is gnuplot installed (Debian: gnuplot-nox)?");
    }
    master::interruption::add_child(pid);
    return pid;
}

int wait_for(pid_t pid) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            master::interruption::forget_child(pid);
            throw std::runtime_error(std::string("draw_figure: waitpid failed: ") + std::strerror(errno));
        }
    }
    master::interruption::forget_child(pid);
    return status;
}

// A log file for one gnuplot process, removed with it (also by an immediate exit on a signal).
class gnuplot_log {
public:
    gnuplot_log() {
        path_ = master::interruption::create_temporary([&]() -> std::filesystem::path {
            std::string name = (std::filesystem::temp_directory_path() / "flm-gnuplot-XXXXXX").string();
            fd_ = mkostemp(name.data(), O_CLOEXEC);
            return fd_ < 0 ? std::filesystem::path() : std::filesystem::path(name);
        });
        if (fd_ < 0) {
            throw std::runtime_error(std::string("draw_figure: cannot create a log file: ") +
                                     std::strerror(errno));
        }
    }
    ~gnuplot_log() {
        close(fd_);
        std::error_code ec;
        std::filesystem::remove(path_, ec);
        master::interruption::forget_temporary(path_);
    }
    gnuplot_log(const gnuplot_log&) = delete;
    gnuplot_log& operator=(const gnuplot_log&) = delete;
    int fd() const { return fd_; }
    std::string text() const { return read_all(path_); }

private:
    int fd_ = -1;
    std::filesystem::path path_;
};

} // namespace

std::string gnuplot_script(const figure_spec& spec, const std::filesystem::path& png,
                           const std::vector<std::pair<int, int>>& columns) {
    require_text(spec.title, "title");
    require_text(spec.x_label, "x label");
    require_text(spec.y_label, "y label");
    require_text(png.string(), "PNG path");
    if (spec.series.empty() || columns.size() != spec.series.size()) {
        throw std::invalid_argument("draw_figure: a figure needs at least one series (with its columns)");
    }
    if (spec.width_px <= 0 || spec.height_px <= 0) {
        throw std::invalid_argument("draw_figure: width and height must be positive");
    }
    const std::string size = std::to_string(spec.width_px) + "," + std::to_string(spec.height_px);
    std::string s = "# Generated by flm::paper::draw_figure.\n";
    s += "if (strstrt(GPVAL_TERMINALS, ' pngcairo ') > 0) {\n    set terminal pngcairo noenhanced size " +
         size +
         "\n} else {\n    if (strstrt(GPVAL_TERMINALS, ' png ') > 0) {\n        set terminal png noenhanced "
         "size " +
         size + "\n    } else {\n        print 'gnuplot has neither the pngcairo nor the png terminal'\n" +
         "        exit status 3\n    }\n}\n";
    s += "set output " + quoted(png.string()) + "\n";
    s += "set datafile separator comma\n";
    s += "set title " + quoted(spec.title) + "\n";
    s += "set xlabel " + quoted(spec.x_label) + "\n";
    s += "set ylabel " + quoted(spec.y_label) + "\n";
    s += "set grid\nset key outside bottom center horizontal\n";
    s += "plot";
    for (std::size_t i = 0; i < spec.series.size(); ++i) {
        const auto& se = spec.series[i];
        require_text(se.file.string(), "data file path");
        require_text(se.legend, "legend");
        s += (i == 0 ? " " : ", \\\n     ");
        s += quoted(se.file.string()) + " skip 1 using " + std::to_string(columns[i].first) + ":" +
             std::to_string(columns[i].second) + " with lines linewidth 2 title " + quoted(se.legend);
    }
    s += "\nunset output\n";
    return s;
}

void draw_figures(const std::vector<figure_job>& figures, const gnuplot_options& options,
                  std::size_t processes) {
    std::vector<std::filesystem::path> scripts;
    for (const auto& f : figures) {
        std::vector<std::pair<int, int>> columns;
        for (const auto& se : f.spec.series) {
            const auto header = header_of(se.file);
            columns.emplace_back(column_index(header, f.spec.x_column, se.file),
                                 column_index(header, se.column, se.file));
        }
        auto script_path = f.png;
        script_path.replace_extension(".gp");
        master::write_output(script_path, gnuplot_script(f.spec, f.png, columns));
        std::error_code ec;
        std::filesystem::remove(f.png, ec); // a stale PNG must not hide a failure
        scripts.push_back(script_path);
    }
    if (figures.empty()) {
        return;
    }
    // Consecutive shares, one gnuplot process each, all running at once.
    const std::size_t n = std::max<std::size_t>(1, std::min(processes, figures.size()));
    std::vector<std::unique_ptr<gnuplot_log>> logs;
    std::vector<pid_t> pids;
    std::vector<std::string> failures;
    for (std::size_t k = 0; k < n; ++k) {
        const std::vector<std::filesystem::path> share(
            scripts.begin() + static_cast<std::ptrdiff_t>(k * scripts.size() / n),
            scripts.begin() + static_cast<std::ptrdiff_t>((k + 1) * scripts.size() / n));
        logs.push_back(std::make_unique<gnuplot_log>());
        try {
            pids.push_back(start_gnuplot(options.executable, share, logs.back()->fd()));
        } catch (const std::exception& e) {
            failures.push_back(e.what());
            break;
        }
    }
    for (std::size_t k = 0; k < pids.size(); ++k) {
        const int status = wait_for(pids[k]);
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
            const std::string how = WIFEXITED(status)
                                        ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                        : "was killed by signal " + std::to_string(WTERMSIG(status));
            const std::string log = logs[k]->text();
            failures.push_back("draw_figure: '" + options.executable + "' " + how + " on " +
                               scripts[k * scripts.size() / n].string() +
                               (log.empty() ? std::string() : ":\n" + log));
        }
    }
    if (!failures.empty()) {
        throw std::runtime_error(failures.front());
    }
    for (const auto& f : figures) {
        std::error_code ec;
        if (!std::filesystem::exists(f.png, ec) || std::filesystem::file_size(f.png, ec) == 0) {
            throw std::runtime_error("draw_figure: gnuplot finished but wrote no PNG at " + f.png.string());
        }
    }
}

void draw_figure(const figure_spec& spec, const std::filesystem::path& png, const gnuplot_options& options) {
    draw_figures({{spec, png}}, options, 1);
}

} // namespace flm::paper
