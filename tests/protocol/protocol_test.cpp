// The protocol suite: one parameterised set of checks run over every FMU the build makes,
// on the real unzipped artifact.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#ifndef _WIN32 // the Windows build (tests/dist, under wine) has no libxml2 and no POSIX descriptors
#include <fcntl.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/xmlschemas.h>
#endif

#include "call_sequence_table.hpp"
#include "fmu_harness.hpp"
#include "fmu_state_bytes.hpp"

namespace flm::protocol {
namespace {

using results = std::vector<double>;

class protocol : public ::testing::TestWithParam<fmu_under_test> {
protected:
    loaded_fmu& fmu() { return load(GetParam()); }
    const api& f() { return fmu().fmi(); }
    const description& md() { return fmu().md(); }

    /// Thread-safe: instances_side_by_side_and_in_threads instantiates from two threads at once.
    fmi2Component instantiate(log_sink& sink, const char* name = "under_test") {
        const fmi2CallbackFunctions* cb = nullptr;
        {
            const std::lock_guard lock(cbs_mutex_);
            cbs_.push_back(std::make_unique<fmi2CallbackFunctions>(callbacks(&sink)));
            cb = cbs_.back().get();
        }
        const std::string uri = fmu().resource_uri();
        return f().Instantiate(name, fmi2CoSimulation, md().guid.c_str(), uri.c_str(), cb, fmi2False,
                               fmi2False);
    }

