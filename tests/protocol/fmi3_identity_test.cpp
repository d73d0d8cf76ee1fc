// One binary, two interfaces: every FMU run through FMI 2.0 and through FMI 3.0 on the same inputs
// gives the same values, bit for bit (ctest protocol.fmi3_identity.<id>). Both runs set the PROTOCOL hints,
// drive every Real input with its own sinusoid, save and restore an FMU state half way, and after
// initialisation and after every step read every variable of the table (Real/Float64,
// Integer/Int32, Boolean, String) by name; FMI 3.0's time equals fmi2's last successful time.

#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fmu3_harness.hpp"

namespace flm::protocol {
namespace {

constexpr int steps = 300;
constexpr int save_at = 120, restore_at = 180; // steps 180..299 are run again from the state of step 120

/// Everything one interface reports at one instant, as bits (doubles via bit_cast, so -0.0 and NaN
/// payloads count).
using snapshot = std::vector<std::string>;

double input_value(std::size_t j, int k, double h) {
    return 0.3 * std::sin(11.0 * k * h + static_cast<double>(j)) + 0.02 * static_cast<double>(j);
}

std::string bits(double x) {
    return std::to_string(std::bit_cast<std::uint64_t>(x));
}

class fmi3_identity : public ::testing::TestWithParam<fmu_under_test> {
protected:
    void SetUp() override {
        for (const auto& t : built_fmus()) {
            if (t.id == GetParam().id)
                v2_ = &load(t);
        }
        ASSERT_NE(v2_, nullptr) << "no FMI 2.0 archive of " << GetParam().id;
        v3_ = &load3(GetParam());
        // The table's variables, matched by name; FMI 3.0's implicit independent variable aside.
        for (const auto& v : v2_->md().variables) {
            const scalar* w = v3_->md().find(v.name);
            ASSERT_NE(w, nullptr) << v.name << " is missing from the FMI 3.0 description";
            pairs_.emplace_back(&v, w);
            if (v.type == "Real" && v.causality == "input")
                inputs_.push_back(pairs_.size() - 1);
        }
        for (const auto& w : v3_->md().variables) {
            if (w.causality == "independent")
                time3_ = &w;
        }
        ASSERT_NE(time3_, nullptr);
        h_ = v2_->md().default_step;
    }

    snapshot read2(fmi2Component c) {
        snapshot s;
        const api& f = v2_->fmi();
        for (const auto& [v, w] : pairs_) {
            if (v->type == "Real") {
                fmi2Real x = 0;
                EXPECT_EQ(f.GetReal(c, &v->vr, 1, &x), fmi2OK) << v->name;
                s.push_back(bits(x));
            } else if (v->type == "Integer") {
                fmi2Integer x = 0;
                EXPECT_EQ(f.GetInteger(c, &v->vr, 1, &x), fmi2OK) << v->name;
                s.push_back(std::to_string(x));
            } else if (v->type == "Boolean") {
                fmi2Boolean x = 0;
                EXPECT_EQ(f.GetBoolean(c, &v->vr, 1, &x), fmi2OK) << v->name;
                s.push_back(x != fmi2False ? "true" : "false");
            } else {
                fmi2String x = nullptr;
                EXPECT_EQ(f.GetString(c, &v->vr, 1, &x), fmi2OK) << v->name;
                s.push_back(x != nullptr ? x : "(NULL)");
            }
        }
        fmi2Real t = -1.0;
        EXPECT_EQ(f.GetRealStatus(c, fmi2LastSuccessfulTime, &t), fmi2OK);
        s.push_back(bits(t));
        return s;
    }

    snapshot read3(fmi3Instance c) {
        snapshot s;
        const api3& f = v3_->fmi();
        for (const auto& [v, w] : pairs_) {
            if (w->type == "Float64") {
                fmi3Float64 x = 0;
                EXPECT_EQ(f.GetFloat64(c, &w->vr, 1, &x, 1), fmi3OK) << w->name;
                s.push_back(bits(x));
            } else if (w->type == "Int32") {
                fmi3Int32 x = 0;
                EXPECT_EQ(f.GetInt32(c, &w->vr, 1, &x, 1), fmi3OK) << w->name;
                s.push_back(std::to_string(x));
            } else if (w->type == "Boolean") {
                fmi3Boolean x = fmi3False;
                EXPECT_EQ(f.GetBoolean(c, &w->vr, 1, &x, 1), fmi3OK) << w->name;
                s.push_back(x ? "true" : "false");
            } else {
                fmi3String x = nullptr;
                EXPECT_EQ(f.GetString(c, &w->vr, 1, &x, 1), fmi3OK) << w->name;
                s.push_back(x != nullptr ? x : "(NULL)");
            }
        }
        fmi3Float64 t = -1.0;
        EXPECT_EQ(f.GetFloat64(c, &time3_->vr, 1, &t, 1), fmi3OK);
        s.push_back(bits(t));
        return s;
    }

