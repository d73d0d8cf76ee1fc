// The FMI 3.0 protocol suite: the checks of protocol_test, through fmi3*, over every FMI 3.0 twin
// the build makes (build/fmus/fmi3/<id>.fmu, ctest protocol.protocol3.<id>), on the real unzipped artifact.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <sstream>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <libxml/xmlschemas.h>

#include "call_sequence_table3.hpp"
#include "fmu3_harness.hpp"
#include "fmu_state_bytes.hpp"

namespace flm::protocol {
namespace {

using results = std::vector<double>;

/// fmi3DoStep's four outputs.
struct step_out {
    fmi3Boolean event_handling_needed = fmi3True;
    fmi3Boolean terminate = fmi3True;
    fmi3Boolean early_return = fmi3True;
    fmi3Float64 last_successful_time = -1.0;
};

fmi3Status do_step(const api3& f, fmi3Instance c, double t, double h, step_out* out = nullptr) {
    step_out local;
    step_out& o = out != nullptr ? *out : local;
    return f.DoStep(c, t, h, fmi3True, &o.event_handling_needed, &o.terminate, &o.early_return,
                    &o.last_successful_time);
}

const scalar* first_of(const description& md, const std::string& type) {
    for (const auto& v : md.variables) {
        if (v.type == type && v.causality != "independent")
            return &v;
    }
    return nullptr;
}

class protocol3 : public ::testing::TestWithParam<fmu_under_test> {
protected:
    loaded_fmu3& fmu() { return load3(GetParam()); }
    /// The FMI 2.0 archive of the same FMU (same binary).
    loaded_fmu& twin() {
        for (const auto& t : built_fmus()) {
            if (t.id == GetParam().id)
                return load(t);
        }
        throw std::runtime_error("no FMI 2.0 archive of " + GetParam().id);
    }
    const api3& f() { return fmu().fmi(); }
    const description& md() { return fmu().md(); }

    fmi3Instance instantiate(log_sink& sink, const char* name = "under_test") {
        const std::string res = fmu().resource_path();
        return f().InstantiateCoSimulation(name, md().guid.c_str(), res.c_str(), fmi3False, fmi3False,
                                           fmi3False, fmi3False, nullptr, 0, &sink, logger3, nullptr);
    }