    /// Brings a fresh instance into `s`; returns the current communication point.
    double drive(fmi2Component c, fmu_state s) {
        const double h = md().default_step;
        if (s == fmu_state::instantiated)
            return 0.0;
        EXPECT_EQ(f().SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
        EXPECT_EQ(f().EnterInitializationMode(c), fmi2OK);
        if (s == fmu_state::initialization_mode)
            return 0.0;
        EXPECT_EQ(f().ExitInitializationMode(c), fmi2OK);
        if (s == fmu_state::step_complete)
            return 0.0;
        if (s == fmu_state::terminated) {
            EXPECT_EQ(f().DoStep(c, 0.0, h, fmi2True), fmi2OK);
            EXPECT_EQ(f().Terminate(c), fmi2OK);
            return h;
        }
        EXPECT_EQ(f().DoStep(c, 0.0, -1.0, fmi2True), fmi2Error); // into the Error state
        return 0.0;
    }

    std::vector<const scalar*> of(const std::string& type, const std::string& causality = "") {
        std::vector<const scalar*> out;
        for (const auto& v : md().variables) {
            if (v.type == type && (causality.empty() || v.causality == causality))
                out.push_back(&v);
        }
        return out;
    }

    /// A Real variable settable in every state that allows fmi2SetReal: an input, else a tunable parameter.
    const scalar* settable_real() {
        for (const auto& v : md().variables) {
            if (v.type == "Real" && v.causality == "input")
                return &v;
        }
        for (const auto& v : md().variables) {
            if (v.type == "Real" && v.causality == "parameter" && v.variability == "tunable")
                return &v;
        }
        return nullptr;
    }

    void apply_hints(fmi2Component c, bool parameters, bool inputs) {
        for (const auto& [name, value] : GetParam().hints) {
            const scalar* v = md().find(name);
            ASSERT_NE(v, nullptr) << "PROTOCOL hint names unknown variable " << name;
            const bool is_param = v->causality == "parameter";
            if ((is_param && !parameters) || (!is_param && !inputs))
                continue;
            const double x = parse_double(value);
            ASSERT_EQ(f().SetReal(c, &v->vr, 1, &x), fmi2OK) << name;
        }
    }

    /// Every Real output after each of `steps` steps.
    results run(fmi2Component c, int steps, double t0 = 0.0) {
        results r;
        const double h = md().default_step;
        const auto outs = of("Real", "output");
        for (int k = 0; k < steps; ++k) {
            EXPECT_EQ(f().DoStep(c, t0 + k * h, h, fmi2True), fmi2OK);
            for (const auto* o : outs) {
                double x = 0.0;
                EXPECT_EQ(f().GetReal(c, &o->vr, 1, &x), fmi2OK);
                r.push_back(x);
            }
        }
        return r;
    }

    results run_alone(bool with_parameter_hints, int steps) {
        log_sink sink;
        fmi2Component c = instantiate(sink);
        EXPECT_NE(c, nullptr);
        EXPECT_EQ(f().SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
        EXPECT_EQ(f().EnterInitializationMode(c), fmi2OK);
        apply_hints(c, with_parameter_hints, true);
        EXPECT_EQ(f().ExitInitializationMode(c), fmi2OK);
        results r = run(c, steps);
        f().FreeInstance(c);
        return r;
    }

    std::mutex cbs_mutex_;
    std::vector<std::unique_ptr<fmi2CallbackFunctions>> cbs_; ///< kept alive until the test ends
};

// ---- the call-sequence table --------------------------------------------------------------

struct call_context {
    const api& f;
    const description& md;
    fmi2Component c;
    double t;
    const scalar* settable;
};

using call = std::function<fmi2Status(call_context&)>;

const scalar* first_of(const description& md, const std::string& type) {
    for (const auto& v : md.variables) {
        if (v.type == type)
            return &v;
    }
    return nullptr;
}

std::vector<std::pair<std::string, call>> calls() {
    return {
        {"fmi2SetDebugLogging",
         [](call_context& x) {
             return x.f.SetDebugLogging(x.c, fmi2True, 0, nullptr);
         }},
        {"fmi2SetupExperiment",
         [](call_context& x) {
             return x.f.SetupExperiment(x.c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
         }},
        {"fmi2EnterInitializationMode",
         [](call_context& x) {
             return x.f.EnterInitializationMode(x.c);
         }},
        {"fmi2ExitInitializationMode",
         [](call_context& x) {
             return x.f.ExitInitializationMode(x.c);
         }},
        {"fmi2Terminate",
         [](call_context& x) {
             return x.f.Terminate(x.c);
         }},
        {"fmi2Reset",
         [](call_context& x) {
             return x.f.Reset(x.c);
         }},
        {"fmi2GetReal",
         [](call_context& x) {
             const scalar* v = first_of(x.md, "Real");
             fmi2ValueReference vr = v ? v->vr : 0;
             fmi2Real out = 0;
             return x.f.GetReal(x.c, &vr, v ? 1 : 0, &out);
         }},
        {"fmi2GetInteger",
         [](call_context& x) {
             const scalar* v = first_of(x.md, "Integer");
             fmi2ValueReference vr = v ? v->vr : 0;
             fmi2Integer out = 0;
             return x.f.GetInteger(x.c, &vr, v ? 1 : 0, &out);
         }},
        {"fmi2GetBoolean",
         [](call_context& x) {
             const scalar* v = first_of(x.md, "Boolean");
             fmi2ValueReference vr = v ? v->vr : 0;
             fmi2Boolean out = 0;
             return x.f.GetBoolean(x.c, &vr, v ? 1 : 0, &out);
         }},
        {"fmi2GetString",
         [](call_context& x) {
             const scalar* v = first_of(x.md, "String");
             fmi2ValueReference vr = v ? v->vr : 0;
             fmi2String out = nullptr;
             return x.f.GetString(x.c, &vr, v ? 1 : 0, &out);
         }},
        {"fmi2SetReal",
         [](call_context& x) {
             fmi2ValueReference vr = x.settable ? x.settable->vr : 0;
             const fmi2Real v = x.settable && x.settable->start ? parse_double(*x.settable->start) : 0.0;
             return x.f.SetReal(x.c, &vr, x.settable ? 1 : 0, &v);
         }},
        {"fmi2SetInteger",
         [](call_context& x) {
             fmi2ValueReference vr = 0;
             fmi2Integer v = 0;
             return x.f.SetInteger(x.c, &vr, 0, &v);
         }},
        {"fmi2SetBoolean",
         [](call_context& x) {
             fmi2ValueReference vr = 0;
             fmi2Boolean v = 0;
             return x.f.SetBoolean(x.c, &vr, 0, &v);
         }},
        {"fmi2SetString",
         [](call_context& x) {
             fmi2ValueReference vr = 0;
             fmi2String v = "";
             return x.f.SetString(x.c, &vr, 0, &v);
         }},
        {"fmi2GetFMUstate",
         [](call_context& x) {
             fmi2FMUstate s = nullptr;
             const fmi2Status st = x.f.GetFMUstate(x.c, &s);
             if (s)
                 x.f.FreeFMUstate(x.c, &s);
             return st;
         }},
        {"fmi2SetFMUstate",
         [](call_context& x) {
             fmi2FMUstate s = nullptr;
             if (x.f.GetFMUstate(x.c, &s) != fmi2OK)
                 return fmi2Error;
             const fmi2Status st = x.f.SetFMUstate(x.c, s);
             x.f.FreeFMUstate(x.c, &s);
             return st;
         }},
        {"fmi2FreeFMUstate",
         [](call_context& x) {
             fmi2FMUstate s = nullptr;
             return x.f.FreeFMUstate(x.c, &s);
         }},
        {"fmi2SerializedFMUstateSize",
         [](call_context& x) {
             fmi2FMUstate s = nullptr;
             if (x.f.GetFMUstate(x.c, &s) != fmi2OK)
                 return fmi2Error;
             size_t n = 0;
             const fmi2Status st = x.f.SerializedFMUstateSize(x.c, s, &n);
             x.f.FreeFMUstate(x.c, &s);
             return st;
         }},
        {"fmi2SerializeFMUstate",
         [](call_context& x) {
             fmi2FMUstate s = nullptr;
             if (x.f.GetFMUstate(x.c, &s) != fmi2OK)
                 return fmi2Error;
             size_t n = 0;
             fmi2Status st = x.f.SerializedFMUstateSize(x.c, s, &n);
             std::vector<fmi2Byte> bytes(n);
             if (st == fmi2OK)
                 st = x.f.SerializeFMUstate(x.c, s, bytes.data(), n);
             x.f.FreeFMUstate(x.c, &s);
             return st;
         }},
        {"fmi2DeSerializeFMUstate",
         [](call_context& x) {
             fmi2FMUstate s = nullptr;
             if (x.f.GetFMUstate(x.c, &s) != fmi2OK)
                 return fmi2Error;
             size_t n = 0;
             std::vector<fmi2Byte> bytes;
             fmi2Status st = x.f.SerializedFMUstateSize(x.c, s, &n);
             bytes.resize(n);
             if (st == fmi2OK)
                 st = x.f.SerializeFMUstate(x.c, s, bytes.data(), n);
             fmi2FMUstate back = nullptr;
             if (st == fmi2OK)
                 st = x.f.DeSerializeFMUstate(x.c, bytes.data(), n, &back);
             if (back)
                 x.f.FreeFMUstate(x.c, &back);
             x.f.FreeFMUstate(x.c, &s);
             return st;
         }},
        {"fmi2GetDirectionalDerivative",
         [](call_context& x) {
             const scalar* v = first_of(x.md, "Real");
             fmi2ValueReference vr = v ? v->vr : 0;
             fmi2Real seed = 1.0, out = 0.0;
             return x.f.GetDirectionalDerivative(x.c, &vr, 1, &vr, 1, &seed, &out);
         }},
        {"fmi2SetRealInputDerivatives",
         [](call_context& x) {
             fmi2ValueReference vr = x.settable ? x.settable->vr : 0;
             fmi2Integer order = 1;
             fmi2Real d = 0.0;
             return x.f.SetRealInputDerivatives(x.c, &vr, 1, &order, &d);
         }},
        {"fmi2GetRealOutputDerivatives",
         [](call_context& x) {
             const scalar* v = first_of(x.md, "Real");
             fmi2ValueReference vr = v ? v->vr : 0;
             fmi2Integer order = 1;
             fmi2Real d = 0.0;
             return x.f.GetRealOutputDerivatives(x.c, &vr, 1, &order, &d);
         }},
        {"fmi2DoStep",
         [](call_context& x) {
             return x.f.DoStep(x.c, x.t, x.md.default_step, fmi2True);
         }},
        {"fmi2CancelStep",
         [](call_context& x) {
             return x.f.CancelStep(x.c);
         }},
        {"fmi2GetStatus",
         [](call_context& x) {
             fmi2Status s = fmi2OK;
             return x.f.GetStatus(x.c, fmi2DoStepStatus, &s);
         }},
        {"fmi2GetRealStatus",
         [](call_context& x) {
             fmi2Real v = 0;
             return x.f.GetRealStatus(x.c, fmi2LastSuccessfulTime, &v);
         }},
        {"fmi2GetIntegerStatus",
         [](call_context& x) {
             fmi2Integer v = 0;
             return x.f.GetIntegerStatus(x.c, fmi2DoStepStatus, &v);
         }},
        {"fmi2GetBooleanStatus",
         [](call_context& x) {
             fmi2Boolean v = 0;
             return x.f.GetBooleanStatus(x.c, fmi2Terminated, &v);
         }},
        {"fmi2GetStringStatus",
         [](call_context& x) {
             fmi2String v = nullptr;
             return x.f.GetStringStatus(x.c, fmi2PendingStatus, &v);
         }},
    };
}

/// Where the FMU's declared capabilities make a function unavailable, fmi2Error is right in every state.
std::set<fmu_state> expected_ok(const std::string& fn, const description& md) {
    auto allowed = standard_allows(fn);
    const bool state_fn = fn.find("FMUstate") != std::string::npos;
    const bool serial_fn = fn.find("erialize") != std::string::npos;
    if ((state_fn && !md.capability("canGetAndSetFMUstate")) ||
        (serial_fn && !md.capability("canSerializeFMUstate")))
        return {};
    if (fn == "fmi2GetDirectionalDerivative" && !md.capability("providesDirectionalDerivative"))
        return {};
    if (fn == "fmi2SetRealInputDerivatives" && !md.capability("canInterpolateInputs"))
        return {};
    if (fn == "fmi2GetRealOutputDerivatives") {
        const auto it = md.cosim.find("maxOutputDerivativeOrder");
        if (it == md.cosim.end() || it->second == "0")
            return {};
    }
    // No integer or string status kinds exist for synchronous FMUs (FMI 2.0 section 4.2.3).
    if (fn == "fmi2GetIntegerStatus" || fn == "fmi2GetStringStatus")
        return {};
    return allowed;
}

TEST_P(protocol, call_sequence_table) {
    int cases = 0, rows_run = 0;
    const auto table = calls();
    for (const auto& [fn, body] : table) {
        const auto ok_states = expected_ok(fn, md());
        bool whole_row = true;
        for (const fmu_state s : all_tested) {
            SCOPED_TRACE(fn + " in " + name_of(s));
            if ((fn == "fmi2SetReal" || fn == "fmi2SetRealInputDerivatives") && settable_real() == nullptr &&
                ok_states.count(s) != 0) {
                whole_row = false;
                continue; // nothing settable in every state: the case does not apply
            }
            log_sink sink;
            fmi2Component c = instantiate(sink);
            ASSERT_NE(c, nullptr);
            const double t = drive(c, s);
            sink.clear();
            call_context x{f(), md(), c, t, settable_real()};
            const fmi2Status st = body(x);
            if (ok_states.count(s) != 0) {
                EXPECT_EQ(st, fmi2OK);
            } else {
                EXPECT_EQ(st, fmi2Error);
                EXPECT_TRUE(sink.has_error_mentioning(fn)) << "no logged error naming " << fn;
            }
            f().FreeInstance(c);
            ++cases;
        }
        rows_run += whole_row ? 1 : 0;
    }
    RecordProperty("cases", cases);
    std::printf("call-sequence table of %s: %d / %zu rows run whole, %d / %zu cases\n", GetParam().id.c_str(),
                rows_run, table.size(), cases, table.size() * all_tested.size());
    EXPECT_GE(cases, 140);
}

// ---- sequences and arguments -----------------------------------------------------------------

TEST_P(protocol, normal_sequence) {
    log_sink sink;
    fmi2Component c = instantiate(sink);
    ASSERT_NE(c, nullptr);
    EXPECT_STREQ(f().GetTypesPlatform(), "default");
    EXPECT_STREQ(f().GetVersion(), "2.0");
    ASSERT_EQ(f().SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, md().default_stop), fmi2OK);
    ASSERT_EQ(f().EnterInitializationMode(c), fmi2OK);
    apply_hints(c, true, true);
    ASSERT_EQ(f().ExitInitializationMode(c), fmi2OK);
    const results r = run(c, 20);
    for (const double x : r)
        EXPECT_TRUE(std::isfinite(x));
    fmi2Real last = -1.0;
    EXPECT_EQ(f().GetRealStatus(c, fmi2LastSuccessfulTime, &last), fmi2OK);
    EXPECT_NEAR(last, 20 * md().default_step, 1e-12);
    fmi2Boolean terminated = fmi2True;
    EXPECT_EQ(f().GetBooleanStatus(c, fmi2Terminated, &terminated), fmi2OK);
    EXPECT_EQ(terminated, fmi2False);
    EXPECT_EQ(f().Terminate(c), fmi2OK);
    f().FreeInstance(c);
    for (const auto& rec : sink.records)
        EXPECT_LT(rec.status, fmi2Error) << rec.message;
}

TEST_P(protocol, null_and_foreign_components_are_refused) {
    alignas(16) unsigned char foreign[256] = {};
    for (fmi2Component c : {static_cast<fmi2Component>(nullptr), static_cast<fmi2Component>(foreign)}) {
        fmi2ValueReference vr = 0;
        fmi2Real x = 0;
        EXPECT_EQ(f().SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2Error);
        EXPECT_EQ(f().EnterInitializationMode(c), fmi2Error);
        EXPECT_EQ(f().ExitInitializationMode(c), fmi2Error);
        EXPECT_EQ(f().GetReal(c, &vr, 1, &x), fmi2Error);
        EXPECT_EQ(f().SetReal(c, &vr, 1, &x), fmi2Error);
        EXPECT_EQ(f().DoStep(c, 0, 1e-3, fmi2True), fmi2Error);
        EXPECT_EQ(f().Terminate(c), fmi2Error);
        EXPECT_EQ(f().Reset(c), fmi2Error);
        EXPECT_EQ(f().SetDebugLogging(c, fmi2True, 0, nullptr), fmi2Error);
        fmi2FMUstate s = nullptr;
        EXPECT_EQ(f().GetFMUstate(c, &s), fmi2Error);
        f().FreeInstance(c); // a no-op, never a crash
    }
}

TEST_P(protocol, instantiate_checks_its_arguments) {
    log_sink sink;
    fmi2CallbackFunctions cb = callbacks(&sink);
    const std::string g = md().guid;
    EXPECT_EQ(f().Instantiate("x", fmi2CoSimulation, g.c_str(), nullptr, nullptr, fmi2False, fmi2False),
              nullptr);
    fmi2CallbackFunctions no_logger{nullptr, nullptr, nullptr, nullptr, nullptr};
    EXPECT_EQ(f().Instantiate("x", fmi2CoSimulation, g.c_str(), nullptr, &no_logger, fmi2False, fmi2False),
              nullptr);
    EXPECT_EQ(f().Instantiate("x", fmi2ModelExchange, g.c_str(), nullptr, &cb, fmi2False, fmi2False),
              nullptr);
    EXPECT_TRUE(sink.has_error_mentioning("co-simulation"));
    EXPECT_EQ(f().Instantiate("x", fmi2CoSimulation, "{wrong}", nullptr, &cb, fmi2False, fmi2False), nullptr);
    EXPECT_TRUE(sink.has_error_mentioning("GUID"));
    EXPECT_EQ(f().Instantiate("x", fmi2CoSimulation, nullptr, nullptr, &cb, fmi2False, fmi2False), nullptr);
    EXPECT_EQ(f().Instantiate("", fmi2CoSimulation, g.c_str(), nullptr, &cb, fmi2False, fmi2False), nullptr);
    EXPECT_EQ(f().Instantiate(nullptr, fmi2CoSimulation, g.c_str(), nullptr, &cb, fmi2False, fmi2False),
              nullptr);
    for (const char* uri : {static_cast<const char*>(nullptr), "file:///tmp/res%20dir/", "file:/tmp"}) {
        fmi2Component c = f().Instantiate("ok", fmi2CoSimulation, g.c_str(), uri, &cb, fmi2True, fmi2True);
        EXPECT_NE(c, nullptr) << (uri ? uri : "NULL");
        f().FreeInstance(c);
    }
}

TEST_P(protocol, unknown_value_reference_is_an_error) {
    log_sink sink;
    fmi2Component c = instantiate(sink);
    drive(c, fmu_state::step_complete);
    const fmi2ValueReference vr = 987654;
    fmi2Real x = 0;
    EXPECT_EQ(f().GetReal(c, &vr, 1, &x), fmi2Error);
    EXPECT_TRUE(sink.has_error_mentioning("987654"));
    f().FreeInstance(c);
}

TEST_P(protocol, null_arrays_are_errors) {
    log_sink sink;
    fmi2Component c = instantiate(sink);
    drive(c, fmu_state::step_complete);
    EXPECT_EQ(f().GetReal(c, nullptr, 1, nullptr), fmi2Error);
    EXPECT_TRUE(sink.has_error_mentioning("NULL"));
    f().FreeInstance(c);
}

TEST_P(protocol, non_finite_values_are_refused) {
    const scalar* v = settable_real();
    if (v == nullptr)
        GTEST_SKIP() << "no Real input or tunable parameter";
    for (const double bad :
         {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        log_sink sink;
        fmi2Component c = instantiate(sink);
        drive(c, fmu_state::step_complete);
        EXPECT_EQ(f().SetReal(c, &v->vr, 1, &bad), fmi2Error);
        EXPECT_TRUE(sink.has_error_mentioning(v->name));
        f().FreeInstance(c);
    }
}

TEST_P(protocol, outputs_and_calculated_parameters_cannot_be_set) {
    for (const auto& v : md().variables) {
        if (v.type != "Real" || (v.causality != "output" && v.causality != "calculatedParameter"))
            continue;
        log_sink sink;
        fmi2Component c = instantiate(sink);
        drive(c, fmu_state::initialization_mode);
        const double x = 1.0;
        EXPECT_EQ(f().SetReal(c, &v.vr, 1, &x), fmi2Error) << v.name;
        EXPECT_TRUE(sink.has_error_mentioning(v.name));
        f().FreeInstance(c);
    }
}

TEST_P(protocol, fixed_parameters_cannot_be_set_after_initialisation) {
    for (const auto& v : md().variables) {
        if (v.type != "Real" || v.causality != "parameter" || v.variability != "fixed")
            continue;
        log_sink sink;
        fmi2Component c = instantiate(sink);
        drive(c, fmu_state::step_complete);
        const double x = v.start ? parse_double(*v.start) : 0.0;
        EXPECT_EQ(f().SetReal(c, &v.vr, 1, &x), fmi2Error) << v.name;
        f().FreeInstance(c);
        return; // one is enough: the rule is the framework's, not the variable's
    }
}

TEST_P(protocol, bad_steps_are_refused) {
    const double h = md().default_step;
    struct bad_step {
        double t, h;
        const char* what;
    };
    for (const bad_step b : {bad_step{0.0, 0.0, "zero step"}, bad_step{0.0, -h, "negative step"},
                             bad_step{0.5, h, "wrong communication point"},
                             bad_step{std::numeric_limits<double>::quiet_NaN(), h, "NaN time"},
                             bad_step{0.0, std::numeric_limits<double>::infinity(), "infinite step"}}) {
        log_sink sink;
        fmi2Component c = instantiate(sink);
        drive(c, fmu_state::step_complete);
        EXPECT_EQ(f().DoStep(c, b.t, b.h, fmi2True), fmi2Error) << b.what;
        EXPECT_TRUE(sink.has_error_mentioning("fmi2DoStep")) << b.what;
        f().FreeInstance(c);
    }
}

TEST_P(protocol, communication_point_within_tolerance_is_accepted) {
    log_sink sink;
    fmi2Component c = instantiate(sink);
    drive(c, fmu_state::step_complete);
    const double h = md().default_step;
    EXPECT_EQ(f().DoStep(c, 0.0, h, fmi2True), fmi2OK);
    EXPECT_EQ(f().DoStep(c, h * (1 + 1e-12), h, fmi2True), fmi2OK);
    f().FreeInstance(c);
}

TEST_P(protocol, stop_time_is_enforced) {
    log_sink sink;
    fmi2Component c = instantiate(sink);
    const double h = md().default_step;
    ASSERT_EQ(f().SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, 1.5 * h), fmi2OK);
    ASSERT_EQ(f().EnterInitializationMode(c), fmi2OK);
    ASSERT_EQ(f().ExitInitializationMode(c), fmi2OK);
    EXPECT_EQ(f().DoStep(c, 0.0, h, fmi2True), fmi2OK);
    EXPECT_EQ(f().DoStep(c, h, h, fmi2True), fmi2Error);
    EXPECT_TRUE(sink.has_error_mentioning("stopTime"));
    f().FreeInstance(c);
}

TEST_P(protocol, getters_in_instantiated_are_errors) {
    for (const auto& v : md().variables) {
        log_sink sink;
        fmi2Component c = instantiate(sink);
        fmi2Status st = fmi2OK;
        if (v.type == "Real") {
            fmi2Real x;
            st = f().GetReal(c, &v.vr, 1, &x);
        } else if (v.type == "Integer") {
            fmi2Integer x;
            st = f().GetInteger(c, &v.vr, 1, &x);
        } else if (v.type == "Boolean") {
            fmi2Boolean x;
            st = f().GetBoolean(c, &v.vr, 1, &x);
        } else {
            fmi2String x;
            st = f().GetString(c, &v.vr, 1, &x);
        }
        EXPECT_EQ(st, fmi2Error) << v.name;
        f().FreeInstance(c);
    }
}

void expect_start_values(const api& fa, const description& d, fmi2Component c) {
    for (const auto& v : d.variables) {
        if (!v.start)
            continue;
        SCOPED_TRACE(v.name);
        if (v.type == "Real") {
            fmi2Real x = 0;
            ASSERT_EQ(fa.GetReal(c, &v.vr, 1, &x), fmi2OK);
            EXPECT_EQ(x, parse_double(*v.start)); // exact: the XML prints round-trip digits
        } else if (v.type == "Integer") {
            fmi2Integer x = 0;
            ASSERT_EQ(fa.GetInteger(c, &v.vr, 1, &x), fmi2OK);
            EXPECT_EQ(x, std::stoi(*v.start));
        } else if (v.type == "Boolean") {
            fmi2Boolean x = 0;
            ASSERT_EQ(fa.GetBoolean(c, &v.vr, 1, &x), fmi2OK);
            EXPECT_EQ(x, *v.start == "true" || *v.start == "1" ? fmi2True : fmi2False);
        } else {
            fmi2String x = nullptr;
            ASSERT_EQ(fa.GetString(c, &v.vr, 1, &x), fmi2OK);
            EXPECT_STREQ(x, v.start->c_str());
        }
    }
}

TEST_P(protocol, start_values_equal_the_xml) {
    log_sink sink;
    fmi2Component c = instantiate(sink);
    drive(c, fmu_state::initialization_mode);
    expect_start_values(f(), md(), c);
    f().FreeInstance(c);
}

TEST_P(protocol, reset_restores_start_values) {
    log_sink sink;
    fmi2Component c = instantiate(sink);
    drive(c, fmu_state::initialization_mode);
    apply_hints(c, true, true);
    ASSERT_EQ(f().ExitInitializationMode(c), fmi2OK);
    run(c, 5);
    ASSERT_EQ(f().Reset(c), fmi2OK);
    drive(c, fmu_state::initialization_mode);
    expect_start_values(f(), md(), c);
    f().FreeInstance(c);
}

TEST_P(protocol, instances_side_by_side_and_in_threads) {
    constexpr int steps = 40;
    const results a_alone = run_alone(false, steps);
    const results b_alone = run_alone(true, steps);
    bool any_param_hint = false;
    for (const auto& [name, value] : GetParam().hints) {
        const scalar* v = md().find(name);
        any_param_hint = any_param_hint || (v && v->causality == "parameter");
    }
    if (any_param_hint) {
        EXPECT_NE(a_alone, b_alone) << "the parameter hint should change the trajectory";
    }

    // Interleaved in one thread.
    log_sink sa, sb;
    fmi2Component a = instantiate(sa, "a");
    fmi2Component b = instantiate(sb, "b");
    for (auto [c, hints] : {std::pair{a, false}, std::pair{b, true}}) {
        ASSERT_EQ(f().SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
        ASSERT_EQ(f().EnterInitializationMode(c), fmi2OK);
        apply_hints(c, hints, true);
        ASSERT_EQ(f().ExitInitializationMode(c), fmi2OK);
    }
    results ra, rb;
    const double h = md().default_step;
    for (int k = 0; k < steps; ++k) {
        for (auto [c, r] : {std::pair{a, &ra}, std::pair{b, &rb}}) {
            ASSERT_EQ(f().DoStep(c, k * h, h, fmi2True), fmi2OK);
            for (const auto* o : of("Real", "output")) {
                double x = 0;
                f().GetReal(c, &o->vr, 1, &x);
                r->push_back(x);
            }
        }
    }
    f().FreeInstance(a);
    f().FreeInstance(b);
    EXPECT_EQ(ra, a_alone);
    EXPECT_EQ(rb, b_alone);

    // And in two threads.
    results ta, tb;
    std::thread t1([&] { ta = run_alone(false, steps); });
    std::thread t2([&] { tb = run_alone(true, steps); });
    t1.join();
    t2.join();
    EXPECT_EQ(ta, a_alone);
    EXPECT_EQ(tb, b_alone);
}

TEST_P(protocol, fmu_state_contract) {
    if (!md().capability("canGetAndSetFMUstate"))
        GTEST_SKIP() << "canGetAndSetFMUstate is false";
    constexpr int before = 7, after = 25;
    const double h = md().default_step;
    log_sink sink;
    fmi2Component c = instantiate(sink);
    drive(c, fmu_state::initialization_mode);
    apply_hints(c, true, true);
    ASSERT_EQ(f().ExitInitializationMode(c), fmi2OK);
    run(c, before);
    fmi2FMUstate s = nullptr;
    ASSERT_EQ(f().GetFMUstate(c, &s), fmi2OK);
    const results r1 = run(c, after, before * h);
    ASSERT_EQ(f().SetFMUstate(c, s), fmi2OK);
    const results r2 = run(c, after, before * h);
    EXPECT_EQ(r1, r2) << "continuation after a restore must be bit-identical to the one after the save";

    if (md().capability("canSerializeFMUstate")) {
        size_t n = 0;
        ASSERT_EQ(f().SerializedFMUstateSize(c, s, &n), fmi2OK);
        std::vector<fmi2Byte> bytes(n);
        ASSERT_EQ(f().SerializeFMUstate(c, s, bytes.data(), n), fmi2OK);
        log_sink sink2;
        fmi2Component fresh = instantiate(sink2, "fresh");
        fmi2FMUstate s2 = nullptr;
        ASSERT_EQ(f().DeSerializeFMUstate(fresh, bytes.data(), n, &s2), fmi2OK);
        ASSERT_EQ(f().SetFMUstate(fresh, s2), fmi2OK);
        const results r3 = run(fresh, after, before * h);
        EXPECT_EQ(r1, r3) << "continuation after deserialising into a fresh instance must be bit-identical";
        f().FreeFMUstate(fresh, &s2);
        f().FreeInstance(fresh);
    }
    ASSERT_EQ(f().FreeFMUstate(c, &s), fmi2OK);
    EXPECT_EQ(s, nullptr);
    f().FreeInstance(c);
}

TEST_P(protocol, corrupted_serialized_state_is_refused) {
    if (!md().capability("canSerializeFMUstate"))
        GTEST_SKIP() << "canSerializeFMUstate is false";
    log_sink sink;
    fmi2Component c = instantiate(sink);
    drive(c, fmu_state::step_complete);
    run(c, 3);
    fmi2FMUstate s = nullptr;
    ASSERT_EQ(f().GetFMUstate(c, &s), fmi2OK);
    size_t n = 0;
    ASSERT_EQ(f().SerializedFMUstateSize(c, s, &n), fmi2OK);
    std::vector<fmi2Byte> good(n);
    ASSERT_EQ(f().SerializeFMUstate(c, s, good.data(), n), fmi2OK);
    f().FreeFMUstate(c, &s);
    f().FreeInstance(c);

    auto refused = [&](std::vector<fmi2Byte> bytes, const char* what) {
        log_sink sk;
        fmi2Component x = instantiate(sk, "victim");
        fmi2FMUstate st = nullptr;
        EXPECT_EQ(f().DeSerializeFMUstate(x, bytes.data(), bytes.size(), &st), fmi2Error) << what;
        EXPECT_EQ(st, nullptr) << what;
        f().FreeInstance(x);
    };
    refused(std::vector<fmi2Byte>(good.begin(), good.begin() + static_cast<long>(n / 2)), "truncated");
    refused({}, "empty");
    auto bad_magic = good;
    bad_magic[0] = static_cast<fmi2Byte>(bad_magic[0] ^ 0x5a);
    refused(bad_magic, "magic");
    auto bad_version = good;
    bad_version[8] = static_cast<fmi2Byte>(bad_version[8] + 1);
    refused(bad_version, "version");
    auto bad_guid = good;
    bad_guid[21] = static_cast<fmi2Byte>(bad_guid[21] ^ 0x01);
    refused(bad_guid, "guid");
    auto trailing = good;
    trailing.push_back(0);
    refused(trailing, "trailing byte");

    // Every single-byte corruption of the payload: an error or a usable state, never a crash.
    const std::size_t header = 8 + 4 + 8 + md().guid.size() + 8;
    for (std::size_t i = header; i < n; i += 3) {
        auto bytes = good;
        bytes[i] = static_cast<fmi2Byte>(~bytes[i]);
        log_sink sk;
        fmi2Component x = instantiate(sk, "victim");
        fmi2FMUstate st = nullptr;
        if (f().DeSerializeFMUstate(x, bytes.data(), bytes.size(), &st) == fmi2OK) {
            const fmi2Status set = f().SetFMUstate(x, st);
            EXPECT_TRUE(set == fmi2OK || set == fmi2Error);
            f().FreeFMUstate(x, &st);
        }
        f().FreeInstance(x);
    }
}

// The FMU-state restore follows the setters' rules: a payload with a valid header that puts a
// non-finite or out-of-range value into any variable is refused (by fmi2DeSerializeFMUstate or,
// at the latest, by fmi2SetFMUstate), the error names the variable, and the instance keeps its
// values. (A crafted state once set V_max, J_link or disturbance_time of the plant to NaN and the
// following steps returned fmi2OK.)
TEST_P(protocol, restored_values_follow_the_setters_rules) {
    if (!md().capability("canSerializeFMUstate"))
        GTEST_SKIP() << "canSerializeFMUstate is false";
    log_sink sink;
    fmi2Component c = instantiate(sink);
    drive(c, fmu_state::initialization_mode);
    apply_hints(c, true, true);
    ASSERT_EQ(f().ExitInitializationMode(c), fmi2OK);
    run(c, 3);
    fmi2FMUstate s = nullptr;
    ASSERT_EQ(f().GetFMUstate(c, &s), fmi2OK);
    size_t n = 0;
    ASSERT_EQ(f().SerializedFMUstateSize(c, s, &n), fmi2OK);
    std::vector<fmi2Byte> good(n);
    ASSERT_EQ(f().SerializeFMUstate(c, s, good.data(), n), fmi2OK);
    ASSERT_EQ(f().FreeFMUstate(c, &s), fmi2OK);
    const auto reals = of("Real");
    auto values = [&] {
        std::vector<double> out;
        for (const auto* v : reals) {
            double x = 0.0;
            EXPECT_EQ(f().GetReal(c, &v->vr, 1, &x), fmi2OK) << v->name;
            out.push_back(x);
        }
        return out;
    };
    const std::vector<double> before = values();

    int crafted = 0;
    auto refused = [&](const std::vector<fmi2Byte>& bytes, const std::string& name, const std::string& what) {
        SCOPED_TRACE(name + " = " + what);
        sink.clear();
        fmi2FMUstate st = nullptr;
        fmi2Status status = f().DeSerializeFMUstate(c, bytes.data(), bytes.size(), &st);
        if (status == fmi2OK) {
            status = f().SetFMUstate(c, st);
            f().FreeFMUstate(c, &st);
        }
        EXPECT_EQ(status, fmi2Error);
        EXPECT_TRUE(sink.has_error_mentioning("'" + name + "'")) << "no logged error naming " << name;
        const std::vector<double> after = values();
        EXPECT_TRUE(std::memcmp(after.data(), before.data(), after.size() * sizeof(double)) == 0)
            << "a refused restore changed the instance";
        ++crafted;
    };
    for (const auto& slot : state_slots(good, md())) {
        const scalar& v = *slot.variable;
        auto bytes = good;
        if (v.type == "Real") {
            for (const double bad :
                 {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity()}) {
                write_at(bytes, slot.offset, bad);
                refused(bytes, v.name, std::to_string(bad));
            }
        }
        if ((v.type == "Real" || v.type == "Integer") && v.min) {
            const double below = parse_double(*v.min) - 1.0;
            if (v.type == "Real")
                write_at(bytes, slot.offset, below);
            else
                write_at(bytes, slot.offset, static_cast<std::uint32_t>(static_cast<int>(below)));
            refused(bytes, v.name, "min - 1");
        }
        if ((v.type == "Real" || v.type == "Integer") && v.max) {
            const double above = parse_double(*v.max) + 1.0;
            if (v.type == "Real")
                write_at(bytes, slot.offset, above);
            else
                write_at(bytes, slot.offset, static_cast<std::uint32_t>(static_cast<int>(above)));
            refused(bytes, v.name, "max + 1");
        }
        if (v.type == "Boolean") {
            write_at(bytes, slot.offset, std::uint32_t{2});
            refused(bytes, v.name, "2");
        }
    }
    EXPECT_GT(crafted, 0);
    RecordProperty("crafted_states", crafted);
    f().FreeInstance(c);
}

// All or nothing: a state whose framework part is valid but whose model part is not (one byte
// too many) changes nothing, although its variables differ from the instance's.
TEST_P(protocol, refused_restore_changes_nothing) {
    if (!md().capability("canSerializeFMUstate"))
        GTEST_SKIP() << "canSerializeFMUstate is false";
    const scalar* v = settable_real();
    if (v == nullptr)
        GTEST_SKIP() << "no Real input or tunable parameter";
    log_sink sink;
    fmi2Component c = instantiate(sink);
    drive(c, fmu_state::step_complete);
    fmi2FMUstate s = nullptr;
    ASSERT_EQ(f().GetFMUstate(c, &s), fmi2OK);
    size_t n = 0;
    ASSERT_EQ(f().SerializedFMUstateSize(c, s, &n), fmi2OK);
    std::vector<fmi2Byte> bytes(n);
    ASSERT_EQ(f().SerializeFMUstate(c, s, bytes.data(), n), fmi2OK);
    f().FreeFMUstate(c, &s);
    for (const auto& slot : state_slots(bytes, md())) {
        if (slot.variable == v)
            write_at(bytes, slot.offset, 0.125); // a different, valid value
    }
    bytes.push_back(0);
    const std::size_t size_at = 8 + 4 + 8 + md().guid.size();
    write_at(bytes, size_at, read_u64(bytes, size_at) + 1);
    double x0 = 0.0;
    ASSERT_EQ(f().GetReal(c, &v->vr, 1, &x0), fmi2OK);
    ASSERT_NE(x0, 0.125);
    fmi2FMUstate st = nullptr;
    ASSERT_EQ(f().DeSerializeFMUstate(c, bytes.data(), bytes.size(), &st), fmi2OK);
    EXPECT_EQ(f().SetFMUstate(c, st), fmi2Error);
    EXPECT_TRUE(sink.has_error_mentioning("trailing"));
    double x1 = 0.0;
    EXPECT_EQ(f().GetReal(c, &v->vr, 1, &x1), fmi2OK);
    EXPECT_EQ(x1, x0);
    f().FreeFMUstate(c, &st);
    f().FreeInstance(c);
}

// Each FMU has its own instance tag: a component of another FMU is refused, is not freed, and
// keeps working in its own FMU. (All FMUs once shared one tag, and flm_pd's fmi2GetReal returned
// a plant's K_g as "V_m" with fmi2OK.)
TEST_P(protocol, components_of_other_fmus_are_refused) {
    const auto all = built_fmus();
    const auto other_it =
        std::find_if(all.begin(), all.end(), [&](const fmu_under_test& o) { return o.id != GetParam().id; });
    if (other_it == all.end())
        GTEST_SKIP() << "only one FMU in this build";
    loaded_fmu& other = load(*other_it);
    log_sink sink_other;
    fmi2CallbackFunctions cb = callbacks(&sink_other);
    fmi2Component foreign = other.fmi().Instantiate("foreign", fmi2CoSimulation, other.md().guid.c_str(),
                                                    nullptr, &cb, fmi2False, fmi2False);
    ASSERT_NE(foreign, nullptr);
    ASSERT_EQ(other.fmi().SetupExperiment(foreign, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    ASSERT_EQ(other.fmi().EnterInitializationMode(foreign), fmi2OK);
    ASSERT_EQ(other.fmi().ExitInitializationMode(foreign),
              fmi2OK); // getters, setters and steps allowed there

    const scalar* real = first_of(other.md(), "Real");
    ASSERT_NE(real, nullptr);
    fmi2Real x = 0.0;
    EXPECT_EQ(f().GetReal(foreign, &real->vr, 1, &x), fmi2Error);
    EXPECT_EQ(f().SetReal(foreign, &real->vr, 1, &x), fmi2Error);
    EXPECT_EQ(f().DoStep(foreign, 0.0, md().default_step, fmi2True), fmi2Error);
    fmi2FMUstate s = nullptr;
    EXPECT_EQ(f().GetFMUstate(foreign, &s), fmi2Error);
    EXPECT_EQ(f().SetDebugLogging(foreign, fmi2True, 0, nullptr), fmi2Error);
    EXPECT_EQ(f().Terminate(foreign), fmi2Error);
    EXPECT_EQ(f().Reset(foreign), fmi2Error);
    f().FreeInstance(foreign); // a no-op for a component that is not this FMU's

    EXPECT_EQ(other.fmi().GetReal(foreign, &real->vr, 1, &x), fmi2OK) << "the foreign component was damaged";
    EXPECT_EQ(other.fmi().DoStep(foreign, 0.0, other.md().default_step, fmi2True), fmi2OK);
    for (const auto& r : sink_other.records)
        EXPECT_LT(r.status, fmi2Error) << r.message;
    other.fmi().FreeInstance(foreign);
}

TEST_P(protocol, percent_in_a_message_arrives_intact) {
    log_sink sink;
    fmi2Component c = instantiate(sink);
    const fmi2String cats[] = {"%s%d%n%%x"};
    EXPECT_EQ(f().SetDebugLogging(c, fmi2True, 1, cats), fmi2Error);
    EXPECT_TRUE(sink.has_error_mentioning("%s%d%n%%x"));
    f().FreeInstance(c);
}

TEST_P(protocol, debug_logging_categories) {
    log_sink sink;
    fmi2Component c = instantiate(sink); // loggingOn = fmi2False: every category off
    const fmi2String calls_cat[] = {"logCalls"};
    ASSERT_EQ(f().SetDebugLogging(c, fmi2True, 1, calls_cat), fmi2OK);
    drive(c, fmu_state::step_complete);
    EXPECT_TRUE(sink.contains("fmi2ExitInitializationMode"));
    for (const auto& r : sink.records) {
        EXPECT_EQ(r.category, "logCalls")
            << "enabling one category must not enable the others: " << r.message;
    }
    ASSERT_EQ(f().SetDebugLogging(c, fmi2False, 1, calls_cat), fmi2OK);
    sink.clear();
    run(c, 2);
    EXPECT_TRUE(sink.records.empty());
    ASSERT_EQ(f().SetDebugLogging(c, fmi2True, 0, nullptr), fmi2OK); // all categories
    run(c, 1, 2 * md().default_step);
    EXPECT_TRUE(sink.contains("fmi2DoStep"));
    ASSERT_EQ(f().SetDebugLogging(c, fmi2False, 0, nullptr), fmi2OK);
    sink.clear();
    run(c, 1, 3 * md().default_step);
    EXPECT_TRUE(sink.records.empty());
    f().FreeInstance(c);
}

#ifndef _WIN32
TEST_P(protocol, nothing_is_written_to_stdout_or_stderr) {
    std::fflush(stdout);
    std::fflush(stderr);
    char path[] = "/tmp/flm-protocol-fd-XXXXXX";
    const int fd = mkstemp(path);
    ASSERT_GE(fd, 0);
    const int saved1 = dup(1), saved2 = dup(2);
    dup2(fd, 1);
    dup2(fd, 2);
    {
        log_sink sink;
        fmi2CallbackFunctions cb = callbacks(&sink);
        fmi2Component bad =
            f().Instantiate("x", fmi2CoSimulation, "{nope}", nullptr, &cb, fmi2True, fmi2True);
        (void)bad;
        fmi2Component c = instantiate(sink);
        const fmi2String all[] = {"logCalls"};
        f().SetDebugLogging(c, fmi2True, 1, all);
        drive(c, fmu_state::step_complete);
        run(c, 3);
        f().DoStep(c, 99.0, -1.0, fmi2True);
        f().FreeInstance(c);
    }
    std::fflush(stdout);
    std::fflush(stderr);
    dup2(saved1, 1);
    dup2(saved2, 2);
    close(saved1);
    close(saved2);
    const auto size = lseek(fd, 0, SEEK_END);
    close(fd);
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    std::remove(path);
    EXPECT_EQ(size, 0) << "the FMU wrote: " << text.str();
}

TEST_P(protocol, model_description_is_valid_against_the_xsd) {
    const std::string schema = std::string(FLM_SHARED_DIR) + "/fmi2-schema/fmi2ModelDescription.xsd";
    if (!std::filesystem::exists(schema)) {
        const char* ci = std::getenv("CI");
        if (ci && std::string(ci) == "true")
            FAIL() << "CI=true but the FMI 2.0 schema is missing: " << schema;
        GTEST_SKIP() << "no FMI 2.0 schema at " << schema << " (../shared is optional outside CI)";
    }
    xmlSchemaParserCtxtPtr pctx = xmlSchemaNewParserCtxt(schema.c_str());
    xmlSchemaPtr s = xmlSchemaParse(pctx);
    ASSERT_NE(s, nullptr);
    xmlSchemaValidCtxtPtr vctx = xmlSchemaNewValidCtxt(s);
    const std::string xml = fmu().dir() + "/modelDescription.xml";
    EXPECT_EQ(xmlSchemaValidateFile(vctx, xml.c_str(), 0), 0);
    xmlSchemaFreeValidCtxt(vctx);
    xmlSchemaFree(s);
    xmlSchemaFreeParserCtxt(pctx);
}

#endif // _WIN32

std::string test_name(const ::testing::TestParamInfo<fmu_under_test>& info) {
    return info.param.id;
}

INSTANTIATE_TEST_SUITE_P(fmus, protocol, ::testing::ValuesIn(built_fmus()), test_name);

} // namespace
} // namespace flm::protocol
