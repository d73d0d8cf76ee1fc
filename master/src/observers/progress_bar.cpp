#include <algorithm>
#include <cstdio>
#include <unistd.h>

#include "flm/master/observers.hpp"

namespace flm::master {

progress_bar::progress_bar() : enabled_(::isatty(STDERR_FILENO) == 1) {}

void progress_bar::started(const std::vector<std::string>&, double start_time, double stop_time) {
    start_ = start_time;
    stop_ = stop_time;
}

void progress_bar::sample(double t, const std::vector<value>&) {
    if (!enabled_ || !(stop_ > start_))
        return;
    const int percent = std::clamp(static_cast<int>(100.0 * (t - start_) / (stop_ - start_)), 0, 100);
    if (percent == last_percent_)
        return;
    last_percent_ = percent;
    char bar[41];
    const int filled = percent * 40 / 100;
    for (int i = 0; i < 40; ++i)
        bar[i] = i < filled ? '#' : '.';
    bar[40] = '\0';
    std::fprintf(stderr, "\r[%s] %3d%%", bar, percent);
    std::fflush(stderr);
}

void progress_bar::finished() {
    if (enabled_ && last_percent_ >= 0)
        std::fprintf(stderr, "\n");
}

void progress_bar::failed(const failure_info&) {
    finished();
}

} // namespace flm::master