    /// Brings a fresh instance into `s`; returns the current communication point.
    double drive(fmi3Instance c, fmu3_state s) {
        const double h = md().default_step;
        if (s == fmu3_state::instantiated)
            return 0.0;
        EXPECT_EQ(f().EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3OK);
        if (s == fmu3_state::initialization_mode)
            return 0.0;
        EXPECT_EQ(f().ExitInitializationMode(c), fmi3OK);
        if (s == fmu3_state::step_mode)
            return 0.0;
        if (s == fmu3_state::terminated) {
            EXPECT_EQ(do_step(f(), c, 0.0, h), fmi3OK);
            EXPECT_EQ(f().Terminate(c), fmi3OK);
            return h;
        }
        EXPECT_EQ(do_step(f(), c, 0.0, -1.0), fmi3Error); // an fmi3Error: into Terminated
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

    /// A Float64 settable in every state that allows fmi3SetFloat64: an input, else a tunable parameter.
    const scalar* settable_real() {
        for (const auto& v : md().variables) {
            if (v.type == "Float64" && v.causality == "input")
                return &v;
        }
        for (const auto& v : md().variables) {
            if (v.type == "Float64" && v.causality == "parameter" && v.variability == "tunable")
                return &v;
        }
        return nullptr;
    }

    void apply_hints(fmi3Instance c, bool parameters, bool inputs) {
        for (const auto& [name, value] : GetParam().hints) {
            const scalar* v = md().find(name);
            ASSERT_NE(v, nullptr) << "PROTOCOL hint names unknown variable " << name;
            const bool is_param = v->causality == "parameter";
            if ((is_param && !parameters) || (!is_param && !inputs))
                continue;
            const double x = parse_double(value);
            ASSERT_EQ(f().SetFloat64(c, &v->vr, 1, &x, 1), fmi3OK) << name;
        }
    }

    /// Every Float64 output after each of `steps` steps.
    results run(fmi3Instance c, int steps, double t0 = 0.0) {
        results r;
        const double h = md().default_step;
        const auto outs = of("Float64", "output");
        for (int k = 0; k < steps; ++k) {
            EXPECT_EQ(do_step(f(), c, t0 + k * h, h), fmi3OK);
            for (const auto* o : outs) {
                double x = 0.0;
                EXPECT_EQ(f().GetFloat64(c, &o->vr, 1, &x, 1), fmi3OK);
                r.push_back(x);
            }
        }
        return r;
    }

    results run_alone(bool with_parameter_hints, int steps) {
        log_sink sink;
        fmi3Instance c = instantiate(sink);
        EXPECT_NE(c, nullptr);
        EXPECT_EQ(f().EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3OK);
        apply_hints(c, with_parameter_hints, true);
        EXPECT_EQ(f().ExitInitializationMode(c), fmi3OK);
        results r = run(c, steps);
        f().FreeInstance(c);
        return r;
    }

    std::vector<fmi3Byte> serialized(fmi3Instance c) {
        fmi3FMUState s = nullptr;
        EXPECT_EQ(f().GetFMUState(c, &s), fmi3OK);
        size_t n = 0;
        EXPECT_EQ(f().SerializedFMUStateSize(c, s, &n), fmi3OK);
        std::vector<fmi3Byte> bytes(n);
        EXPECT_EQ(f().SerializeFMUState(c, s, bytes.data(), n), fmi3OK);
        EXPECT_EQ(f().FreeFMUState(c, &s), fmi3OK);
        return bytes;
    }
};

// ---- the call-sequence table --------------------------------------------------------------

struct call_context {
    const api3& f;
    const description& md;
    fmi3Instance c;
    double t;
    const scalar* settable;
};

using call = std::function<fmi3Status(call_context&)>;

/// A getter/setter pair of a type: the first variable of that type (the getter), the settable
/// Float64 or no value reference at all (the setter), so that an allowed call must succeed.
template <class T>
call getter(fmi3Status (*fmi3GetFn)(fmi3Instance, const fmi3ValueReference[], size_t, T[], size_t),
            const char* type) {
    return [fmi3GetFn, type](call_context& x) {
        const scalar* v = first_of(x.md, type);
        fmi3ValueReference vr = v ? v->vr : 0;
        T out{};
        return fmi3GetFn(x.c, &vr, v ? 1 : 0, &out, v ? 1 : 0);
    };
}
template <class T>
call no_setter(fmi3Status (*fmi3SetFn)(fmi3Instance, const fmi3ValueReference[], size_t, const T[], size_t)) {
    return [fmi3SetFn](call_context& x) {
        fmi3ValueReference vr = 0;
        T v{};
        return fmi3SetFn(x.c, &vr, 0, &v, 0);
    };
}

std::vector<std::pair<std::string, call>> calls(const api3& f) {
    std::vector<std::pair<std::string, call>> table = {
        {"fmi3SetDebugLogging",
         [](call_context& x) {
             return x.f.SetDebugLogging(x.c, fmi3True, 0, nullptr);
         }},
        {"fmi3EnterInitializationMode",
         [](call_context& x) {
             return x.f.EnterInitializationMode(x.c, fmi3False, 0.0, 0.0, fmi3False, 0.0);
         }},
        {"fmi3ExitInitializationMode",
         [](call_context& x) {
             return x.f.ExitInitializationMode(x.c);
         }},
        {"fmi3EnterEventMode",
         [](call_context& x) {
             return x.f.EnterEventMode(x.c);
         }},
        {"fmi3Terminate",
         [](call_context& x) {
             return x.f.Terminate(x.c);
         }},
        {"fmi3Reset",
         [](call_context& x) {
             return x.f.Reset(x.c);
         }},
        {"fmi3GetFloat32", getter(f.GetFloat32, "Float32")},
        {"fmi3GetFloat64", getter(f.GetFloat64, "Float64")},
        {"fmi3GetInt8", getter(f.GetInt8, "Int8")},
        {"fmi3GetUInt8", getter(f.GetUInt8, "UInt8")},
        {"fmi3GetInt16", getter(f.GetInt16, "Int16")},
        {"fmi3GetUInt16", getter(f.GetUInt16, "UInt16")},
        {"fmi3GetInt32", getter(f.GetInt32, "Int32")},
        {"fmi3GetUInt32", getter(f.GetUInt32, "UInt32")},
        {"fmi3GetInt64", getter(f.GetInt64, "Int64")},
        {"fmi3GetUInt64", getter(f.GetUInt64, "UInt64")},
        {"fmi3GetBoolean", getter(f.GetBoolean, "Boolean")},
        {"fmi3GetString", getter(f.GetString, "String")},
        {"fmi3GetBinary",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             size_t size = 0;
             fmi3Binary v = nullptr;
             return x.f.GetBinary(x.c, &vr, 0, &size, &v, 0);
         }},
        {"fmi3GetClock",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             fmi3Clock v = fmi3ClockInactive;
             return x.f.GetClock(x.c, &vr, 1, &v);
         }},
        {"fmi3SetFloat32", no_setter(f.SetFloat32)},
        {"fmi3SetFloat64",
         [](call_context& x) {
             fmi3ValueReference vr = x.settable ? x.settable->vr : 0;
             const fmi3Float64 v = x.settable && x.settable->start ? parse_double(*x.settable->start) : 0.0;
             return x.f.SetFloat64(x.c, &vr, x.settable ? 1 : 0, &v, x.settable ? 1 : 0);
         }},
        {"fmi3SetInt8", no_setter(f.SetInt8)},
        {"fmi3SetUInt8", no_setter(f.SetUInt8)},
        {"fmi3SetInt16", no_setter(f.SetInt16)},
        {"fmi3SetUInt16", no_setter(f.SetUInt16)},
        {"fmi3SetInt32", no_setter(f.SetInt32)},
        {"fmi3SetUInt32", no_setter(f.SetUInt32)},
        {"fmi3SetInt64", no_setter(f.SetInt64)},
        {"fmi3SetUInt64", no_setter(f.SetUInt64)},
        {"fmi3SetBoolean", no_setter(f.SetBoolean)},
        {"fmi3SetString", no_setter(f.SetString)},
        {"fmi3SetBinary",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             size_t size = 0;
             fmi3Binary v = nullptr;
             return x.f.SetBinary(x.c, &vr, 0, &size, &v, 0);
         }},
        {"fmi3SetClock",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             const fmi3Clock v = fmi3ClockActive;
             return x.f.SetClock(x.c, &vr, 1, &v);
         }},
        {"fmi3GetNumberOfVariableDependencies",
         [](call_context& x) {
             size_t n = 0;
             return x.f.GetNumberOfVariableDependencies(x.c, 0, &n);
         }},
        {"fmi3GetVariableDependencies",
         [](call_context& x) {
             return x.f.GetVariableDependencies(x.c, 0, nullptr, nullptr, nullptr, nullptr, 0);
         }},
        {"fmi3GetFMUState",
         [](call_context& x) {
             fmi3FMUState s = nullptr;
             const fmi3Status st = x.f.GetFMUState(x.c, &s);
             if (s)
                 x.f.FreeFMUState(x.c, &s);
             return st;
         }},
        {"fmi3SetFMUState",
         [](call_context& x) {
             fmi3FMUState s = nullptr;
             if (x.f.GetFMUState(x.c, &s) != fmi3OK)
                 return fmi3Error;
             const fmi3Status st = x.f.SetFMUState(x.c, s);
             x.f.FreeFMUState(x.c, &s);
             return st;
         }},
        {"fmi3FreeFMUState",
         [](call_context& x) {
             fmi3FMUState s = nullptr;
             return x.f.FreeFMUState(x.c, &s);
         }},
        {"fmi3SerializedFMUStateSize",
         [](call_context& x) {
             fmi3FMUState s = nullptr;
             if (x.f.GetFMUState(x.c, &s) != fmi3OK)
                 return fmi3Error;
             size_t n = 0;
             const fmi3Status st = x.f.SerializedFMUStateSize(x.c, s, &n);
             x.f.FreeFMUState(x.c, &s);
             return st;
         }},
        {"fmi3SerializeFMUState",
         [](call_context& x) {
             fmi3FMUState s = nullptr;
             if (x.f.GetFMUState(x.c, &s) != fmi3OK)
                 return fmi3Error;
             size_t n = 0;
             fmi3Status st = x.f.SerializedFMUStateSize(x.c, s, &n);
             std::vector<fmi3Byte> bytes(n);
             if (st == fmi3OK)
                 st = x.f.SerializeFMUState(x.c, s, bytes.data(), n);
             x.f.FreeFMUState(x.c, &s);
             return st;
         }},
        {"fmi3DeserializeFMUState",
         [](call_context& x) {
             fmi3FMUState s = nullptr;
             if (x.f.GetFMUState(x.c, &s) != fmi3OK)
                 return fmi3Error;
             size_t n = 0;
             std::vector<fmi3Byte> bytes;
             fmi3Status st = x.f.SerializedFMUStateSize(x.c, s, &n);
             bytes.resize(n);
             if (st == fmi3OK)
                 st = x.f.SerializeFMUState(x.c, s, bytes.data(), n);
             fmi3FMUState back = nullptr;
             if (st == fmi3OK)
                 st = x.f.DeserializeFMUState(x.c, bytes.data(), n, &back);
             if (back)
                 x.f.FreeFMUState(x.c, &back);
             x.f.FreeFMUState(x.c, &s);
             return st;
         }},
        {"fmi3GetDirectionalDerivative",
         [](call_context& x) {
             const scalar* v = first_of(x.md, "Float64");
             fmi3ValueReference vr = v ? v->vr : 0;
             fmi3Float64 seed = 1.0, out = 0.0;
             return x.f.GetDirectionalDerivative(x.c, &vr, 1, &vr, 1, &seed, 1, &out, 1);
         }},
        {"fmi3GetAdjointDerivative",
         [](call_context& x) {
             const scalar* v = first_of(x.md, "Float64");
             fmi3ValueReference vr = v ? v->vr : 0;
             fmi3Float64 seed = 1.0, out = 0.0;
             return x.f.GetAdjointDerivative(x.c, &vr, 1, &vr, 1, &seed, 1, &out, 1);
         }},
        {"fmi3EnterConfigurationMode",
         [](call_context& x) {
             return x.f.EnterConfigurationMode(x.c);
         }},
        {"fmi3ExitConfigurationMode",
         [](call_context& x) {
             return x.f.ExitConfigurationMode(x.c);
         }},
        {"fmi3GetIntervalDecimal",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             fmi3Float64 v = 0.0;
             fmi3IntervalQualifier q = fmi3IntervalNotYetKnown;
             return x.f.GetIntervalDecimal(x.c, &vr, 1, &v, &q);
         }},
        {"fmi3GetIntervalFraction",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             fmi3UInt64 counter = 0, resolution = 0;
             fmi3IntervalQualifier q = fmi3IntervalNotYetKnown;
             return x.f.GetIntervalFraction(x.c, &vr, 1, &counter, &resolution, &q);
         }},
        {"fmi3GetShiftDecimal",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             fmi3Float64 v = 0.0;
             return x.f.GetShiftDecimal(x.c, &vr, 1, &v);
         }},
        {"fmi3GetShiftFraction",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             fmi3UInt64 counter = 0, resolution = 0;
             return x.f.GetShiftFraction(x.c, &vr, 1, &counter, &resolution);
         }},
        {"fmi3SetIntervalDecimal",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             const fmi3Float64 v = 1.0;
             return x.f.SetIntervalDecimal(x.c, &vr, 1, &v);
         }},
        {"fmi3SetIntervalFraction",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             const fmi3UInt64 counter = 1, resolution = 1;
             return x.f.SetIntervalFraction(x.c, &vr, 1, &counter, &resolution);
         }},
        {"fmi3SetShiftDecimal",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             const fmi3Float64 v = 0.0;
             return x.f.SetShiftDecimal(x.c, &vr, 1, &v);
         }},
        {"fmi3SetShiftFraction",
         [](call_context& x) {
             fmi3ValueReference vr = 0;
             const fmi3UInt64 counter = 0, resolution = 1;
             return x.f.SetShiftFraction(x.c, &vr, 1, &counter, &resolution);
         }},
        {"fmi3EvaluateDiscreteStates",
         [](call_context& x) {
             return x.f.EvaluateDiscreteStates(x.c);
         }},
        {"fmi3UpdateDiscreteStates",
         [](call_context& x) {
             fmi3Boolean a = fmi3False, b = fmi3False, c = fmi3False, d = fmi3False, e = fmi3False;
             fmi3Float64 t = 0.0;
             return x.f.UpdateDiscreteStates(x.c, &a, &b, &c, &d, &e, &t);
         }},
        {"fmi3EnterStepMode",
         [](call_context& x) {
             return x.f.EnterStepMode(x.c);
         }},
        {"fmi3GetOutputDerivatives",
         [](call_context& x) {
             const scalar* v = first_of(x.md, "Float64");
             fmi3ValueReference vr = v ? v->vr : 0;
             const fmi3Int32 order = 1;
             fmi3Float64 d = 0.0;
             return x.f.GetOutputDerivatives(x.c, &vr, 1, &order, &d, 1);
         }},
        {"fmi3DoStep",
         [](call_context& x) {
             return do_step(x.f, x.c, x.t, x.md.default_step);
         }},
    };
    return table;
}

