#include "flm/bench/long_run.hpp"

#include "flm/bench/machine.hpp"

namespace flm::bench {

memory_result measure_peak(const null_loop& loop, const loop_options& options) {
    memory_result m;
    m.peak_was_reset = reset_peak_rss();
    const loop_result r = loop.run(options);
    m.peak_kib = peak_rss_kib();
    m.steps = r.steps;
    m.samples = r.samples;
    m.seconds = r.seconds;
    return m;
}

memory_result measure_long_run(const null_loop& loop, long long steps, long long record_every,
                               const std::filesystem::path& csv_file) {
    loop_options o;
    o.steps = steps;
    o.record_every = record_every;
    o.kind = sink::csv;
    o.csv_file = csv_file;
    std::error_code ec;
    std::filesystem::remove(csv_file, ec);
    const memory_result m = measure_peak(loop, o);
    std::filesystem::remove(csv_file, ec);
    return m;
}

} // namespace flm::bench
