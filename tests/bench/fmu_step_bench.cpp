// Google Benchmark: the cost of one fmi2DoStep of each built FMU, through the FMI C interface of the
// unzipped artifact (the protocol suite's loader, independent of the master), with inputs that change
// at every step, as in a closed loop. One benchmark iteration = one communication step:
//   plant: read theta, alpha, theta_dot, alpha_dot; V_m from the paper's LQR or PD law on a 1 rad step
//          (paper_loops.hpp: the same trajectory as tests/unit/plant/bench_cvode.cpp, restarted from rest
//          every 5 s); fmi2SetReal(V_m); fmi2DoStep at h = 0.1 ms; for each `solver` the plant offers
//          (CVODE at its default tolerances, those its accuracy tests use);
//   controllers: every Real input set to a slowly varying deterministic value, fmi2DoStep, output read.
// After the runs a summary prints each figure (CPU time per step) and the plant's target.

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include <benchmark/benchmark.h>

#include "fmu_harness.hpp"
#include "paper_loops.hpp"

namespace {

using namespace flm::protocol;

constexpr double plant_target_us = 2.0; // target: plant closed-loop fmi2DoStep at 0.1 ms

const fmu_under_test& built(const std::string& id) {
    static const auto all = built_fmus();
    for (const auto& f : all)
        if (f.id == id)
            return f;
    throw std::runtime_error("FMU " + id + " is not in this build");
}

/// One instance of a built FMU, set up and initialised.
class instance {
public:
    instance(const std::string& id, const std::map<std::string, std::string>& strings)
        : fmu_(load(built(id))), cb_(callbacks(&sink_)) {
        c_ = fmi().Instantiate(id.c_str(), fmi2CoSimulation, fmu_.md().guid.c_str(),
                               fmu_.resource_uri().c_str(), &cb_, fmi2False, fmi2False);
        if (c_ == nullptr)
            throw std::runtime_error(id + ": fmi2Instantiate returned NULL");
        for (const auto& [name, text] : strings) {
            const fmi2ValueReference r = vr(name);
            const fmi2String s = text.c_str();
            ok(fmi().SetString(c_, &r, 1, &s), "fmi2SetString " + name);
        }
        ok(fmi().SetupExperiment(c_, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
        ok(fmi().EnterInitializationMode(c_), "fmi2EnterInitializationMode");
        ok(fmi().ExitInitializationMode(c_), "fmi2ExitInitializationMode");
    }
    ~instance() {
        fmi().Terminate(c_);
        fmi().FreeInstance(c_);
    }
    instance(const instance&) = delete;
    instance& operator=(const instance&) = delete;

    const api& fmi() const { return fmu_.fmi(); }
    const description& md() const { return fmu_.md(); }
    fmi2Component handle() const { return c_; }
    fmi2ValueReference vr(const std::string& name) const {
        const scalar* v = md().find(name);
        if (v == nullptr)
            throw std::runtime_error(md().model_identifier + " has no variable " + name);
        return v->vr;
    }
    std::string last_error() const { return sink_.records.empty() ? "" : sink_.records.back().message; }

private:
    void ok(fmi2Status s, const std::string& what) const {
        if (s != fmi2OK)
            throw std::runtime_error(md().model_identifier + ": " + what + " returned " + std::to_string(s));
    }
    loaded_fmu& fmu_;
    log_sink sink_;
    fmi2CallbackFunctions cb_;
    fmi2Component c_ = nullptr;
};

void fail(benchmark::State& state, const instance& inst, const char* fn) {
    const std::string msg = std::string(fn) + " failed: " + inst.last_error();
    state.SkipWithError(msg.c_str());
}

void plant_closed_loop(benchmark::State& state, const flm::bench::paper_loop& loop,
                       const std::string& solver) {
    std::map<std::string, std::string> strings;
    if (!solver.empty())
        strings["solver"] = solver;
    auto p = std::make_unique<instance>("flm_plant", strings);
    const fmi2ValueReference x_vr[4] = {p->vr("theta"), p->vr("alpha"), p->vr("theta_dot"),
                                        p->vr("alpha_dot")};
    const fmi2ValueReference u_vr = p->vr("V_m");
    const double h = flm::bench::step;
    long long k = 0;
    long long total = 0;
    for (auto _ : state) {
        if (k == flm::bench::steps_per_run) { // from rest again, outside the timing
            state.PauseTiming();
            p.reset();
            p = std::make_unique<instance>("flm_plant", strings);
            k = 0;
            state.ResumeTiming();
        }
        const auto& f = p->fmi();
        double x[4];
        if (f.GetReal(p->handle(), x_vr, 4, x) != fmi2OK)
            return fail(state, *p, "fmi2GetReal");
        const double u = flm::bench::voltage(loop, x);
        if (f.SetReal(p->handle(), &u_vr, 1, &u) != fmi2OK)
            return fail(state, *p, "fmi2SetReal");
        if (f.DoStep(p->handle(), static_cast<double>(k) * h, h, fmi2True) != fmi2OK)
            return fail(state, *p, "fmi2DoStep");
        ++k;
        ++total;
        benchmark::DoNotOptimize(x);
    }
    state.counters["sim_seconds"] = static_cast<double>(total) * h;
}

void controller_step(benchmark::State& state, const std::string& id, double h) {
    instance c(id, {});
    std::vector<fmi2ValueReference> in_vr;
    std::vector<fmi2ValueReference> out_vr;
    for (const auto& v : c.md().variables) {
        if (v.type != "Real")
            continue;
        if (v.causality == "input")
            in_vr.push_back(v.vr);
        else if (v.causality == "output")
            out_vr.push_back(v.vr);
    }
    std::vector<double> in(in_vr.size());
    std::vector<double> out(out_vr.size());
    const auto& f = c.fmi();
    long long k = 0;
    for (auto _ : state) {
        const double t = static_cast<double>(k) * h;
        for (std::size_t j = 0; j < in.size(); ++j)
            in[j] = 0.1 * std::sin(3.0 * t + static_cast<double>(j));
        if (!in.empty() && f.SetReal(c.handle(), in_vr.data(), in_vr.size(), in.data()) != fmi2OK)
            return fail(state, c, "fmi2SetReal");
        if (f.DoStep(c.handle(), t, h, fmi2True) != fmi2OK)
            return fail(state, c, "fmi2DoStep");
        if (f.GetReal(c.handle(), out_vr.data(), out_vr.size(), out.data()) != fmi2OK)
            return fail(state, c, "fmi2GetReal");
        ++k;
        benchmark::DoNotOptimize(out.data());
    }
}

/// The console output, plus each figure kept for the summary.
class summary_reporter : public benchmark::ConsoleReporter {
public:
    // Colours only on a terminal (the summary is also piped to files by tests/bench/run.sh).
    summary_reporter() : ConsoleReporter(isatty(STDOUT_FILENO) != 0 ? OO_ColorTabular : OO_Tabular) {}
    struct figure {
        std::string name;
        double cpu_us = 0.0;
        bool failed = false;
        std::string error;
    };
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const auto& r : runs) {
            if (r.run_type != Run::RT_Iteration)
                continue;
            figures.push_back({r.benchmark_name(), to_us(r.GetAdjustedCPUTime(), r.time_unit),
                               r.error_occurred, r.error_message});
        }
    }
    std::vector<figure> figures;

private:
    static double to_us(double x, benchmark::TimeUnit unit) {
        switch (unit) {
        case benchmark::kNanosecond:
            return x * 1e-3;
        case benchmark::kMicrosecond:
            return x;
        case benchmark::kMillisecond:
            return x * 1e3;
        case benchmark::kSecond:
            return x * 1e6;
        }
        return x;
    }
};

} // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 2;
    std::vector<std::string> solvers = {""}; // "": the plant's default without setting anything
    try {
        const auto& md = load(built("flm_plant")).md();
        if (const scalar* s = md.find("solver"); s != nullptr && s->type == "String")
            solvers = {"cvode", "exact_hold"};
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fmu_step_bench: %s\n", e.what());
        return 1;
    }
    for (const auto& solver : solvers)
        for (const auto* loop : {&flm::bench::lqr_loop, &flm::bench::pd_loop}) {
            const std::string name = "plant_closed_loop/" + (solver.empty() ? std::string("cvode") : solver) +
                                     "/" + loop->name + "/h=0.1ms";
            benchmark::RegisterBenchmark(name.c_str(), [loop, solver](benchmark::State& s) {
                plant_closed_loop(s, *loop, solver);
            })->Unit(benchmark::kMicrosecond);
        }
    for (const char* id :
         {"flm_lqr", "flm_pd", "flm_hinf_paper", "flm_pd_hinf", "flm_hinf_designed", "flm_step"}) {
        const std::string name = std::string("controller_step/") + id + "/h=0.1ms";
        benchmark::RegisterBenchmark(name.c_str(), [id](benchmark::State& s) {
            controller_step(s, id, 1e-4);
        })->Unit(benchmark::kMicrosecond);
    }
    summary_reporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();

    std::printf("\nFMU steps (CPU time per fmi2DoStep with its get/set, inputs changing every step):\n");
    bool any_failed = false;
    for (const auto& f : reporter.figures) {
        std::string target = "-";
        std::string verdict = "-";
        if (f.name.rfind("plant_closed_loop/", 0) == 0 && f.name.find("h=0.1ms") != std::string::npos) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "<= %.0f us", plant_target_us);
            target = buf;
            verdict = f.cpu_us <= plant_target_us ? "met" : "not met";
        }
        if (f.failed) {
            any_failed = true;
            std::printf("| %-44s | FAILED: %s\n", f.name.c_str(), f.error.c_str());
        } else {
            std::printf("| %-44s | %9.3f us/step | %-9s | %s\n", f.name.c_str(), f.cpu_us, target.c_str(),
                        verdict.c_str());
        }
    }
    return any_failed ? 1 : 0;
}