bool has_type(const description& md, const std::string& type) {
    return first_of(md, type) != nullptr;
}

/// Where the FMU's declared capabilities make a function unavailable, fmi3Error is right in every state.
std::set<fmu3_state> expected_ok3(const std::string& fn, const description& md) {
    const bool state_fn = fn.find("FMUState") != std::string::npos;
    const bool serial_fn = fn.find("erialize") != std::string::npos;
    if ((state_fn && !md.capability("canGetAndSetFMUState")) ||
        (serial_fn && !md.capability("canSerializeFMUState")))
        return {};
    if ((fn == "fmi3GetDirectionalDerivative" && !md.capability("providesDirectionalDerivatives")) ||
        (fn == "fmi3GetAdjointDerivative" && !md.capability("providesAdjointDerivatives")) ||
        (fn.find("VariableDependencies") != std::string::npos &&
         !md.capability("providesPerElementDependencies")))
        return {};
    if (fn == "fmi3GetOutputDerivatives") {
        const auto it = md.cosim.find("maxOutputDerivativeOrder");
        if (it == md.cosim.end() || it->second == "0")
            return {};
    }
    // eventModeUsed is false in every case here (the suite's instances do not use Event Mode).
    if (fn == "fmi3EnterEventMode")
        return {};
    bool structural = false;
    for (const auto& v : md.variables)
        structural = structural || v.causality == "structuralParameter";
    if (fn.find("ConfigurationMode") != std::string::npos && !structural)
        return {};
    const bool clock_fn = fn == "fmi3GetClock" || fn == "fmi3SetClock" ||
                          fn.find("Interval") != std::string::npos || fn.find("Shift") != std::string::npos;
    if (clock_fn && !has_type(md, "Clock"))
        return {};
    return standard_allows3(fn);
}

