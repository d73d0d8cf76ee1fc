#include <algorithm>
#include <cmath>
#include <csignal>
#include <limits>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/fixed_step_algorithm.hpp"
#include "flm/master/interruption.hpp"
#include "mock_slave.hpp"

using namespace flm::master;
using namespace flm::master::test;

namespace {

constexpr double K = 2.0;

// Plant x' = u by Euler inside the step (no feedthrough); controller u = -K x (direct feedthrough,
// computed when u is read, as a static-gain FMU does).
struct loop {
    std::vector<std::string> log;
    system_structure sys;
    std::unique_ptr<mock_slave> plant;
    std::unique_ptr<mock_slave> ctrl;
    std::vector<std::pair<double, double>> plant_inputs; ///< (t, u) seen by the plant at each step

    explicit loop(bool plant_variable_step = true) {
        auto pmd = mock_description(
            "plant", {{"u", causality::input, {}}, {"x", causality::output, std::vector<std::size_t>{}}},
            plant_variable_step);
        auto cmd = mock_description(
            "ctrl", {{"x", causality::input, {}}, {"u", causality::output, std::vector<std::size_t>{1}}});
        sys.add_instance("plant", pmd);
        sys.add_instance("ctrl", cmd);
        sys.connect({"plant", "x"}, {"ctrl", "x"});
        sys.connect({"ctrl", "u"}, {"plant", "u"});
        plant = std::make_unique<mock_slave>("plant", pmd, &log);
        ctrl = std::make_unique<mock_slave>("ctrl", cmd, &log);
        plant->values["x"] = 1.0;
        plant->on_step = [this](mock_slave& s, double t, double h) {
            plant_inputs.emplace_back(t, s.values["u"]);
            s.values["x"] += h * s.values["u"];
        };
        ctrl->on_get = [](mock_slave& s, const std::string& n) {
            if (n == "u")
                s.values["u"] = -K * s.values["x"];
        };
    }
    std::vector<slave*> slaves() { return {plant.get(), ctrl.get()}; }
};

experiment ex(double stop, double h, bool jacobi = false) {
    experiment e;
    e.start_time = 0.0;
    e.stop_time = stop;
    e.step_size = h;
    e.jacobi = jacobi;
    return e;
}

TEST(fixed_step_algorithm, gauss_seidel_has_no_delay_along_feedthrough) {
    loop l;
    fixed_step_algorithm algo(l.sys, l.slaves(), ex(0.5, 0.1));
    memory_recorder rec;
    algo.add_observer(&rec);
    algo.set_recorded({{{0, 1}, "plant.x"}, {{1, 1}, "ctrl.u"}});
    algo.run();
    ASSERT_EQ(l.plant_inputs.size(), 5u);
    // At every t_k the plant steps with u_k = -K x(t_k): x_{k+1} = (1 - K h) x_k.
    double x = 1.0;
    for (const auto& [t, u] : l.plant_inputs) {
        EXPECT_DOUBLE_EQ(u, -K * x) << "t=" << t;
        x *= 1.0 - K * 0.1;
    }
    EXPECT_TRUE(rec.complete());
    EXPECT_NEAR(rec.column("plant.x").back(), std::pow(0.8, 5), 1e-15);
}

TEST(fixed_step_algorithm, jacobi_delays_feedthrough_by_one_step) {
    loop l;
    fixed_step_algorithm algo(l.sys, l.slaves(), ex(0.5, 0.1, true));
    algo.run();
    ASSERT_EQ(l.plant_inputs.size(), 5u);
    // The initialisation sweeps settle u_0 = -K x_0; after that the plant at t_k gets -K x(t_{k-1}).
    std::vector<double> xs = {1.0};
    for (std::size_t k = 0; k < l.plant_inputs.size(); ++k) {
        const double expected = k == 0 ? -K * xs[0] : -K * xs[k - 1];
        EXPECT_DOUBLE_EQ(l.plant_inputs[k].second, expected) << "k=" << k;
        xs.push_back(xs.back() + 0.1 * l.plant_inputs[k].second);
    }
}

TEST(fixed_step_algorithm, call_order_at_one_communication_point) {
    loop l;
    fixed_step_algorithm algo(l.sys, l.slaves(), ex(0.1, 0.1));
    algo.run();
    // After the last step (t = 0.1): steps, then the Gauss-Seidel sweep.
    std::vector<std::string> tail(l.log.end() - 8, l.log.end() - 2);
    EXPECT_EQ(tail, (std::vector<std::string>{"plant step", "ctrl step", "plant get x=0.8", "ctrl set x=0.8",
                                              "ctrl get u=-1.6", "plant set u=-1.6"}));
    EXPECT_EQ(l.log.front(), "plant setup");
    EXPECT_EQ(l.log.back(), "ctrl terminate");
}

TEST(fixed_step_algorithm, time_is_an_integer_step_counter) {
    loop l;
    fixed_step_algorithm algo(l.sys, l.slaves(), ex(1.0, 0.1));
    algo.run();
    ASSERT_EQ(l.plant->steps.size(), 10u);
    for (std::size_t k = 0; k < 10; ++k) {
        EXPECT_EQ(l.plant->steps[k].first, static_cast<double>(k) / 10.0); // exactly k/10, not accumulated
        EXPECT_EQ(l.plant->steps[k].second, 0.1);
    }
    EXPECT_EQ(l.plant->steps[3].first, 0.3); // 0.1+0.1+0.1 would be 0.30000000000000004
}

TEST(fixed_step_algorithm, last_step_is_truncated_for_variable_step_fmus) {
    loop l;
    fixed_step_algorithm algo(l.sys, l.slaves(), ex(0.25, 0.1));
    memory_recorder rec;
    algo.add_observer(&rec);
    algo.run();
    ASSERT_EQ(l.plant->steps.size(), 3u);
    EXPECT_NEAR(l.plant->steps[2].second, 0.05, 1e-15);
    EXPECT_EQ(rec.times().back(), 0.25);
}

TEST(fixed_step_algorithm, partial_step_refused_for_fixed_step_fmus) {
    loop l(false);
    try {
        fixed_step_algorithm algo(l.sys, l.slaves(), ex(0.25, 0.1));
        FAIL();
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::bad_scenario);
        EXPECT_NE(std::string(e.what()).find("'plant'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("canHandleVariableCommunicationStepSize"), std::string::npos);
    }
    EXPECT_NO_THROW(fixed_step_algorithm(l.sys, l.slaves(), ex(0.3, 0.1)));
}

TEST(fixed_step_algorithm, output_interval_records_every_nth_step_and_the_end) {
    loop l;
    experiment e = ex(1.0, 0.1);
    e.output_interval = 0.3;
    fixed_step_algorithm algo(l.sys, l.slaves(), e);
    memory_recorder rec;
    algo.add_observer(&rec);
    algo.set_recorded({{{0, 1}, "plant.x"}});
    algo.run();
    EXPECT_EQ(rec.times(), (std::vector<double>{0.0, 0.3, 0.6, 0.9, 1.0}));
    e.output_interval = 0.25;
    EXPECT_THROW(fixed_step_algorithm(l.sys, l.slaves(), e), error);
}

TEST(fixed_step_algorithm, algebraic_loop_refused_under_gauss_seidel) {
    std::vector<std::string> log;
    system_structure s;
    auto a = mock_description("a", {{"u", causality::input, {}}, {"y", causality::output, {}}});
    auto b = mock_description("b", {{"u", causality::input, {}}, {"y", causality::output, {}}});
    s.add_instance("a", a);
    s.add_instance("b", b);
    s.connect({"a", "y"}, {"b", "u"});
    s.connect({"b", "y"}, {"a", "u"});
    mock_slave sa("a", a, &log), sb("b", b, &log);
    EXPECT_THROW(fixed_step_algorithm(s, {&sa, &sb}, ex(1, 0.1)), error);
    EXPECT_NO_THROW(fixed_step_algorithm(s, {&sa, &sb}, ex(1, 0.1, true)));
}

TEST(fixed_step_algorithm, initialisation_that_does_not_settle_is_an_error) {
    std::vector<std::string> log;
    system_structure s;
    auto a = mock_description("a", {{"y", causality::output, std::vector<std::size_t>{}}});
    auto b = mock_description("b", {{"u", causality::input, {}}});
    s.add_instance("a", a);
    s.add_instance("b", b);
    s.connect({"a", "y"}, {"b", "u"});
    mock_slave sa("a", a, &log), sb("b", b, &log);
    sa.on_get = [](mock_slave& m, const std::string&) {
        m.values["y"] += 1.0;
    }; // changes on every read
    fixed_step_algorithm algo(s, {&sa, &sb}, ex(1, 0.1));
    memory_recorder rec;
    algo.add_observer(&rec);
    try {
        algo.run();
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("did not converge in 10 sweeps"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("b.u"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(rec.times().empty()); // nothing reported before the first step
}

TEST(fixed_step_algorithm, failure_during_stepping_reaches_observers) {
    loop l;
    l.plant->on_step = [](mock_slave&, double t, double) {
        if (t > 0.25)
            throw fmu_error(errc::model_error, "plant", "fmi2DoStep", t, "boom");
    };
    fixed_step_algorithm algo(l.sys, l.slaves(), ex(1.0, 0.1));
    memory_recorder rec;
    algo.add_observer(&rec);
    algo.set_recorded({{{0, 1}, "plant.x"}});
    EXPECT_THROW(algo.run(), fmu_error);
    EXPECT_FALSE(rec.complete());
    EXPECT_EQ(rec.failure().instance, "plant");
    EXPECT_EQ(rec.failure().function, "fmi2DoStep");
    EXPECT_EQ(rec.failure().time, 0.3);
    EXPECT_EQ(rec.times().size(), 4u); // 0, 0.1, 0.2, 0.3
}

TEST(fixed_step_algorithm, parameters_are_set_before_initialisation) {
    loop l;
    l.sys.set_parameter({"plant", "u"}, 0.5);
    fixed_step_algorithm algo(l.sys, l.slaves(), ex(0.1, 0.1));
    algo.run();
    EXPECT_EQ(l.log.at(0), "plant set u=0.5");
    EXPECT_EQ(l.log.at(1), "plant setup");
}

// FMI 2.0 stop semantics: fmi2Discard with fmi2Terminated = true (step_result::terminated) ends the
// run at the start of the refused step; the samples before it are complete and the run is a success.
TEST(fixed_step_algorithm, model_asking_to_stop_ends_the_run_cleanly) {
    loop l;
    l.ctrl->ask_to_stop_at = 0.3; // the plant steps [0.3, 0.4] first, then the controller refuses
    fixed_step_algorithm algo(l.sys, l.slaves(), ex(1.0, 0.1));
    memory_recorder rec;
    algo.add_observer(&rec);
    algo.set_recorded({{{0, 1}, "plant.x"}});
    std::vector<std::string> notices;
    algo.set_notice_sink([&](const std::string& n) { notices.push_back(n); });
    algo.run();
    EXPECT_TRUE(rec.complete());
    EXPECT_EQ(rec.times(), (std::vector<double>{0.0, 0.1, 0.2, 0.3}));
    ASSERT_TRUE(algo.ended_early());
    EXPECT_EQ(algo.ended_early()->instance, "ctrl");
    EXPECT_DOUBLE_EQ(algo.ended_early()->time, 0.3);
    ASSERT_EQ(notices.size(), 1u);
    EXPECT_NE(notices[0].find("ctrl asked to stop the simulation at t=0.3"), std::string::npos) << notices[0];
    // Both instances are terminated (Step Complete and Step Failed allow it).
    EXPECT_EQ(std::count(l.log.begin(), l.log.end(), "plant terminate"), 1);
    EXPECT_EQ(std::count(l.log.begin(), l.log.end(), "ctrl terminate"), 1);
}

// A Real that becomes NaN stops the run naming instance.variable and the time, whether it is
// transferred (plant.x to the controller, caught at the transfer) or only recorded.
TEST(fixed_step_algorithm, non_finite_transferred_value_stops_the_run_naming_it) {
    loop l;
    l.plant->on_step = [](mock_slave& s, double t, double) {
        if (t > 0.15)
            s.values["x"] = std::numeric_limits<double>::quiet_NaN();
    };
    fixed_step_algorithm algo(l.sys, l.slaves(), ex(1.0, 0.1));
    memory_recorder rec;
    algo.add_observer(&rec);
    algo.set_recorded({{{1, 1}, "ctrl.u"}});
    try {
        algo.run();
        FAIL();
    } catch (const nonfinite_error& e) {
        EXPECT_EQ(e.variable(), "plant.x");
        EXPECT_EQ(e.instance(), "plant");
        EXPECT_DOUBLE_EQ(e.time(), 0.3);
        EXPECT_EQ(exit_code(e), 4);
    }
    EXPECT_EQ(rec.failure().variable, "plant.x");
    EXPECT_EQ(rec.failure().reason(), "plant fmi2GetReal at t=0.3: plant.x = nan: a non-finite value");
    EXPECT_EQ(rec.size(), 3u); // 0, 0.1, 0.2
}

TEST(fixed_step_algorithm, non_finite_recorded_value_stops_the_run) {
    std::vector<std::string> log;
    system_structure sys;
    auto md = mock_description("solo", {{"y", causality::output, std::vector<std::size_t>{}}});
    sys.add_instance("solo", md);
    mock_slave solo("solo", md, &log);
    solo.on_step = [](mock_slave& s, double t, double) {
        if (t > 0.05)
            s.values["y"] = -std::numeric_limits<double>::infinity();
    };
    fixed_step_algorithm algo(sys, {&solo}, ex(1.0, 0.1));
    algo.set_recorded({{{0, 0}, "solo.y"}});
    memory_recorder rec;
    algo.add_observer(&rec);
    EXPECT_THROW(algo.run(), nonfinite_error);
    EXPECT_EQ(rec.failure().variable, "solo.y");
    EXPECT_EQ(rec.failure().reason(), "solo fmi2GetReal at t=0.2: solo.y = -inf: a non-finite value");
    EXPECT_EQ(rec.size(), 2u); // 0, 0.1
    // An instance that failed mid-run is still terminated by its owner (the destructor), not here.
    EXPECT_EQ(std::count(log.begin(), log.end(), "solo terminate"), 0);
}

// The message names the call that returned the value in the FMU's own standard: an FMI 3.0 FMU
// was once reported as if fmi2GetReal had returned its Float64 or Float32.
TEST(fixed_step_algorithm, non_finite_value_of_an_fmi3_fmu_names_the_fmi3_getter) {
    for (const bool float32 : {false, true}) {
        SCOPED_TRACE(float32 ? "Float32" : "Float64");
        std::vector<std::string> log;
        system_structure sys;
        auto md = mock_description("solo", {{"y", causality::output, std::vector<std::size_t>{}}});
        md->fmi_version = "3.0";
        if (float32)
            md->variables[0].number = number_type::float32;
        sys.add_instance("solo", md);
        mock_slave solo("solo", md, &log);
        solo.on_step = [](mock_slave& s, double t, double) {
            if (t > 0.05)
                s.values["y"] = std::numeric_limits<double>::quiet_NaN();
        };
        fixed_step_algorithm algo(sys, {&solo}, ex(1.0, 0.1));
        algo.set_recorded({{{0, 0}, "solo.y"}});
        memory_recorder rec;
        algo.add_observer(&rec);
        EXPECT_THROW(algo.run(), nonfinite_error);
        EXPECT_EQ(rec.failure().reason(), std::string("solo ") +
                                              (float32 ? "fmi3GetFloat32" : "fmi3GetFloat64") +
                                              " at t=0.2: solo.y = nan: a non-finite value");
    }
}

// A finite output that a connection's transformation makes infinite is named at the setter it
// was meant for, on the target.
TEST(fixed_step_algorithm, non_finite_value_made_by_a_transformation_names_the_setter) {
    std::vector<std::string> log;
    system_structure sys;
    auto src = mock_description("src", {{"y", causality::output, std::vector<std::size_t>{}}});
    auto dst = mock_description("dst", {{"u", causality::input, {}}});
    sys.add_instance("src", src);
    sys.add_instance("dst", dst);
    sys.connect({"src", "y"}, {"dst", "u"}, value_transform::linear({1e308, 0.0}));
    mock_slave a("src", src, &log);
    mock_slave b("dst", dst, &log);
    a.values["y"] = 10.0; // finite; 10 * 1e308 is not
    fixed_step_algorithm algo(sys, {&a, &b}, ex(1.0, 0.1));
    try {
        algo.run();
        FAIL();
    } catch (const nonfinite_error& e) {
        EXPECT_EQ(std::string(e.what()), "dst: fmi2SetReal at t=0: dst.u = inf: a non-finite value");
    }
}

TEST(fixed_step_algorithm, allowed_non_finite_values_are_told_once) {
    loop l;
    l.plant->on_step = [](mock_slave& s, double, double) {
        s.values["x"] = std::numeric_limits<double>::infinity();
    };
    experiment e = ex(1.0, 0.1);
    e.allow_nonfinite = true;
    fixed_step_algorithm algo(l.sys, l.slaves(), e);
    memory_recorder rec;
    algo.add_observer(&rec);
    algo.set_recorded({{{0, 1}, "plant.x"}});
    std::vector<std::string> notices;
    algo.set_notice_sink([&](const std::string& n) { notices.push_back(n); });
    algo.run();
    EXPECT_TRUE(rec.complete());
    EXPECT_EQ(rec.size(), 11u);
    EXPECT_TRUE(std::isinf(rec.column("plant.x").back()));
    ASSERT_EQ(notices.size(), 1u);
    EXPECT_NE(notices[0].find("plant.x = inf at t=0.1"), std::string::npos) << notices[0];
}

// A stop request (the first SIGINT/SIGTERM/SIGHUP in a graceful scope) ends the run between two
// steps with interrupted_error; the observers get the reason for the `# INCOMPLETE:` line.
TEST(fixed_step_algorithm, stop_request_ends_the_run_between_steps) {
    loop l;
    l.plant->on_step = [](mock_slave&, double t, double) {
        if (t > 0.35)
            interruption::request(SIGTERM);
    };
    fixed_step_algorithm algo(l.sys, l.slaves(), ex(1.0, 0.1));
    memory_recorder rec;
    algo.add_observer(&rec);
    algo.set_recorded({{{0, 1}, "plant.x"}});
    try {
        algo.run();
        interruption::clear_request();
        FAIL();
    } catch (const interrupted_error& e) {
        interruption::clear_request();
        EXPECT_EQ(e.signal(), SIGTERM);
        EXPECT_EQ(exit_code(e), 128 + SIGTERM);
    }
    EXPECT_EQ(rec.failure().reason(), "interrupted by SIGTERM at t=0.5");
    EXPECT_EQ(rec.failure().signal, SIGTERM);
    EXPECT_EQ(rec.size(), 6u); // 0 ... 0.5: the step that saw the request was completed and recorded
}

} // namespace
