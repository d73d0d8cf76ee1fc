// flm_step: the reference signal of the paper's runs, a step r(t) = r_final for t >= t_step,
// else r_initial (right-continuous: the value read at t_step is already r_final).

#include <algorithm>
#include <cmath>

#include "controller_info.hpp"

namespace {

class step_reference final : public flm::fmu::model {
public:
    explicit step_reference(flm::fmu::model_context ctx) : model(std::move(ctx)) {
        parameter("r_initial", &r_initial_).unit("rad").describe("Value before the step");
        parameter("r_final", &r_final_).unit("rad").describe("Value from t_step on");
        parameter("t_step", &t_step_).unit("s").describe("Time of the step");
        output("r", &r_).unit("rad").describe("Reference");
    }
    void setup_experiment(double start, std::optional<double>, std::optional<double>) override {
        start_ = start;
    }
    void update_parameters() override {
        if (initializing())
            r_ = at(start_);
    }
    void do_step(double t, double h) override { r_ = at(t + h); }

private:
    [[nodiscard]] double at(double t) const {
        return t >= t_step_ - 1e-9 * std::max(1.0, std::fabs(t_step_)) ? r_final_ : r_initial_;
    }
    double r_initial_ = 0.0, r_final_ = 1.0, t_step_ = 0.0;
    double r_ = 0.0;
    double start_ = 0.0;
};

} // namespace

flm::fmu::model_info flm::fmu::describe_model() {
    return flm::controllers::controller_info("flm_step", "Step reference r(t) for the paper's runs");
}

std::unique_ptr<flm::fmu::model> flm::fmu::create_model(model_context ctx) {
    return std::make_unique<step_reference>(std::move(ctx));
}