TEST_P(protocol3, call_sequence_table) {
    int cases = 0;
    for (const auto& [fn, body] : calls(f())) {
        const auto ok_states = expected_ok3(fn, md());
        for (const fmu3_state s : all_tested3) {
            SCOPED_TRACE(fn + " in " + name_of(s));
            if (fn == "fmi3SetFloat64" && settable_real() == nullptr && ok_states.count(s) != 0)
                continue; // nothing settable in every state: the case does not apply
            log_sink sink;
            fmi3Instance c = instantiate(sink);
            ASSERT_NE(c, nullptr);
            const double t = drive(c, s);
            sink.clear();
            call_context x{f(), md(), c, t, settable_real()};
            const fmi3Status st = body(x);
            if (ok_states.count(s) != 0) {
                EXPECT_EQ(st, fmi3OK);
            } else {
                EXPECT_EQ(st, fmi3Error);
                EXPECT_TRUE(sink.has_error_mentioning(fn)) << "no logged error naming " << fn;
            }
            f().FreeInstance(c);
            ++cases;
        }
    }
    RecordProperty("cases", cases);
    EXPECT_GE(cases, 290);
}

// ---- sequences and arguments -----------------------------------------------------------------

TEST_P(protocol3, normal_sequence) {
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    ASSERT_NE(c, nullptr);
    EXPECT_STREQ(f().GetVersion(), "3.0");
    ASSERT_EQ(f().EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3True, md().default_stop), fmi3OK);
    apply_hints(c, true, true);
    ASSERT_EQ(f().ExitInitializationMode(c), fmi3OK);
    const double h = md().default_step;
    step_out o;
    for (int k = 0; k < 20; ++k) {
        ASSERT_EQ(do_step(f(), c, k * h, h, &o), fmi3OK);
        EXPECT_EQ(o.event_handling_needed, fmi3False);
        EXPECT_EQ(o.terminate, fmi3False);
        EXPECT_EQ(o.early_return, fmi3False);
        EXPECT_EQ(o.last_successful_time, k * h + h); // exactly t + h: the FMU reached the end
    }
    for (const auto* v : of("Float64", "output")) {
        double x = 0.0;
        EXPECT_EQ(f().GetFloat64(c, &v->vr, 1, &x, 1), fmi3OK);
        EXPECT_TRUE(std::isfinite(x)) << v->name;
    }
    EXPECT_EQ(f().Terminate(c), fmi3OK);
    f().FreeInstance(c);
    for (const auto& rec : sink.records)
        EXPECT_LT(rec.status, fmi2Error) << rec.message;
}

TEST_P(protocol3, the_independent_variable_is_time) {
    std::vector<const scalar*> independent;
    for (const auto& v : md().variables) {
        if (v.causality == "independent")
            independent.push_back(&v);
    }
    ASSERT_EQ(independent.size(), 1U) << "FMI 3.0 requires exactly one independent variable";
    const scalar& t = *independent[0];
    EXPECT_EQ(t.type, "Float64");
    EXPECT_FALSE(t.start) << "an independent variable has no start value";
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    drive(c, fmu3_state::step_mode);
    run(c, 3);
    double now = -1.0;
    ASSERT_EQ(f().GetFloat64(c, &t.vr, 1, &now, 1), fmi3OK);
    EXPECT_EQ(now, 0.0 + md().default_step + md().default_step + md().default_step);
    EXPECT_EQ(f().SetFloat64(c, &t.vr, 1, &now, 1), fmi3Error);
    EXPECT_TRUE(sink.has_error_mentioning(t.name));
    f().FreeInstance(c);
}

