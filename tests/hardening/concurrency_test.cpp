// Concurrency: for every FMU the build makes, 8 instances with different parameters and
// different deterministic input sequences step in 8 threads through one shared dlopen handle, and
// every output after every step is bit-identical to the same 8 runs made one after another in one
// thread. Run under ThreadSanitizer by tests/hardening/run-tsan.sh.

#include <cmath>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fmu_harness.hpp"

namespace flm::protocol {
namespace {

constexpr int instances = 8;

// Steps per run: a realistic stretch of the default experiment (0.3 s at 1e-4 s), fewer where a
// sanitizer makes each step expensive (the assertions are the same).
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr int steps = 1500;
#else
constexpr int steps = 3000;
#endif

/// Parameter i of 8 for an FMU: the physics or the gains the paper varies, else the first Real
/// parameter with a non-zero start scaled by 1 + 0.1 i.
std::map<std::string, double> parameters_for(const description& md, const std::string& id, int i) {
    const double x = static_cast<double>(i);
    if (id == "flm_plant")
        return {{"L", 0.5 + 0.1 * x}}; // 0.5 .. 1.2 m
    if (id == "flm_lqr")
        return {{"q_1", 100.0 + 50.0 * x}, {"L_design", 0.5 + 0.05 * x}};
    if (id == "flm_pd" || id == "flm_pd_hinf")
        return {{"K_p", 60.0 + 10.0 * x}, {"K_d", 1.0 + 0.25 * x}};
    if (id == "flm_hinf_paper")
        return {{"D_k", 0.1 * x}};
    if (id == "flm_hinf_designed")
        return {{"L_design", 0.5 + 0.05 * x}};
    if (id == "flm_step")
        return {{"r_final", 1.0 + 0.1 * x}, {"t_step", 0.01 * x}};
    if (id == "flm_test_lag")
        return {{"K", 1.0 + 0.5 * x}, {"T", 0.25 + 0.05 * x}};
    for (const auto& v : md.variables) {
        if (v.type == "Real" && v.causality == "parameter" && v.start && parse_double(*v.start) != 0.0)
            return {{v.name, parse_double(*v.start) * (1.0 + 0.1 * x)}};
    }
    return {};
}

/// Input j of run i at step k: a different deterministic, changing signal per run and per input.
double input_value(int i, std::size_t j, int k, double h) {
    const double t = k * h;
    return 0.5 * std::sin((1.0 + 0.3 * i) * 6.283185307179586 * t + static_cast<double>(j)) +
           0.1 * static_cast<double>(j + 1);
}

struct run_result {
    std::vector<double> outputs; ///< every Real output after every step
    std::string failure;         ///< empty when every call returned fmi2OK
};

/// One realistic run: parameters, initialisation, `steps` steps with the inputs changing each step.
run_result run_one(const loaded_fmu& fmu, const std::string& id, int i) {
    const api& f = fmu.fmi();
    const description& md = fmu.md();
    run_result r;
    log_sink sink;
    fmi2CallbackFunctions cb = callbacks(&sink);
    const std::string name = "run" + std::to_string(i);
    const std::string uri = fmu.resource_uri();
    fmi2Component c = f.Instantiate(name.c_str(), fmi2CoSimulation, md.guid.c_str(), uri.c_str(), &cb,
                                    fmi2False, fmi2False);
    if (c == nullptr)
        return {{}, "fmi2Instantiate returned NULL"};
    auto ok = [&](fmi2Status s, const std::string& what) {
        if (s != fmi2OK && r.failure.empty())
            r.failure = what + " returned " + std::to_string(s);
        return s == fmi2OK;
    };
    for (const auto& [pname, value] : parameters_for(md, id, i)) {
        const scalar* v = md.find(pname);
        if (v == nullptr) {
            r.failure = "no parameter " + pname;
            f.FreeInstance(c);
            return r;
        }
        ok(f.SetReal(c, &v->vr, 1, &value), "fmi2SetReal " + pname);
    }
    std::vector<const scalar*> inputs, outputs;
    for (const auto& v : md.variables) {
        if (v.type == "Real" && v.causality == "input")
            inputs.push_back(&v);
        if (v.type == "Real" && v.causality == "output")
            outputs.push_back(&v);
    }
    const double h = md.default_step;
    ok(f.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
    ok(f.EnterInitializationMode(c), "fmi2EnterInitializationMode");
    ok(f.ExitInitializationMode(c), "fmi2ExitInitializationMode");
    r.outputs.reserve(static_cast<std::size_t>(steps) * outputs.size());
    for (int k = 0; k < steps && r.failure.empty(); ++k) {
        for (std::size_t j = 0; j < inputs.size(); ++j) {
            const double u = input_value(i, j, k, h);
            ok(f.SetReal(c, &inputs[j]->vr, 1, &u), "fmi2SetReal " + inputs[j]->name);
        }
        ok(f.DoStep(c, k * h, h, fmi2True), "fmi2DoStep at step " + std::to_string(k));
        for (const auto* o : outputs) {
            double y = 0.0;
            ok(f.GetReal(c, &o->vr, 1, &y), "fmi2GetReal " + o->name);
            r.outputs.push_back(y);
        }
    }
    ok(f.Terminate(c), "fmi2Terminate");
    f.FreeInstance(c);
    return r;
}

class concurrency : public ::testing::TestWithParam<fmu_under_test> {};

TEST_P(concurrency, eight_threads_give_the_results_of_eight_runs_in_sequence) {
    const loaded_fmu& fmu = load(GetParam()); // loaded once, before any thread: one shared handle
    const std::string& id = GetParam().id;

    std::vector<run_result> serial;
    for (int i = 0; i < instances; ++i)
        serial.push_back(run_one(fmu, id, i));

    std::vector<run_result> parallel(instances);
    std::vector<std::thread> threads;
    for (int i = 0; i < instances; ++i)
        threads.emplace_back([&, i] { parallel[static_cast<std::size_t>(i)] = run_one(fmu, id, i); });
    for (auto& t : threads)
        t.join();

    for (std::size_t i = 0; i < instances; ++i) {
        SCOPED_TRACE("instance " + std::to_string(i));
        ASSERT_EQ(serial[i].failure, "");
        ASSERT_EQ(parallel[i].failure, "");
        ASSERT_FALSE(serial[i].outputs.empty());
        EXPECT_TRUE(serial[i].outputs == parallel[i].outputs)
            << "the threaded run differs from the same run alone";
    }
    // The eight runs must really differ, or the comparison above proves little.
    EXPECT_NE(serial.front().outputs, serial.back().outputs) << "parameters and inputs had no effect";
    RecordProperty("steps_per_run", steps);
}

std::string test_name(const ::testing::TestParamInfo<fmu_under_test>& info) {
    return info.param.id;
}

INSTANTIATE_TEST_SUITE_P(fmus, concurrency, ::testing::ValuesIn(built_fmus()), test_name);

} // namespace
} // namespace flm::protocol
