// flm_test_lag: a first-order lag, the framework's own test model.
//   T y' = K u - y,  e = u - y (direct feedthrough from u).
// It declares one variable of every type and kind the framework supports, so the protocol
// suite exercises all of them.

#include <cmath>
#include <string>

#include "flm/fmu/model.hpp"

namespace {

class test_lag final : public flm::fmu::model {
public:
    explicit test_lag(flm::fmu::model_context ctx) : model(std::move(ctx)) {
        parameter("T", &T_).unit("s").min(1e-9).describe("Time constant");
        tunable_parameter("K", &K_).describe("Static gain (tunable during the simulation)");
        parameter("y_0", &y_0_).describe("Initial output");
        parameter("substeps", &substeps_).min(1).max(1000).describe("Exact sub-steps per communication step");
        parameter("exact", &exact_)
            .describe("true: exact exponential update; false: explicit Euler sub-steps");
        parameter("label", &label_).describe("Free text, echoed in log messages (may contain <, & and %)");
        calculated_parameter("pole", &pole_).unit("1/s").describe("Pole of the lag, -1/T");
        input("u", &u_).describe("Input");
        output("y", &y_).describe("Lag output (no direct feedthrough)");
        output("e", &e_).depends_on({"u"}).describe("u - y (direct feedthrough from u)");
    }

    void update_parameters() override {
        pole_ = -1.0 / T_;
        if (initializing())
            y_ = y_0_;
    }
    void update_outputs() override { e_ = u_ - y_; }

    void do_step(double /*t*/, double h) override {
        const double dt = h / substeps_;
        for (int i = 0; i < substeps_; ++i) {
            const double target = K_ * u_;
            y_ = exact_ ? target + (y_ - target) * std::exp(pole_ * dt) : y_ + dt * (target - y_) / T_;
        }
        if (!std::isfinite(y_))
            throw flm::fmu::error("the lag's output is no longer finite (label " + label_ + ")");
    }

private:
    double T_ = 0.1;
    double K_ = 1.0;
    double y_0_ = 0.0;
    int substeps_ = 1;
    bool exact_ = true;
    std::string label_ = "lag <&>";
    double pole_ = -10.0;
    double u_ = 0.0;
    double y_ = 0.0;
    double e_ = 0.0;
};

} // namespace

flm::fmu::model_info flm::fmu::describe_model() {
    model_info info;
    info.model_identifier = "flm_test_lag";
    info.model_name = "flm_test_lag";
    info.description = "First-order lag T y' = K u - y: the flm-fmu framework's test model";
    info.experiment = {0.0, 1.0, std::nullopt, 1e-3};
    return info;
}

std::unique_ptr<flm::fmu::model> flm::fmu::create_model(model_context ctx) {
    return std::make_unique<test_lag>(std::move(ctx));
}
