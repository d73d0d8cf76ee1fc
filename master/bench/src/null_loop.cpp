#include "flm/bench/null_loop.hpp"

#include <chrono>
#include <ctime>
#include <string>
#include <vector>

#include "flm/bench/machine.hpp"
#include "flm/master/errors.hpp"
#include "flm/master/fixed_step_algorithm.hpp"
#include "flm/master/observers.hpp"
#include "flm/master/system.hpp"

namespace flm::bench {

namespace {

constexpr int channels = 4; // u1..u4 and y1..y4

// "u3": built by appending (GCC 12 warns falsely on "literal" + std::string&& at -O3).
std::string channel(const char* prefix, int i) {
    std::string s(prefix);
    s += static_cast<char>('0' + i);
    return s;
}

/// Counts samples without keeping them, beside the sink under test.
class sample_counter final : public master::observer {
public:
    void started(const std::vector<std::string>&, double, double) override {}
    void sample(double, const std::vector<master::value>&) override { ++count; }
    void finished() override {}
    void failed(const master::failure_info&) override {}
    long long count = 0;
};

} // namespace

null_loop::null_loop(const std::filesystem::path& null_fmu) : fmu_(master::fmu::load(null_fmu)) {
    const auto& md = fmu_->description();
    for (int i = 1; i <= channels; ++i)
        for (const char* prefix : {"u", "y"})
            if (md.index_of(channel(prefix, i)) == 0)
                throw master::error(master::errc::bad_model_description,
                                    null_fmu.string() + ": not the null FMU (no variable " +
                                        channel(prefix, i) + ")");
}

loop_result null_loop::run(const loop_options& options) const {
    FLM_INPUT_CHECK(options.steps > 0 && options.record_every > 0);
    auto md = std::shared_ptr<const master::model_description>(fmu_, &fmu_->description());
    master::system_structure sys;
    sys.add_instance("a", md);
    sys.add_instance("b", md);
    std::vector<master::recorded_variable> recorded;
    for (int i = 1; i <= channels; ++i) {
        const std::string u = channel("u", i);
        const std::string y = channel("y", i);
        sys.connect({"a", y}, {"b", u});
        sys.connect({"b", y}, {"a", u});
    }
    for (const char* inst : {"a", "b"})
        for (int i = 1; i <= channels; ++i) {
            const master::variable_id id{inst, channel("y", i)};
            recorded.push_back({sys.resolve(id), id.str()});
        }
    const auto a = master::make_fmu_slave(fmu_, "a");
    const auto b = master::make_fmu_slave(fmu_, "b");

    master::experiment ex;
    ex.start_time = 0.0;
    ex.step_size = options.step_size;
    ex.stop_time = static_cast<double>(options.steps) * options.step_size;
    ex.output_interval = static_cast<double>(options.record_every) * options.step_size;
    master::fixed_step_algorithm algo(sys, {a.get(), b.get()}, ex);
    algo.set_recorded(recorded);

    sample_counter counter;
    master::memory_recorder memory;
    std::unique_ptr<master::csv_writer> csv;
    if (options.kind == sink::memory)
        algo.add_observer(&memory);
    if (options.kind == sink::csv) {
        FLM_INPUT_CHECK(!options.csv_file.empty());
        csv = std::make_unique<master::csv_writer>(options.csv_file);
        algo.add_observer(csv.get());
    }
    if (options.kind != sink::none)
        algo.add_observer(&counter);

    const double cpu0 = thread_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    algo.run();
    const auto t1 = std::chrono::steady_clock::now();
    const double cpu1 = thread_cpu_seconds();

    loop_result r;
    r.steps = algo.plan().full_steps + (algo.plan().last_step > 0 ? 1 : 0);
    r.samples = counter.count;
    r.seconds = std::chrono::duration<double>(t1 - t0).count();
    r.cpu_seconds = cpu1 - cpu0;
    return r;
}

} // namespace flm::bench
