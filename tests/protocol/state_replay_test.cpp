// State replay, for every FMU with canGetAndSetFMUstate (ctest: protocol.state_replay.<id>).
// protocol_test's fmu_state_contract saves once and continues with the same inputs; here a run
// with inputs that change every step is saved at several points (right after initialisation,
// early, middle, late), and from each point:
//   * restoring into the same instance and continuing with the original inputs reproduces the
//     original continuation,
//   * restoring and continuing with DIFFERENT inputs reproduces a fresh run that switched to those
//     inputs at the same step,
//   * serialising, deserialising into a fresh instance and continuing does both as well,
// every Real output after every step bit-identical. For the plant the run crosses the
// disturbance time (a jump inside a step), with save points before and after it.

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fmu_harness.hpp"

namespace flm::protocol {
namespace {

constexpr int total_steps = 900;
const std::vector<int> save_points = {0, 13, 350, 640};

using outputs = std::vector<double>;

/// Inputs of schedule `which` (0 original, 1 the changed one) for input j at step k.
double input_value(int which, std::size_t j, int k, double h) {
    const double t = k * h;
    const double w = which == 0 ? 7.0 : 23.0;
    return (which == 0 ? 0.4 : -0.3) * std::sin(w * t + static_cast<double>(j)) +
           0.05 * static_cast<double>(j);
}

class state_replay : public ::testing::TestWithParam<fmu_under_test> {
protected:
    void SetUp() override {
        if (!md().capability("canGetAndSetFMUstate"))
            GTEST_SKIP() << "canGetAndSetFMUstate is false";
        for (const auto& v : md().variables) {
            if (v.type == "Real" && v.causality == "input")
                inputs_.push_back(&v);
            if (v.type == "Real" && v.causality == "output")
                outputs_.push_back(&v);
        }
        h_ = md().default_step;
    }
    loaded_fmu& fmu() { return load(GetParam()); }
    const api& f() { return fmu().fmi(); }
    const description& md() { return fmu().md(); }

    /// For the plant: a 0.5 rad disturbance inside step 500 (between the middle and late saves).
    std::map<std::string, double> parameters() const {
        if (GetParam().id == "flm_plant")
            return {{"disturbance_angle", 0.5}, {"disturbance_time", 500.5 * md_step()}};
        return {};
    }
    double md_step() const { return h_; }