TEST_P(protocol3, null_and_foreign_instances_are_refused) {
    alignas(16) unsigned char foreign[256] = {};
    // The same binary's FMI 2.0 component is foreign to the fmi3 functions, and the other way round.
    loaded_fmu& v2 = twin();
    log_sink sink2;
    fmi2CallbackFunctions cb = callbacks(&sink2);
    fmi2Component fmi2_component = v2.fmi().Instantiate("fmi2 twin", fmi2CoSimulation, v2.md().guid.c_str(),
                                                        nullptr, &cb, fmi2False, fmi2False);
    ASSERT_NE(fmi2_component, nullptr);
    for (fmi3Instance c : {static_cast<fmi3Instance>(nullptr), static_cast<fmi3Instance>(foreign),
                           static_cast<fmi3Instance>(fmi2_component)}) {
        fmi3ValueReference vr = 0;
        fmi3Float64 x = 0;
        EXPECT_EQ(f().EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0), fmi3Error);
        EXPECT_EQ(f().ExitInitializationMode(c), fmi3Error);
        EXPECT_EQ(f().GetFloat64(c, &vr, 1, &x, 1), fmi3Error);
        EXPECT_EQ(f().SetFloat64(c, &vr, 1, &x, 1), fmi3Error);
        step_out o;
        EXPECT_EQ(do_step(f(), c, 0, 1e-3, &o), fmi3Error);
        EXPECT_EQ(o.last_successful_time, -1.0) << "outputs written through a handle that is not ours";
        EXPECT_EQ(f().Terminate(c), fmi3Error);
        EXPECT_EQ(f().Reset(c), fmi3Error);
        EXPECT_EQ(f().SetDebugLogging(c, fmi3True, 0, nullptr), fmi3Error);
        fmi3FMUState s = nullptr;
        EXPECT_EQ(f().GetFMUState(c, &s), fmi3Error);
        f().FreeInstance(c); // a no-op, never a crash
    }
    // The FMI 2.0 component survived its visit to the fmi3 functions.
    EXPECT_EQ(v2.fmi().SetupExperiment(fmi2_component, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    log_sink sink3;
    fmi3Instance mine = instantiate(sink3);
    fmi2Real x = 0;
    fmi2ValueReference vr = 0;
    EXPECT_EQ(v2.fmi().GetReal(static_cast<fmi2Component>(mine), &vr, 1, &x), fmi2Error);
    v2.fmi().FreeInstance(static_cast<fmi2Component>(mine)); // a no-op
    EXPECT_EQ(f().EnterInitializationMode(mine, fmi3False, 0, 0, fmi3False, 0), fmi3OK);
    f().FreeInstance(mine);
    v2.fmi().FreeInstance(fmi2_component);
}

TEST_P(protocol3, instances_of_other_fmus_are_refused) {
    const auto all = built_fmus3();
    const auto other_it =
        std::find_if(all.begin(), all.end(), [&](const fmu_under_test& o) { return o.id != GetParam().id; });
    if (other_it == all.end())
        GTEST_SKIP() << "only one FMU in this build";
    loaded_fmu3& other = load3(*other_it);
    log_sink sink_other;
    fmi3Instance foreign =
        other.fmi().InstantiateCoSimulation("foreign", other.md().guid.c_str(), nullptr, fmi3False, fmi3False,
                                            fmi3False, fmi3False, nullptr, 0, &sink_other, logger3, nullptr);
    ASSERT_NE(foreign, nullptr);
    ASSERT_EQ(other.fmi().EnterInitializationMode(foreign, fmi3False, 0, 0, fmi3False, 0), fmi3OK);
    ASSERT_EQ(other.fmi().ExitInitializationMode(foreign), fmi3OK);
    const scalar* real = first_of(other.md(), "Float64");
    ASSERT_NE(real, nullptr);
    fmi3Float64 x = 0.0;
    EXPECT_EQ(f().GetFloat64(foreign, &real->vr, 1, &x, 1), fmi3Error);
    EXPECT_EQ(f().SetFloat64(foreign, &real->vr, 1, &x, 1), fmi3Error);
    EXPECT_EQ(do_step(f(), foreign, 0.0, md().default_step), fmi3Error);
    EXPECT_EQ(f().Terminate(foreign), fmi3Error);
    f().FreeInstance(foreign); // a no-op
    EXPECT_EQ(other.fmi().GetFloat64(foreign, &real->vr, 1, &x, 1), fmi3OK)
        << "the foreign instance was damaged";
    EXPECT_EQ(do_step(other.fmi(), foreign, 0.0, other.md().default_step), fmi3OK);
    other.fmi().FreeInstance(foreign);
}

TEST_P(protocol3, instantiate_checks_its_arguments) {
    log_sink sink;
    const std::string g = md().guid;
    auto inst = [&](const char* name, const char* token, bool event_mode, size_t n_required,
                    fmi3LogMessageCallback log) {
        const fmi3ValueReference required[] = {0};
        return f().InstantiateCoSimulation(name, token, nullptr, fmi3False, fmi3False, event_mode, fmi3False,
                                           n_required ? required : nullptr, n_required, &sink, log, nullptr);
    };
    EXPECT_EQ(inst("x", "{wrong}", false, 0, logger3), nullptr);
    EXPECT_TRUE(sink.has_error_mentioning("instantiationToken"));
    EXPECT_EQ(inst("x", nullptr, false, 0, logger3), nullptr);
    EXPECT_EQ(inst("", g.c_str(), false, 0, logger3), nullptr);
    EXPECT_EQ(inst(" \t", g.c_str(), false, 0, logger3), nullptr);
    EXPECT_EQ(inst(nullptr, g.c_str(), false, 0, logger3), nullptr);
    sink.clear();
    EXPECT_EQ(inst("x", g.c_str(), true, 0, logger3), nullptr);
    EXPECT_TRUE(sink.has_error_mentioning("hasEventMode"));
    sink.clear();
    EXPECT_EQ(inst("x", g.c_str(), false, 1, logger3), nullptr);
    EXPECT_TRUE(sink.has_error_mentioning("intermediate"));
    // The FMI 2.0 GUID of the same FMU is not an FMI 3.0 instantiationToken.
    sink.clear();
    EXPECT_EQ(inst("x", twin().md().guid.c_str(), false, 0, logger3), nullptr);
    EXPECT_TRUE(sink.has_error_mentioning("FMI 2.0"));
    // No logger is allowed in FMI 3.0: the FMU works and stays silent.
    fmi3Instance quiet = inst("quiet", g.c_str(), false, 0, nullptr);
    ASSERT_NE(quiet, nullptr);
    EXPECT_EQ(do_step(f(), quiet, 0.0, -1.0), fmi3Error);
    f().FreeInstance(quiet);
    EXPECT_EQ(inst("x", "{wrong}", false, 0, nullptr), nullptr);
    // Model Exchange and Scheduled Execution are not offered.
    sink.clear();
    EXPECT_EQ(f().InstantiateModelExchange("x", g.c_str(), nullptr, fmi3False, fmi3False, &sink, logger3),
              nullptr);
    EXPECT_TRUE(sink.has_error_mentioning("Co-Simulation only"));
    EXPECT_EQ(f().InstantiateScheduledExecution("x", g.c_str(), nullptr, fmi3False, fmi3False, &sink, logger3,
                                                nullptr, nullptr, nullptr),
              nullptr);
    for (const char* res : {static_cast<const char*>(nullptr), "/tmp/res dir/", ""}) {
        fmi3Instance c = f().InstantiateCoSimulation("ok", g.c_str(), res, fmi3True, fmi3True, fmi3False,
                                                     fmi3True, nullptr, 0, &sink, logger3, nullptr);
        EXPECT_NE(c, nullptr) << (res ? res : "NULL");
        f().FreeInstance(c);
    }
}

TEST_P(protocol3, value_arguments_are_checked) {
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    drive(c, fmu3_state::step_mode);
    const fmi3ValueReference unknown = 987654;
    fmi3Float64 x = 0;
    EXPECT_EQ(f().GetFloat64(c, &unknown, 1, &x, 1), fmi3Error);
    EXPECT_TRUE(sink.has_error_mentioning("987654"));
    EXPECT_EQ(f().GetFloat64(c, nullptr, 1, nullptr, 1), fmi3Error);
    EXPECT_TRUE(sink.has_error_mentioning("NULL"));
    const scalar* real = first_of(md(), "Float64");
    ASSERT_NE(real, nullptr);
    fmi3Float64 two[2] = {};
    EXPECT_EQ(f().GetFloat64(c, &real->vr, 1, two, 2), fmi3Error);
    EXPECT_TRUE(sink.has_error_mentioning("nValues"));
    fmi3Float32 single = 0;
    EXPECT_EQ(f().GetFloat32(c, &real->vr, 1, &single, 1), fmi3Error);
    EXPECT_TRUE(sink.has_error_mentioning("Float64"));
    fmi3Int32 i = 0;
    EXPECT_EQ(f().GetInt32(c, &real->vr, 1, &i, 1), fmi3Error);
    f().FreeInstance(c);
}

TEST_P(protocol3, a_boolean_is_true_or_false) {
    const auto booleans = of("Boolean", "parameter");
    if (booleans.empty())
        GTEST_SKIP() << "no Boolean parameter";
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    drive(c, fmu3_state::initialization_mode);
    static_assert(sizeof(fmi3Boolean) == 1);
    fmi3Boolean not_a_bool;
    const unsigned char two = 2; // what a C caller may pass through a cast; not a valid bool
    std::memcpy(&not_a_bool, &two, 1);
    EXPECT_EQ(f().SetBoolean(c, &booleans[0]->vr, 1, &not_a_bool, 1), fmi3Error);
    EXPECT_TRUE(sink.has_error_mentioning(booleans[0]->name));
    f().FreeInstance(c);
}

TEST_P(protocol3, non_finite_values_are_refused) {
    const scalar* v = settable_real();
    if (v == nullptr)
        GTEST_SKIP() << "no Float64 input or tunable parameter";
    for (const double bad :
         {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        log_sink sink;
        fmi3Instance c = instantiate(sink);
        drive(c, fmu3_state::step_mode);
        EXPECT_EQ(f().SetFloat64(c, &v->vr, 1, &bad, 1), fmi3Error);
        EXPECT_TRUE(sink.has_error_mentioning(v->name));
        f().FreeInstance(c);
    }
}

TEST_P(protocol3, outputs_and_calculated_parameters_cannot_be_set) {
    for (const auto& v : md().variables) {
        if (v.type != "Float64" || (v.causality != "output" && v.causality != "calculatedParameter"))
            continue;
        log_sink sink;
        fmi3Instance c = instantiate(sink);
        drive(c, fmu3_state::initialization_mode);
        const double x = 1.0;
        EXPECT_EQ(f().SetFloat64(c, &v.vr, 1, &x, 1), fmi3Error) << v.name;
        EXPECT_TRUE(sink.has_error_mentioning(v.name));
        f().FreeInstance(c);
    }
}

TEST_P(protocol3, fixed_parameters_cannot_be_set_in_step_mode) {
    for (const auto& v : md().variables) {
        if (v.type != "Float64" || v.causality != "parameter" || v.variability != "fixed")
            continue;
        log_sink sink;
        fmi3Instance c = instantiate(sink);
        drive(c, fmu3_state::step_mode);
        const double x = v.start ? parse_double(*v.start) : 0.0;
        EXPECT_EQ(f().SetFloat64(c, &v.vr, 1, &x, 1), fmi3Error) << v.name;
        f().FreeInstance(c);
        return; // one is enough: the rule is the framework's, not the variable's
    }
}

TEST_P(protocol3, bad_steps_are_refused) {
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
        fmi3Instance c = instantiate(sink);
        drive(c, fmu3_state::step_mode);
        step_out o;
        EXPECT_EQ(do_step(f(), c, b.t, b.h, &o), fmi3Error) << b.what;
        EXPECT_TRUE(sink.has_error_mentioning("fmi3DoStep")) << b.what;
        EXPECT_EQ(o.last_successful_time, 0.0) << b.what << ": the time reached is still the start";
        EXPECT_EQ(o.early_return, fmi3False);
        f().FreeInstance(c);
    }
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    drive(c, fmu3_state::step_mode);
    fmi3Boolean a = fmi3False, b = fmi3False, e = fmi3False;
    EXPECT_EQ(f().DoStep(c, 0.0, h, fmi3True, &a, &b, &e, nullptr), fmi3Error);
    EXPECT_TRUE(sink.has_error_mentioning("lastSuccessfulTime"));
    f().FreeInstance(c);
}

TEST_P(protocol3, communication_point_within_tolerance_is_accepted) {
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    drive(c, fmu3_state::step_mode);
    const double h = md().default_step;
    EXPECT_EQ(do_step(f(), c, 0.0, h), fmi3OK);
    EXPECT_EQ(do_step(f(), c, h * (1 + 1e-12), h), fmi3OK);
    f().FreeInstance(c);
}

TEST_P(protocol3, stop_time_is_enforced) {
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    const double h = md().default_step;
    ASSERT_EQ(f().EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3True, 1.5 * h), fmi3OK);
    ASSERT_EQ(f().ExitInitializationMode(c), fmi3OK);
    EXPECT_EQ(do_step(f(), c, 0.0, h), fmi3OK);
    EXPECT_EQ(do_step(f(), c, h, h), fmi3Error);
    EXPECT_TRUE(sink.has_error_mentioning("stopTime"));
    f().FreeInstance(c);
}

