#pragma once
// A small convenience over one loaded FMU instance for model-specific behaviour tests:
// set and get by variable name, step on an integer grid.

#include <string>

#include <gtest/gtest.h>

#include "fmu_harness.hpp"

namespace flm::protocol {

/// The built artifact of one FMU by its model identifier.
inline const fmu_under_test& built_fmu(const std::string& id) {
    static const auto all = built_fmus();
    for (const auto& f : all) {
        if (f.id == id)
            return f;
    }
    throw std::runtime_error("FMU " + id + " is not in this build");
}

class fmu_session {
public:
    explicit fmu_session(const std::string& id, const char* name = "session")
        : fmu_(load(built_fmu(id))), cb_(callbacks(&sink_)) {
        c_ = f().Instantiate(name, fmi2CoSimulation, md().guid.c_str(), nullptr, &cb_, fmi2False, fmi2False);
        if (c_ == nullptr)
            throw std::runtime_error("fmi2Instantiate failed for " + id);
    }
    ~fmu_session() { f().FreeInstance(c_); }
    fmu_session(const fmu_session&) = delete;
    fmu_session& operator=(const fmu_session&) = delete;

    const api& f() const { return fmu_.fmi(); }
    const description& md() const { return fmu_.md(); }
    fmi2Component handle() const { return c_; }
    log_sink& sink() { return sink_; }

    fmi2ValueReference vr(const std::string& name) const {
        const scalar* v = md().find(name);
        if (v == nullptr)
            throw std::runtime_error("no variable " + name);
        return v->vr;
    }
    fmi2Status set(const std::string& name, double value) {
        const fmi2ValueReference r = vr(name);
        return f().SetReal(c_, &r, 1, &value);
    }
    fmi2Status set_string(const std::string& name, const std::string& value) {
        const fmi2ValueReference r = vr(name);
        const fmi2String text = value.c_str();
        return f().SetString(c_, &r, 1, &text);
    }
    double get(const std::string& name) {
        const fmi2ValueReference r = vr(name);
        double x = 0.0;
        if (f().GetReal(c_, &r, 1, &x) != fmi2OK)
            throw std::runtime_error("fmi2GetReal failed for " + name);
        return x;
    }
    /// SetupExperiment (optionally with a tolerance) and EnterInitializationMode.
    void begin(double start = 0.0, double tolerance = 0.0) {
        expect_ok(
            f().SetupExperiment(c_, tolerance > 0 ? fmi2True : fmi2False, tolerance, start, fmi2False, 0.0));
        expect_ok(f().EnterInitializationMode(c_));
        t0_ = start;
    }
    void end_initialization() { expect_ok(f().ExitInitializationMode(c_)); }
    /// Step k on the grid t = t0 + k h.
    fmi2Status step(long k, double h) {
        return f().DoStep(c_, t0_ + static_cast<double>(k) * h, h, fmi2True);
    }

private:
    static void expect_ok(fmi2Status s) {
        if (s != fmi2OK)
            throw std::runtime_error("FMU call failed with status " + std::to_string(s));
    }
    loaded_fmu& fmu_;
    log_sink sink_;
    fmi2CallbackFunctions cb_;
    fmi2Component c_ = nullptr;
    double t0_ = 0.0;
};

} // namespace flm::protocol
