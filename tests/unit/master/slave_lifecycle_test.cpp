// The FMI 2.0 co-simulation call sequences of fmu_slave on cleanup and at a model's request to
// stop, against strict_fmu (tests/fixtures), which refuses and logs every call its state does not
// allow, and stair_stop, which asks to stop at t = stop_at.

#include <algorithm>

#include <gtest/gtest.h>

#include "flm/master/errors.hpp"
#include "flm/master/slave.hpp"
#include "slave_capture.hpp"
#include "test_support.hpp"

using namespace flm::master;
using namespace flm::master::test;

namespace {

std::size_t index_of(const slave& s, const std::string& name) {
    return s.description().index_of(name) - 1;
}

void set(slave& s, const std::string& name, const value& v) {
    const std::vector<std::size_t> idx = {index_of(s, name)};
    const std::vector<value> vals = {v};
    s.set(idx, vals);
}

/// The calls after the last non-cleanup one: what the destructor did.
std::vector<std::string> tail(const std::vector<std::string>& calls, std::size_t n) {
    return {calls.end() - static_cast<std::ptrdiff_t>(std::min(n, calls.size())), calls.end()};
}

bool refused_anything(const captured& c) {
    return std::any_of(c.log.begin(), c.log.end(), [](const std::string& l) {
        return l.find("not allowed in state") != std::string::npos;
    });
}

class lifecycle : public ::testing::Test {
protected:
    std::shared_ptr<const fmu> strict_ = fmu::load(fixture("strict_fmu.fmu"));
    captured c_;
    std::unique_ptr<slave> make() {
        return make_fmu_slave(strict_, "s", c_.options(true, log_level::warning));
    }
};

TEST_F(lifecycle, never_initialised_instance_gets_only_free_instance) {
    {
        auto s = make();
        s->setup_experiment(0.0, 1.0, std::nullopt);
    }
    EXPECT_EQ(tail(c_.calls(), 2), (std::vector<std::string>{"fmi2SetupExperiment", "fmi2FreeInstance"}));
    EXPECT_FALSE(refused_anything(c_));
}

// The defect: an instance left in Initialization Mode (another instance failed, or the run was
// stopped) got fmi2Terminate, which that state does not allow.
TEST_F(lifecycle, instance_left_in_initialization_mode_gets_only_free_instance) {
    {
        auto s = make();
        s->setup_experiment(0.0, 1.0, std::nullopt);
        s->enter_initialization_mode();
        s->terminate(); // the algorithm's own terminate() is a no-op here too
    }
    EXPECT_EQ(tail(c_.calls(), 2),
              (std::vector<std::string>{"fmi2EnterInitializationMode", "fmi2FreeInstance"}));
    EXPECT_FALSE(refused_anything(c_)) << c_.log.front();
}

TEST_F(lifecycle, failed_exit_initialization_gets_only_free_instance) {
    {
        auto s = make();
        set(*s, "fail_exit_init", 1);
        s->setup_experiment(0.0, 1.0, std::nullopt);
        s->enter_initialization_mode();
        try {
            s->exit_initialization_mode();
            FAIL();
        } catch (const fmu_error& e) {
            EXPECT_EQ(e.function(), "fmi2ExitInitializationMode");
        }
    }
    EXPECT_EQ(tail(c_.calls(), 2),
              (std::vector<std::string>{"fmi2ExitInitializationMode", "fmi2FreeInstance"}));
    EXPECT_FALSE(refused_anything(c_));
}

TEST_F(lifecycle, step_complete_instance_is_terminated_then_freed) {
    {
        auto s = make();
        s->setup_experiment(0.0, 1.0, std::nullopt);
        s->enter_initialization_mode();
        s->exit_initialization_mode();
        EXPECT_EQ(s->do_step(0.0, 0.1), step_result::done);
    }
    EXPECT_EQ(tail(c_.calls(), 3),
              (std::vector<std::string>{"fmi2DoStep", "fmi2Terminate", "fmi2FreeInstance"}));
    EXPECT_FALSE(refused_anything(c_));
}

TEST_F(lifecycle, error_in_a_step_leaves_only_free_instance) {
    {
        auto s = make();
        set(*s, "fail_step", 2);
        s->setup_experiment(0.0, 1.0, std::nullopt);
        s->enter_initialization_mode();
        s->exit_initialization_mode();
        EXPECT_EQ(s->do_step(0.0, 0.1), step_result::done);
        EXPECT_THROW((void)s->do_step(0.1, 0.1), fmu_error);
    }
    EXPECT_EQ(tail(c_.calls(), 2), (std::vector<std::string>{"fmi2DoStep", "fmi2FreeInstance"}));
    // The only refusal logged is the injected fault, never one of the cleanup.
    EXPECT_EQ(
        std::count_if(c_.log.begin(), c_.log.end(),
                      [](const std::string& l) { return l.find("fail_step reached") != std::string::npos; }),
        1);
    EXPECT_FALSE(refused_anything(c_));
}

TEST_F(lifecycle, set_string_refused_is_named) {
    auto s = make();
    try {
        set(*s, "label", std::string("reject"));
        FAIL();
    } catch (const fmu_error& e) {
        EXPECT_EQ(e.function(), "fmi2SetString");
        EXPECT_NE(e.detail().find("label 'reject' refused"), std::string::npos) << e.detail();
    }
}

// An FMU that logs an error in fmi2SetString but returns fmi2OK fails in a later call: the message
// names fmi2SetString, where it went wrong first, not the later call.
TEST_F(lifecycle, error_logged_under_ok_names_the_call_that_failed_first) {
    auto s = make();
    set(*s, "label", std::string("sloppy"));
    try {
        s->setup_experiment(0.0, 1.0, std::nullopt);
        FAIL();
    } catch (const fmu_error& e) {
        EXPECT_EQ(e.function(), "fmi2SetString") << e.what();
        EXPECT_NE(e.detail().find("label 'sloppy' refused"), std::string::npos) << e.detail();
        EXPECT_NE(e.detail().find("fmi2SetupExperiment then returned fmi2Error"), std::string::npos)
            << e.detail();
    }
}

class stopping : public ::testing::Test {
protected:
    std::shared_ptr<const fmu> stair_ = fmu::load(fixture("stair_stop.fmu"));
    captured c_;
};

TEST_F(stopping, discard_with_terminated_is_a_request_to_stop) {
    {
        auto s = make_fmu_slave(stair_, "stair", c_.options(true, log_level::error));
        set(*s, "stop_at", 0.25);
        s->setup_experiment(0.0, 1.0, std::nullopt);
        s->enter_initialization_mode();
        s->exit_initialization_mode();
        EXPECT_EQ(s->do_step(0.0, 0.2), step_result::done);
        EXPECT_EQ(s->do_step(0.2, 0.2), step_result::terminated);
        s->terminate(); // allowed in Step Failed
    }
    EXPECT_EQ(tail(c_.calls(), 4), (std::vector<std::string>{"fmi2DoStep", "fmi2GetBooleanStatus",
                                                             "fmi2Terminate", "fmi2FreeInstance"}));
    EXPECT_NE(
        c_.trace[c_.trace.size() - 3].find("fmi2GetBooleanStatus(s=fmi2Terminated) -> fmi2OK value=fmi2True"),
        std::string::npos)
        << c_.trace[c_.trace.size() - 3];
}

TEST_F(stopping, discard_without_terminated_is_an_error) {
    {
        auto s = make_fmu_slave(stair_, "stair", c_.options(true, log_level::error));
        set(*s, "stop_at", 0.25);
        set(*s, "terminate", false);
        s->setup_experiment(0.0, 1.0, std::nullopt);
        s->enter_initialization_mode();
        s->exit_initialization_mode();
        EXPECT_EQ(s->do_step(0.0, 0.2), step_result::done);
        try {
            (void)s->do_step(0.2, 0.2);
            FAIL();
        } catch (const fmu_error& e) {
            EXPECT_EQ(e.function(), "fmi2DoStep");
            EXPECT_NE(e.detail().find("returned fmi2Discard"), std::string::npos) << e.detail();
        }
    }
    // Step Failed: fmi2Terminate is allowed on the way out.
    EXPECT_EQ(tail(c_.calls(), 2), (std::vector<std::string>{"fmi2Terminate", "fmi2FreeInstance"}));
}

} // namespace