void expect_start_values(const api3& fa, const description& d, fmi3Instance c) {
    for (const auto& v : d.variables) {
        if (!v.start)
            continue;
        SCOPED_TRACE(v.name);
        if (v.type == "Float64") {
            fmi3Float64 x = 0;
            ASSERT_EQ(fa.GetFloat64(c, &v.vr, 1, &x, 1), fmi3OK);
            EXPECT_EQ(x, parse_double(*v.start)); // exact: the XML prints round-trip digits
        } else if (v.type == "Int32") {
            fmi3Int32 x = 0;
            ASSERT_EQ(fa.GetInt32(c, &v.vr, 1, &x, 1), fmi3OK);
            EXPECT_EQ(x, std::stoi(*v.start));
        } else if (v.type == "Boolean") {
            fmi3Boolean x = fmi3False;
            ASSERT_EQ(fa.GetBoolean(c, &v.vr, 1, &x, 1), fmi3OK);
            EXPECT_EQ(x, *v.start == "true" || *v.start == "1");
        } else {
            ASSERT_EQ(v.type, "String");
            fmi3String x = nullptr;
            ASSERT_EQ(fa.GetString(c, &v.vr, 1, &x, 1), fmi3OK);
            EXPECT_STREQ(x, v.start->c_str());
        }
    }
}

TEST_P(protocol3, start_values_equal_the_xml_in_instantiated_and_initialization_mode) {
    for (const fmu3_state s : {fmu3_state::instantiated, fmu3_state::initialization_mode}) {
        SCOPED_TRACE(name_of(s));
        log_sink sink;
        fmi3Instance c = instantiate(sink);
        drive(c, s);
        expect_start_values(f(), md(), c);
        f().FreeInstance(c);
    }
}

TEST_P(protocol3, reset_restores_start_values) {
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    drive(c, fmu3_state::initialization_mode);
    apply_hints(c, true, true);
    ASSERT_EQ(f().ExitInitializationMode(c), fmi3OK);
    run(c, 5);
    ASSERT_EQ(f().Reset(c), fmi3OK);
    expect_start_values(f(), md(), c);
    drive(c, fmu3_state::initialization_mode);
    expect_start_values(f(), md(), c);
    f().FreeInstance(c);
}

TEST_P(protocol3, instances_side_by_side_and_in_threads) {
    constexpr int steps = 40;
    const results a_alone = run_alone(false, steps);
    const results b_alone = run_alone(true, steps);
    log_sink sa, sb;
    fmi3Instance a = instantiate(sa, "a");
    fmi3Instance b = instantiate(sb, "b");
    for (auto [c, hints] : {std::pair{a, false}, std::pair{b, true}}) {
        ASSERT_EQ(f().EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3OK);
        apply_hints(c, hints, true);
        ASSERT_EQ(f().ExitInitializationMode(c), fmi3OK);
    }
    results ra, rb;
    const double h = md().default_step;
    for (int k = 0; k < steps; ++k) {
        for (auto [c, r] : {std::pair{a, &ra}, std::pair{b, &rb}}) {
            ASSERT_EQ(do_step(f(), c, k * h, h), fmi3OK);
            for (const auto* o : of("Float64", "output")) {
                double x = 0;
                f().GetFloat64(c, &o->vr, 1, &x, 1);
                r->push_back(x);
            }
        }
    }
    f().FreeInstance(a);
    f().FreeInstance(b);
    EXPECT_EQ(ra, a_alone);
    EXPECT_EQ(rb, b_alone);
    results ta, tb;
    std::thread t1([&] { ta = run_alone(false, steps); });
    std::thread t2([&] { tb = run_alone(true, steps); });
    t1.join();
    t2.join();
    EXPECT_EQ(ta, a_alone);
    EXPECT_EQ(tb, b_alone);
}

