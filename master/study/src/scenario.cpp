// One run: instances, fixed_step_algorithm, the metrics' samples into a sample_store, read-back, metrics.
#include "flm/study/scenario.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "flm/master/errors.hpp"
#include "flm/master/interruption.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/observers.hpp"
#include "flm/study/sample_store.hpp"

namespace flm::study {

using namespace flm::master;

const char* to_string(run_status s) noexcept {
    switch (s) {
    case run_status::ok:
        return "ok";
    case run_status::diverged:
        return "diverged";
    case run_status::failed:
        return "failed";
    case run_status::interrupted:
        return "interrupted";
    }
    return "failed";
}

namespace {

// Thrown by the observer to end a run early; fixed_step_algorithm passes it on unchanged.
struct divergence : std::runtime_error {
    using std::runtime_error::runtime_error;
};

double as_number(const value& v) {
    if (const auto* d = std::get_if<double>(&v))
        return *d;
    if (const auto* i = std::get_if<int>(&v))
        return *i;
    if (const auto* b = std::get_if<bool>(&v))
        return *b ? 1.0 : 0.0;
    return std::nan("");
}

// Feeds the four signals of every recorded sample into the store, checking them on the way.
class metrics_feed final : public observer {
public:
    metrics_feed(sample_store& store, const scenario& s) : store_(store), s_(s) {}
    void started(const std::vector<std::string>&, double, double) override {}
    void finished() override {}
    void failed(const failure_info&) override {}

    void sample(double t, const std::vector<value>& values) override {
        if (const int sig = interruption::requested(); sig != 0)
            throw interrupted_error(sig, t); // also between steps once the algorithm checks it itself
        std::array<double, 4> x{};
        for (std::size_t k = 0; k < 4; ++k) {
            x[k] = as_number(values[s_.signals[k]]);
            const bool beyond = s_.divergence_bound && std::abs(x[k]) > *s_.divergence_bound;
            if (!std::isfinite(x[k]) || beyond)
                throw divergence(
                    s_.columns[s_.signals[k]].header + " = " + format_real(x[k]) + " at t=" + format_real(t) +
                    (beyond ? " (beyond the divergence bound " + format_real(*s_.divergence_bound) + ")"
                            : std::string()));
        }
        if (!std::isfinite(t) || (store_.size() > 0 && !(t > last_t_)))
            throw error(errc::model_error,
                        "the recorded time is not strictly increasing at t=" + format_real(t));
        last_t_ = t;
        store_.add({t, x[0], x[1], x[2], x[3]});
    }

private:
    sample_store& store_;
    const scenario& s_;
    double last_t_ = 0.0;
};

double read_number(slave& s, std::size_t variable) {
    const std::size_t idx[] = {variable};
    value out[1];
    s.get(idx, out);
    const double x = as_number(out[0]);
    if (std::holds_alternative<std::string>(out[0]))
        throw error(errc::model_error,
                    s.name() + ": '" + s.description().variables[variable].name + "' is not a number");
    return x;
}

void run_once(const prepared_system& system, const scenario& s, scenario_result& result) {
    system_structure sys = system.structure; // this run's copy: the overrides on top of the file's values
    for (const auto& [id, v] : s.overrides)
        sys.set_parameter(id, v);
    std::vector<std::unique_ptr<slave>> owned;
    std::vector<slave*> slaves;
    for (std::size_t i = 0; i < sys.instances().size(); ++i) {
        owned.push_back(make_fmu_slave(system.fmus[i], sys.instances()[i].name, s.slave));
        slaves.push_back(owned.back().get());
    }
    fixed_step_algorithm algo(sys, slaves, s.experiment);
    algo.set_recorded(s.columns);
    sample_store store(s.memory_block);
    metrics_feed feed(store, s);
    algo.add_observer(&feed);
    std::optional<csv_writer> series;
    if (s.series_file) {
        series.emplace(*s.series_file);
        algo.add_observer(&*series);
    }
    for (auto* o : s.observers)
        algo.add_observer(o);
    algo.run();

    std::optional<double> t_d;
    if (s.disturbance) {
        const auto& [angle, time] = *s.disturbance;
        if (read_number(*slaves[angle.instance], angle.variable) != 0.0)
            t_d = read_number(*slaves[time.instance], time.variable);
    }
    if (s.after_run)
        s.after_run(run_context{sys, slaves, algo, t_d});
    try {
        result.metrics = paper::compute_run_metrics(s.id, store, t_d, s.alpha_threshold);
    } catch (const std::invalid_argument& e) {
        throw error(errc::model_error, std::string("metrics: ") + e.what());
    }
    result.status = run_status::ok;
}

} // namespace

scenario_result run_scenario(const prepared_system& system, const scenario& s) {
    if (system.fmus.size() != system.structure.instances().size())
        throw std::invalid_argument("run_scenario: one FMU per instance expected");
    for (const std::size_t k : s.signals)
        if (k >= s.columns.size())
            throw std::invalid_argument("run_scenario: a signal index is not a recorded column");
    scenario_result result;
    const auto began = std::chrono::steady_clock::now();
    try {
        if (const int sig = interruption::requested(); sig != 0)
            throw interrupted_error(sig, s.experiment.start_time);
        run_once(system, s, result);
    } catch (const divergence& e) {
        result.status = run_status::diverged;
        result.message = e.what();
    } catch (const interrupted_error& e) {
        result.status = run_status::interrupted;
        result.message = e.what();
    } catch (const std::exception& e) {
        result.status = run_status::failed;
        result.message = *e.what() != '\0' ? e.what() : "failed";
    }
    if (result.status != run_status::ok)
        result.metrics.reset();
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return result;
}

} // namespace flm::study