    fmi2Component fresh(log_sink& sink, const char* name) {
        cbs_.push_back(std::make_unique<fmi2CallbackFunctions>(callbacks(&sink)));
        const std::string uri = fmu().resource_uri();
        fmi2Component c = f().Instantiate(name, fmi2CoSimulation, md().guid.c_str(), uri.c_str(),
                                          cbs_.back().get(), fmi2False, fmi2False);
        EXPECT_NE(c, nullptr);
        return c;
    }
    fmi2Component started(log_sink& sink, const char* name) {
        fmi2Component c = fresh(sink, name);
        for (const auto& [n, value] : parameters()) {
            const scalar* v = md().find(n);
            EXPECT_NE(v, nullptr) << n;
            if (v != nullptr) {
                EXPECT_EQ(f().SetReal(c, &v->vr, 1, &value), fmi2OK) << n;
            }
        }
        EXPECT_EQ(f().SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
        EXPECT_EQ(f().EnterInitializationMode(c), fmi2OK);
        EXPECT_EQ(f().ExitInitializationMode(c), fmi2OK);
        return c;
    }
    /// Steps [from, to) with input schedule `which`; every Real output after every step.
    outputs steps(fmi2Component c, int from, int to, int which) {
        outputs r;
        for (int k = from; k < to; ++k) {
            for (std::size_t j = 0; j < inputs_.size(); ++j) {
                const double u = input_value(which, j, k, h_);
                EXPECT_EQ(f().SetReal(c, &inputs_[j]->vr, 1, &u), fmi2OK);
            }
            EXPECT_EQ(f().DoStep(c, k * h_, h_, fmi2True), fmi2OK) << "step " << k;
            for (const auto* o : outputs_) {
                double y = 0.0;
                EXPECT_EQ(f().GetReal(c, &o->vr, 1, &y), fmi2OK);
                r.push_back(y);
            }
        }
        return r;
    }
    outputs tail(const outputs& all, int from) const {
        return outputs(all.begin() + static_cast<long>(static_cast<std::size_t>(from) * outputs_.size()),
                       all.end());
    }

    std::vector<const scalar*> inputs_, outputs_;
    double h_ = 1e-3;
    std::vector<std::unique_ptr<fmi2CallbackFunctions>> cbs_;
};

TEST_P(state_replay, several_save_points_changed_inputs_and_serialisation) {
    const bool serialise = md().capability("canSerializeFMUstate");
    // The original run, saved at every save point.
    log_sink sink;
    fmi2Component a = started(sink, "original");
    outputs original;
    std::vector<fmi2FMUstate> saved;
    std::vector<std::vector<fmi2Byte>> bytes;
    int k = 0;
    for (const int p : save_points) {
        const outputs part = steps(a, k, p, 0);
        original.insert(original.end(), part.begin(), part.end());
        k = p;
        fmi2FMUstate s = nullptr;
        ASSERT_EQ(f().GetFMUstate(a, &s), fmi2OK);
        saved.push_back(s);
        if (serialise) {
            size_t n = 0;
            ASSERT_EQ(f().SerializedFMUstateSize(a, s, &n), fmi2OK);
            bytes.emplace_back(n);
            ASSERT_EQ(f().SerializeFMUstate(a, s, bytes.back().data(), n), fmi2OK);
        }
    }
    const outputs last = steps(a, k, total_steps, 0);
    original.insert(original.end(), last.begin(), last.end());
    ASSERT_FALSE(inputs_.empty() && outputs_.empty());
    if (GetParam().id == "flm_plant") {
        // The replays only mean something across the jump if the jump is in the run: theta moves
        // by about disturbance_angle within step 500, between the third and the fourth save.
        std::size_t theta = 0;
        while (theta < outputs_.size() && outputs_[theta]->name != "theta")
            ++theta;
        ASSERT_LT(theta, outputs_.size());
        const std::size_t n = outputs_.size();
        EXPECT_NEAR(original[500 * n + theta] - original[499 * n + theta], 0.5, 0.05);
        EXPECT_LT(save_points[2], 500);
        EXPECT_GT(save_points[3], 500);
    }

    for (std::size_t i = 0; i < save_points.size(); ++i) {
        const int p = save_points[i];
        SCOPED_TRACE("saved at step " + std::to_string(p));
        // Reference for the changed inputs: a fresh run that switches schedules at p.
        log_sink sb;
        fmi2Component b = started(sb, "switched");
        steps(b, 0, p, 0);
        const outputs switched = steps(b, p, total_steps, 1);
        f().FreeInstance(b);
        if (!inputs_.empty()) {
            EXPECT_NE(switched, tail(original, p)) << "the changed inputs should change the continuation";
        }

        ASSERT_EQ(f().SetFMUstate(a, saved[i]), fmi2OK);
        EXPECT_TRUE(steps(a, p, total_steps, 0) == tail(original, p)) << "restore, same inputs";
        ASSERT_EQ(f().SetFMUstate(a, saved[i]), fmi2OK);
        EXPECT_TRUE(steps(a, p, total_steps, 1) == switched) << "restore, changed inputs";

        if (serialise) {
            for (const int which : {0, 1}) {
                log_sink sc;
                fmi2Component c = fresh(sc, "deserialised");
                fmi2FMUstate s = nullptr;
                ASSERT_EQ(f().DeSerializeFMUstate(c, bytes[i].data(), bytes[i].size(), &s), fmi2OK);
                ASSERT_EQ(f().SetFMUstate(c, s), fmi2OK);
                const outputs r = steps(c, p, total_steps, which);
                EXPECT_TRUE(r == (which == 0 ? tail(original, p) : switched))
                    << "deserialised into a fresh instance, " << (which == 0 ? "same" : "changed")
                    << " inputs";
                f().FreeFMUstate(c, &s);
                f().FreeInstance(c);
            }
        }
    }
    for (auto& s : saved)
        EXPECT_EQ(f().FreeFMUstate(a, &s), fmi2OK);
    f().FreeInstance(a);
}

std::string test_name(const ::testing::TestParamInfo<fmu_under_test>& info) {
    return info.param.id;
}

INSTANTIATE_TEST_SUITE_P(fmus, state_replay, ::testing::ValuesIn(built_fmus()), test_name);

} // namespace
} // namespace flm::protocol