TEST_P(protocol3, fmu_state_contract) {
    if (!md().capability("canGetAndSetFMUState"))
        GTEST_SKIP() << "canGetAndSetFMUState is false";
    constexpr int before = 7, after = 25;
    const double h = md().default_step;
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    drive(c, fmu3_state::initialization_mode);
    apply_hints(c, true, true);
    ASSERT_EQ(f().ExitInitializationMode(c), fmi3OK);
    run(c, before);
    fmi3FMUState s = nullptr;
    ASSERT_EQ(f().GetFMUState(c, &s), fmi3OK);
    const results r1 = run(c, after, before * h);
    ASSERT_EQ(f().SetFMUState(c, s), fmi3OK);
    const results r2 = run(c, after, before * h);
    EXPECT_EQ(r1, r2) << "continuation after a restore must be bit-identical to the one after the save";
    if (md().capability("canSerializeFMUState")) {
        size_t n = 0;
        ASSERT_EQ(f().SerializedFMUStateSize(c, s, &n), fmi3OK);
        std::vector<fmi3Byte> bytes(n);
        ASSERT_EQ(f().SerializeFMUState(c, s, bytes.data(), n), fmi3OK);
        log_sink sink2;
        fmi3Instance fresh = instantiate(sink2, "fresh");
        fmi3FMUState s2 = nullptr;
        ASSERT_EQ(f().DeserializeFMUState(fresh, bytes.data(), n, &s2), fmi3OK);
        ASSERT_EQ(f().SetFMUState(fresh, s2), fmi3OK);
        const results r3 = run(fresh, after, before * h);
        EXPECT_EQ(r1, r3) << "continuation after deserialising into a fresh instance must be bit-identical";
        f().FreeFMUState(fresh, &s2);
        f().FreeInstance(fresh);
    }
    ASSERT_EQ(f().FreeFMUState(c, &s), fmi3OK);
    EXPECT_EQ(s, nullptr);
    f().FreeInstance(c);
}

TEST_P(protocol3, corrupted_serialized_state_is_refused) {
    if (!md().capability("canSerializeFMUState"))
        GTEST_SKIP() << "canSerializeFMUState is false";
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    drive(c, fmu3_state::step_mode);
    run(c, 3);
    const std::vector<fmi3Byte> good = serialized(c);
    f().FreeInstance(c);
    const std::size_t n = good.size();
    auto refused = [&](const std::vector<fmi3Byte>& bytes, const char* what) {
        log_sink sk;
        fmi3Instance x = instantiate(sk, "victim");
        fmi3FMUState st = nullptr;
        EXPECT_EQ(f().DeserializeFMUState(x, bytes.data(), bytes.size(), &st), fmi3Error) << what;
        EXPECT_EQ(st, nullptr) << what;
        f().FreeInstance(x);
    };
    refused(std::vector<fmi3Byte>(good.begin(), good.begin() + static_cast<long>(n / 2)), "truncated");
    refused({}, "empty");
    auto bad_magic = good;
    bad_magic[0] ^= 0x5a;
    refused(bad_magic, "magic");
    auto bad_token = good;
    bad_token[21] ^= 0x01;
    refused(bad_token, "instantiationToken");
    auto trailing = good;
    trailing.push_back(0);
    refused(trailing, "trailing byte");

    // A state of the same binary's FMI 2.0 interface is not an FMI 3.0 state.
    loaded_fmu& v2 = twin();
    log_sink sink2;
    fmi2CallbackFunctions cb = callbacks(&sink2);
    fmi2Component c2 = v2.fmi().Instantiate("fmi2", fmi2CoSimulation, v2.md().guid.c_str(), nullptr, &cb,
                                            fmi2False, fmi2False);
    fmi2FMUstate s2 = nullptr;
    ASSERT_EQ(v2.fmi().GetFMUstate(c2, &s2), fmi2OK);
    size_t n2 = 0;
    ASSERT_EQ(v2.fmi().SerializedFMUstateSize(c2, s2, &n2), fmi2OK);
    std::vector<fmi2Byte> fmi2_bytes(n2);
    ASSERT_EQ(v2.fmi().SerializeFMUstate(c2, s2, fmi2_bytes.data(), n2), fmi2OK);
    v2.fmi().FreeFMUstate(c2, &s2);
    v2.fmi().FreeInstance(c2);
    std::vector<fmi3Byte> as_fmi3(fmi2_bytes.size());
    std::memcpy(as_fmi3.data(), fmi2_bytes.data(), fmi2_bytes.size());
    refused(as_fmi3, "an FMI 2.0 state");

    // Every single-byte corruption of the payload: an error or a usable state, never a crash.
    const std::size_t header = 8 + 4 + 8 + md().guid.size() + 8;
    for (std::size_t i = header; i < n; i += 3) {
        auto bytes = good;
        bytes[i] = static_cast<fmi3Byte>(~bytes[i]);
        log_sink sk;
        fmi3Instance x = instantiate(sk, "victim");
        fmi3FMUState st = nullptr;
        if (f().DeserializeFMUState(x, bytes.data(), bytes.size(), &st) == fmi3OK) {
            const fmi3Status set = f().SetFMUState(x, st);
            EXPECT_TRUE(set == fmi3OK || set == fmi3Error);
            f().FreeFMUState(x, &st);
        }
        f().FreeInstance(x);
    }
}