    void set_hints2(fmi2Component c, bool parameters) {
        for (const auto& [name, value] : GetParam().hints) {
            const scalar* v = v2_->md().find(name);
            ASSERT_NE(v, nullptr) << name;
            if ((v->causality == "parameter") != parameters)
                continue;
            const double x = parse_double(value);
            ASSERT_EQ(v2_->fmi().SetReal(c, &v->vr, 1, &x), fmi2OK) << name;
        }
    }
    void set_hints3(fmi3Instance c, bool parameters) {
        for (const auto& [name, value] : GetParam().hints) {
            const scalar* v = v3_->md().find(name);
            ASSERT_NE(v, nullptr) << name;
            if ((v->causality == "parameter") != parameters)
                continue;
            const double x = parse_double(value);
            ASSERT_EQ(v3_->fmi().SetFloat64(c, &v->vr, 1, &x, 1), fmi3OK) << name;
        }
    }

    loaded_fmu* v2_ = nullptr;
    loaded_fmu3* v3_ = nullptr;
    std::vector<std::pair<const scalar*, const scalar*>> pairs_;
    std::vector<std::size_t> inputs_; ///< indices into pairs_
    const scalar* time3_ = nullptr;
    double h_ = 1e-3;
};

TEST_P(fmi3_identity, both_interfaces_give_the_same_bits) {
    const api& f2 = v2_->fmi();
    const api3& f3 = v3_->fmi();
    log_sink sink2, sink3;
    fmi2CallbackFunctions cb = callbacks(&sink2);
    fmi2Component c2 =
        f2.Instantiate("fmi2", fmi2CoSimulation, v2_->md().guid.c_str(), nullptr, &cb, fmi2False, fmi2False);
    fmi3Instance c3 =
        f3.InstantiateCoSimulation("fmi3", v3_->md().guid.c_str(), nullptr, fmi3False, fmi3False, fmi3False,
                                   fmi3False, nullptr, 0, &sink3, logger3, nullptr);
    ASSERT_NE(c2, nullptr);
    ASSERT_NE(c3, nullptr);
    const double stop = (steps + 1) * h_;
    ASSERT_EQ(f2.SetupExperiment(c2, fmi2False, 0.0, 0.0, fmi2True, stop), fmi2OK);
    ASSERT_EQ(f2.EnterInitializationMode(c2), fmi2OK);
    ASSERT_EQ(f3.EnterInitializationMode(c3, fmi3False, 0.0, 0.0, fmi3True, stop), fmi3OK);
    set_hints2(c2, true);
    set_hints3(c3, true);
    ASSERT_EQ(f2.ExitInitializationMode(c2), fmi2OK);
    ASSERT_EQ(f3.ExitInitializationMode(c3), fmi3OK);
    ASSERT_EQ(read2(c2), read3(c3)) << "after initialisation";

    fmi2FMUstate s2 = nullptr;
    fmi3FMUState s3 = nullptr;
    int compared = 1;
    for (int k = 0; k < steps; ++k) {
        if (k == save_at) {
            ASSERT_EQ(f2.GetFMUstate(c2, &s2), fmi2OK);
            ASSERT_EQ(f3.GetFMUState(c3, &s3), fmi3OK);
        }
        if (k == restore_at) { // back to step save_at, then on with the same inputs as from there
            ASSERT_EQ(f2.SetFMUstate(c2, s2), fmi2OK);
            ASSERT_EQ(f3.SetFMUState(c3, s3), fmi3OK);
            ASSERT_EQ(read2(c2), read3(c3)) << "after the restore";
        }
        const int kk = k >= restore_at ? k - restore_at + save_at : k; // the step on the time grid
        const double t = kk * h_;
        for (const std::size_t i : inputs_) {
            const double u = input_value(i, kk, h_);
            ASSERT_EQ(f2.SetReal(c2, &pairs_[i].first->vr, 1, &u), fmi2OK);
            ASSERT_EQ(f3.SetFloat64(c3, &pairs_[i].second->vr, 1, &u, 1), fmi3OK);
        }
        ASSERT_EQ(f2.DoStep(c2, t, h_, fmi2False), fmi2OK) << "step " << k;
        fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
        fmi3Float64 last = -1.0;
        ASSERT_EQ(f3.DoStep(c3, t, h_, fmi3False, &event, &terminate, &early, &last), fmi3OK) << "step " << k;
        ASSERT_EQ(read2(c2), read3(c3)) << "after step " << k;
        ++compared;
    }
    RecordProperty("instants_compared", compared);
    f2.FreeFMUstate(c2, &s2);
    f3.FreeFMUState(c3, &s3);
    f2.FreeInstance(c2);
    f3.FreeInstance(c3);
    for (const auto* sink : {&sink2, &sink3}) {
        for (const auto& r : sink->records)
            EXPECT_LT(r.status, fmi2Error) << r.message;
    }
}

std::string test_name(const ::testing::TestParamInfo<fmu_under_test>& info) {
    return info.param.id;
}

INSTANTIATE_TEST_SUITE_P(fmus, fmi3_identity, ::testing::ValuesIn(built_fmus3()), test_name);

} // namespace
} // namespace flm::protocol
