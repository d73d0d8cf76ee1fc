// run_scenario on reference (flm_step, r_final) -> lag (flm_test_lag, T y' = K u - y): theta = lag.y,
// alpha = V_m = lag.e. Its metrics are compute_run_metrics of the recorded columns, with or without the
// spill file; divergence, failure and interruption are statuses, not exceptions.
#include <cmath>
#include <csignal>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/fmu_archive.hpp"
#include "flm/master/interruption.hpp"
#include "flm/master/number_format.hpp"
#include "flm/master/observers.hpp"
#include "flm/study/scenario.hpp"

namespace {

using namespace flm::master;
using namespace flm::study;
namespace fs = std::filesystem;

prepared_system lag_system() {
    prepared_system p;
    const auto step = fmu::load(fs::path(FLM_FMU_DIR) / "flm_step.fmu");
    const auto lag = fmu::load(fs::path(FLM_FMU_DIR) / "flm_test_lag.fmu");
    p.structure.add_instance("reference",
                             std::shared_ptr<const model_description>(step, &step->description()));
    p.structure.add_instance("lag", std::shared_ptr<const model_description>(lag, &lag->description()));
    p.structure.connect({"reference", "r"}, {"lag", "u"});
    p.structure.set_parameter({"reference", "r_final"}, 1.0);
    p.fmus = {step, lag};
    return p;
}

scenario lag_scenario(const prepared_system& p) {
    scenario s;
    s.id = {"run_0", "sweep", 1.0};
    s.experiment.stop_time = 1.0;
    s.experiment.step_size = 1e-3;
    const auto& sys = p.structure;
    s.columns = {{sys.resolve({"reference", "r"}), "r"},
                 {sys.resolve({"lag", "y"}), "theta"},
                 {sys.resolve({"lag", "e"}), "alpha"},
                 {sys.resolve({"lag", "e"}), "V_m"}};
    return s;
}

TEST(run_scenario, metrics_are_those_of_the_recorded_columns_with_or_without_the_spill_file) {
    const auto p = lag_system();
    auto s = lag_scenario(p);
    memory_recorder mem;
    s.observers.push_back(&mem);
    const auto in_memory = run_scenario(p, s);
    ASSERT_EQ(in_memory.status, run_status::ok) << in_memory.message;
    ASSERT_EQ(mem.size(), 1001u);
    const auto t = mem.times();
    const auto r = mem.column("r");
    const auto y = mem.column("theta");
    const auto e = mem.column("alpha");
    const auto expected = flm::paper::compute_run_metrics(s.id, {t, r, y, e, e});
    EXPECT_EQ(flm::paper::format_metrics_row(*in_memory.metrics), flm::paper::format_metrics_row(expected));
    EXPECT_EQ(in_memory.metrics->RMSE_rad, expected.RMSE_rad);
    EXPECT_EQ(in_memory.metrics->Ts_s, expected.Ts_s);

    s.observers.clear();
    s.memory_block = 7; // 143 blocks go to the spill file
    const auto spilled = run_scenario(p, s);
    ASSERT_EQ(spilled.status, run_status::ok) << spilled.message;
    EXPECT_EQ(flm::paper::format_metric_fields(*spilled.metrics, format_real),
              flm::paper::format_metric_fields(expected, format_real));
}

TEST(run_scenario, a_signal_beyond_the_bound_is_divergence_not_failure) {
    const auto p = lag_system();
    auto s = lag_scenario(p);
    s.overrides = {{{"lag", "K"}, 1e7}};
    s.divergence_bound = 1e6;
    const auto r = run_scenario(p, s);
    EXPECT_EQ(r.status, run_status::diverged);
    EXPECT_FALSE(r.metrics.has_value());
    EXPECT_NE(r.message.find("theta = "), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("beyond the divergence bound 1e+06"), std::string::npos) << r.message;
    s.divergence_bound.reset(); // no bound: the run completes (y -> 1e7 is finite)
    EXPECT_EQ(run_scenario(p, s).status, run_status::ok);
}

TEST(run_scenario, an_fmu_error_is_a_failed_run) {
    const auto p = lag_system();
    auto s = lag_scenario(p);
    s.overrides = {{{"lag", "K"}, 1e308}, {{"reference", "r_final"}, 10.0}}; // K u overflows in fmi2DoStep
    const auto r = run_scenario(p, s);
    EXPECT_EQ(r.status, run_status::failed);
    EXPECT_NE(r.message.find("lag: fmi2DoStep"), std::string::npos) << r.message;
}

TEST(run_scenario, the_after_run_hook_sees_the_instances_and_its_error_fails_the_run) {
    const auto p = lag_system();
    auto s = lag_scenario(p);
    double y_end = 0.0;
    s.after_run = [&](const run_context& c) {
        const std::size_t idx[] = {c.system.resolve({"lag", "y"}).variable};
        value v[1];
        c.slaves[1]->get(idx, v);
        y_end = std::get<double>(v[0]);
        EXPECT_FALSE(c.disturbance_time.has_value());
        EXPECT_EQ(c.algorithm.plan().full_steps, 1000);
    };
    ASSERT_EQ(run_scenario(p, s).status, run_status::ok);
    EXPECT_NEAR(y_end, 1.0 - std::exp(-10.0), 1e-12); // T = 0.1 s, 1 s: y = 1 - e^-10 exactly sampled
    s.after_run = [](const run_context&) {
        throw error(errc::model_error, "read-back failed");
    };
    const auto r = run_scenario(p, s);
    EXPECT_EQ(r.status, run_status::failed);
    EXPECT_EQ(r.message, "read-back failed");
}

TEST(run_scenario, a_stop_request_interrupts_the_run) {
    const auto p = lag_system();
    const auto s = lag_scenario(p);
    interruption::request(SIGTERM);
    const auto r = run_scenario(p, s);
    interruption::clear_request();
    EXPECT_EQ(r.status, run_status::interrupted);
    EXPECT_NE(r.message.find("interrupted by SIGTERM"), std::string::npos) << r.message;
    EXPECT_EQ(run_scenario(p, s).status, run_status::ok);
}

TEST(run_scenario, a_disturbance_read_back_as_non_zero_makes_a_disturbance_run) {
    // The lag's y_0 and T stand in for a disturbance angle and time: y_0 != 0 reads as "disturbed at T".
    const auto p = lag_system();
    auto s = lag_scenario(p);
    s.overrides = {{{"lag", "y_0"}, 0.5}, {{"lag", "T"}, 0.25}};
    s.disturbance =
        std::array<variable_ref, 2>{p.structure.resolve({"lag", "y_0"}), p.structure.resolve({"lag", "T"})};
    const auto r = run_scenario(p, s);
    ASSERT_EQ(r.status, run_status::ok) << r.message;
    ASSERT_TRUE(r.metrics->dist.has_value());
    EXPECT_TRUE(r.metrics->disturbance);
}

} // namespace