// As protocol_test's restored_values_follow_the_setters_rules, through fmi3*.
TEST_P(protocol3, restored_values_follow_the_setters_rules) {
    if (!md().capability("canSerializeFMUState"))
        GTEST_SKIP() << "canSerializeFMUState is false";
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    drive(c, fmu3_state::initialization_mode);
    apply_hints(c, true, true);
    ASSERT_EQ(f().ExitInitializationMode(c), fmi3OK);
    run(c, 3);
    const std::vector<fmi3Byte> good = serialized(c);
    const auto reals = of("Float64");
    auto values = [&] {
        std::vector<double> out;
        for (const auto* v : reals) {
            double x = 0.0;
            EXPECT_EQ(f().GetFloat64(c, &v->vr, 1, &x, 1), fmi3OK) << v->name;
            out.push_back(x);
        }
        return out;
    };
    const std::vector<double> before = values();
    int crafted = 0;
    for (const auto& slot : state_slots(good, md())) {
        const scalar& v = *slot.variable;
        std::vector<std::pair<std::vector<fmi3Byte>, std::string>> cases;
        auto bytes = good;
        if (v.type == "Float64") {
            write_at(bytes, slot.offset, std::numeric_limits<double>::quiet_NaN());
            cases.emplace_back(bytes, "NaN");
            if (v.max) {
                write_at(bytes, slot.offset, parse_double(*v.max) + 1.0);
                cases.emplace_back(bytes, "max + 1");
            }
        } else if (v.type == "Int32" && v.min) {
            write_at(bytes, slot.offset, static_cast<std::uint32_t>(std::stoi(*v.min) - 1));
            cases.emplace_back(bytes, "min - 1");
        } else if (v.type == "Boolean") {
            write_at(bytes, slot.offset, std::uint32_t{7});
            cases.emplace_back(bytes, "7");
        }
        for (const auto& [crafted_bytes, what] : cases) {
            SCOPED_TRACE(v.name + " = " + what);
            sink.clear();
            fmi3FMUState st = nullptr;
            fmi3Status status = f().DeserializeFMUState(c, crafted_bytes.data(), crafted_bytes.size(), &st);
            if (status == fmi3OK) {
                status = f().SetFMUState(c, st);
                f().FreeFMUState(c, &st);
            }
            EXPECT_EQ(status, fmi3Error);
            EXPECT_TRUE(sink.has_error_mentioning("'" + v.name + "'"));
            const std::vector<double> after = values();
            EXPECT_TRUE(std::memcmp(after.data(), before.data(), after.size() * sizeof(double)) == 0);
            ++crafted;
        }
    }
    EXPECT_GT(crafted, 0);
    f().FreeInstance(c);
}

TEST_P(protocol3, percent_and_hash_in_a_message_arrive_intact) {
    log_sink sink;
    fmi3Instance c = instantiate(sink);
    const fmi3String cats[] = {"%s%d%n%%x#1#"};
    EXPECT_EQ(f().SetDebugLogging(c, fmi3True, 1, cats), fmi3Error);
    EXPECT_TRUE(sink.has_error_mentioning("%s%d%n%%x#1#"));
    f().FreeInstance(c);
}

TEST_P(protocol3, debug_logging_categories) {
    log_sink sink;
    fmi3Instance c = instantiate(sink); // loggingOn = fmi3False: every category off
    const fmi3String calls_cat[] = {"logCalls"};
    ASSERT_EQ(f().SetDebugLogging(c, fmi3True, 1, calls_cat), fmi3OK);
    drive(c, fmu3_state::step_mode);
    EXPECT_TRUE(sink.contains("fmi3ExitInitializationMode"));
    for (const auto& r : sink.records)
        EXPECT_EQ(r.category, "logCalls")
            << "enabling one category must not enable the others: " << r.message;
    ASSERT_EQ(f().SetDebugLogging(c, fmi3False, 1, calls_cat), fmi3OK);
    sink.clear();
    run(c, 2);
    EXPECT_TRUE(sink.records.empty());
    ASSERT_EQ(f().SetDebugLogging(c, fmi3True, 0, nullptr), fmi3OK); // all categories
    run(c, 1, 2 * md().default_step);
    EXPECT_TRUE(sink.contains("fmi3DoStep"));
    ASSERT_EQ(f().SetDebugLogging(c, fmi3False, 0, nullptr), fmi3OK);
    sink.clear();
    run(c, 1, 3 * md().default_step);
    EXPECT_TRUE(sink.records.empty());
    f().FreeInstance(c);
}

TEST_P(protocol3, nothing_is_written_to_stdout_or_stderr) {
    std::fflush(stdout);
    std::fflush(stderr);
    char path[] = "/tmp/flm-protocol3-fd-XXXXXX";
    const int fd = mkstemp(path);
    ASSERT_GE(fd, 0);
    const int saved1 = dup(1), saved2 = dup(2);
    dup2(fd, 1);
    dup2(fd, 2);
    {
        log_sink sink;
        fmi3Instance bad = f().InstantiateCoSimulation("x", "{nope}", nullptr, fmi3True, fmi3True, fmi3False,
                                                       fmi3False, nullptr, 0, &sink, logger3, nullptr);
        (void)bad;
        fmi3Instance quiet =
            f().InstantiateCoSimulation("x", "{nope}", nullptr, fmi3True, fmi3True, fmi3False, fmi3False,
                                        nullptr, 0, nullptr, nullptr, nullptr);
        (void)quiet;
        fmi3Instance c = instantiate(sink);
        const fmi3String all[] = {"logCalls"};
        f().SetDebugLogging(c, fmi3True, 1, all);
        drive(c, fmu3_state::step_mode);
        run(c, 3);
        do_step(f(), c, 99.0, -1.0);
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

TEST_P(protocol3, model_description_is_valid_against_the_fmi3_xsd) {
    const std::string schema = std::string(FLM_SHARED_DIR) + "/fmi3-schema/fmi3ModelDescription.xsd";
    if (!std::filesystem::exists(schema)) {
        const char* ci = std::getenv("CI");
        if (ci && std::string(ci) == "true")
            FAIL() << "CI=true but the FMI 3.0 schema is missing: " << schema;
        GTEST_SKIP() << "no FMI 3.0 schema at " << schema << " (../shared is optional outside CI)";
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

std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// One binary per model: the FMI 3.0 archive carries the very .so of the FMI 2.0 archive (whose
// exports protocol.binary.<id> checks), under FMI 3.0's platform name.
TEST_P(protocol3, the_binary_is_the_fmi2_archives_binary) {
    loaded_fmu& v2 = twin();
    const std::string so2 = v2.dir() + "/binaries/linux64/" + v2.md().model_identifier + ".so";
    const std::string so3 = fmu().binary_path();
    const std::string a = read_bytes(so2), b = read_bytes(so3);
    ASSERT_FALSE(a.empty()) << so2;
    EXPECT_TRUE(a == b) << so3 << " differs from " << so2;
    EXPECT_EQ(v2.md().model_identifier, md().model_identifier);
}

std::string test_name(const ::testing::TestParamInfo<fmu_under_test>& info) {
    return info.param.id;
}

INSTANTIATE_TEST_SUITE_P(fmus, protocol3, ::testing::ValuesIn(built_fmus3()), test_name);

} // namespace
} // namespace flm::protocol
