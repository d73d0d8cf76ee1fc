// Misuse at scale, for every FMU the build makes (ctest: protocol.protocol_scale.<id>): huge,
// tiny, denormal and non-advancing steps; 10^6 steps; 1000 instantiate/free cycles; NaN and
// +-Inf to every Real input and parameter in every state that accepts a value. Beside the call-
// sequence table of protocol_test.cpp, which already tries every fmi2 function in every state on
// a fresh instance. Under ASan/UBSan (the sanitizer tree) these are also the no-crash/no-leak runs.
//
// The step rule these tests hold the FMUs to (documented in tests/protocol/README.md):
//   * a step with t + h == t (h below the resolution of t) or t + h not finite is an error
//     (fmi2Error with a message naming fmi2DoStep): time must advance and stay finite;
//   * any other finite positive step either succeeds with finite outputs at t + h or is refused
//     with fmi2Error/fmi2Discard and a logged message; never a crash, a hang or a silent NaN.

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fmu_harness.hpp"

namespace flm::protocol {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr long million_steps = 100000; // 10^5 under ASan/UBSan: the same code paths, a tenth of the time
#else
constexpr long million_steps = 1000000;
#endif
constexpr int cycles = 1000;

class protocol_scale : public ::testing::TestWithParam<fmu_under_test> {
protected:
    loaded_fmu& fmu() { return load(GetParam()); }
    const api& f() { return fmu().fmi(); }
    const description& md() { return fmu().md(); }

    fmi2Component instantiate(log_sink& sink) {
        // The callbacks struct has const members: one per instance, kept until the test ends.
        cbs_.push_back(std::make_unique<fmi2CallbackFunctions>(callbacks(&sink)));
        const std::string uri = fmu().resource_uri();
        return f().Instantiate("scale", fmi2CoSimulation, md().guid.c_str(), uri.c_str(), cbs_.back().get(),
                               fmi2False, fmi2False);
    }
    bool initialise(fmi2Component c, double start = 0.0) {
        return f().SetupExperiment(c, fmi2False, 0.0, start, fmi2False, 0.0) == fmi2OK &&
               f().EnterInitializationMode(c) == fmi2OK && f().ExitInitializationMode(c) == fmi2OK;
    }
    std::vector<const scalar*> reals(const std::string& causality) {
        std::vector<const scalar*> out;
        for (const auto& v : md().variables)
            if (v.type == "Real" && v.causality == causality)
                out.push_back(&v);
        return out;
    }
    /// Every Real output finite? (the name of the first that is not, else empty)
    std::string non_finite_output(fmi2Component c) {
        for (const auto* o : reals("output")) {
            double y = 0.0;
            if (f().GetReal(c, &o->vr, 1, &y) != fmi2OK)
                return o->name + " (fmi2GetReal failed)";
            if (!std::isfinite(y))
                return o->name + " = " + std::to_string(y);
        }
        return {};
    }

    std::vector<std::unique_ptr<fmi2CallbackFunctions>> cbs_;
};

// ---- huge and tiny steps -----------------------------------------------------------------------

struct odd_step {
    const char* what;
    double start, h;
    bool must_fail; ///< time would not advance or not stay finite
};

TEST_P(protocol_scale, huge_tiny_denormal_and_non_advancing_steps) {
    const double denorm = std::numeric_limits<double>::denorm_min();
    const double big = std::numeric_limits<double>::max();
    const odd_step table[] = {
        {"h = 1e300", 0.0, 1e300, false},
        {"h = DBL_MAX", 0.0, big, false},
        {"h = 1e-300", 0.0, 1e-300, false},
        {"h = denorm_min", 0.0, denorm, false},
        {"h = 1e-310 (subnormal)", 0.0, 1e-310, false},
        {"t + h overflows to inf", 1e308, big, true},
        {"t + h == t (t = 1e20, h = 1e-10)", 1e20, 1e-10, true},
        {"t + h == t (t = 1, h = denorm_min)", 1.0, denorm, true},
    };
    for (const auto& s : table) {
        SCOPED_TRACE(s.what);
        log_sink sink;
        fmi2Component c = instantiate(sink);
        ASSERT_NE(c, nullptr);
        ASSERT_TRUE(initialise(c, s.start));
        sink.clear();
        const fmi2Status st = f().DoStep(c, s.start, s.h, fmi2True);
        if (s.must_fail) {
            EXPECT_EQ(st, fmi2Error);
        } else {
            EXPECT_TRUE(st == fmi2OK || st == fmi2Error || st == fmi2Discard) << "status " << st;
        }
        if (st == fmi2OK) {
            EXPECT_EQ(non_finite_output(c), "") << "a successful step must leave finite outputs";
            fmi2Real last = -1.0;
            EXPECT_EQ(f().GetRealStatus(c, fmi2LastSuccessfulTime, &last), fmi2OK);
            EXPECT_EQ(last, s.start + s.h);
        } else {
            EXPECT_TRUE(sink.has_error_mentioning("fmi2DoStep")) << "a refused step must say why";
        }
        f().FreeInstance(c);
    }
}

// ---- 10^6 steps ------------------------------------------------------------------------------

TEST_P(protocol_scale, a_million_steps) {
    log_sink sink;
    fmi2Component c = instantiate(sink);
    ASSERT_NE(c, nullptr);
    ASSERT_TRUE(initialise(c));
    const double h = md().default_step;
    const auto inputs = reals("input");
    long failed_at = -1;
    for (long k = 0; k < million_steps && failed_at < 0; ++k) {
        // A slow square wave on every input, changed every 1000 steps: bounded, not trivial.
        if (k % 1000 == 0) {
            const double u = ((k / 1000) % 2 == 0) ? 0.1 : -0.1;
            for (const auto* in : inputs)
                f().SetReal(c, &in->vr, 1, &u);
        }
        if (f().DoStep(c, static_cast<double>(k) * h, h, fmi2True) != fmi2OK)
            failed_at = k;
        if (k % 100000 == 0 && failed_at < 0) {
            ASSERT_EQ(non_finite_output(c), "") << "at step " << k;
        }
    }
    ASSERT_EQ(failed_at, -1) << "fmi2DoStep failed";
    EXPECT_EQ(non_finite_output(c), "");
    fmi2Real last = -1.0;
    ASSERT_EQ(f().GetRealStatus(c, fmi2LastSuccessfulTime, &last), fmi2OK);
    EXPECT_EQ(last, static_cast<double>(million_steps - 1) * h + h);
    EXPECT_EQ(f().Terminate(c), fmi2OK);
    f().FreeInstance(c);
    RecordProperty("steps", static_cast<int>(million_steps));
}

// ---- 1000 instantiate/free cycles --------------------------------------------------------------

TEST_P(protocol_scale, thousand_instantiate_free_cycles) {
    // Every tenth cycle goes through initialisation and one step (what allocates the most); the
    // others instantiate and free. Under ASan, LeakSanitizer at exit turns any leak into a failure.
    const double h = md().default_step;
    int failures = 0;
    for (int k = 0; k < cycles; ++k) {
        log_sink sink;
        fmi2Component c = instantiate(sink);
        if (c == nullptr) {
            ++failures;
            continue;
        }
        if (k % 10 == 0) {
            if (!initialise(c) || f().DoStep(c, 0.0, h, fmi2True) != fmi2OK || f().Terminate(c) != fmi2OK)
                ++failures;
        }
        f().FreeInstance(c);
    }
    EXPECT_EQ(failures, 0);
}

// ---- NaN and Inf into every Real input and parameter ----------------------------------------------

enum class when { instantiated, initialization_mode, step_complete };

const char* name_of(when w) {
    return w == when::instantiated          ? "Instantiated"
           : w == when::initialization_mode ? "InitializationMode"
                                            : "StepComplete";
}

TEST_P(protocol_scale, non_finite_values_to_every_real_input_and_parameter) {
    const double bad_values[] = {std::numeric_limits<double>::quiet_NaN(),
                                 std::numeric_limits<double>::infinity(),
                                 -std::numeric_limits<double>::infinity()};
    int cases = 0;
    for (const auto& v : md().variables) {
        if (v.type != "Real" || (v.causality != "input" && v.causality != "parameter"))
            continue;
        // The states in which the standard lets this variable be set at all.
        std::vector<when> states = {when::instantiated, when::initialization_mode};
        if (v.causality == "input" || v.variability == "tunable")
            states.push_back(when::step_complete);
        for (const when w : states) {
            for (const double bad : bad_values) {
                SCOPED_TRACE(v.name + " = " + std::to_string(bad) + " in " + name_of(w));
                log_sink sink;
                fmi2Component c = instantiate(sink);
                ASSERT_NE(c, nullptr);
                if (w != when::instantiated) {
                    ASSERT_EQ(f().SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
                    ASSERT_EQ(f().EnterInitializationMode(c), fmi2OK);
                }
                if (w == when::step_complete) {
                    ASSERT_EQ(f().ExitInitializationMode(c), fmi2OK);
                }
                double before = 0.0;
                if (w != when::instantiated) {
                    ASSERT_EQ(f().GetReal(c, &v.vr, 1, &before), fmi2OK);
                }
                EXPECT_EQ(f().SetReal(c, &v.vr, 1, &bad), fmi2Error);
                EXPECT_TRUE(sink.has_error_mentioning(v.name)) << "the refusal must name the variable";
                if (w != when::instantiated) {
                    double after = 0.0;
                    EXPECT_EQ(f().GetReal(c, &v.vr, 1, &after), fmi2OK);
                    EXPECT_EQ(after, before) << "a refused value must not be stored";
                }
                f().FreeInstance(c);
                ++cases;
            }
        }
    }
    RecordProperty("cases", cases);
    if (cases == 0)
        GTEST_SKIP() << "no Real input or parameter";
}

std::string test_name(const ::testing::TestParamInfo<fmu_under_test>& info) {
    return info.param.id;
}

INSTANTIATE_TEST_SUITE_P(fmus, protocol_scale, ::testing::ValuesIn(built_fmus()), test_name);

} // namespace
} // namespace flm::protocol
