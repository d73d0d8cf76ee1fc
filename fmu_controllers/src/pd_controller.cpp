// flm_pd: the PD part of the paper's integrated controller (Eq. 8, Table 2):
//   V_m = K_p (r - theta) - K_d theta_dot
// The derivative acts on the measured hub velocity, not on the error, so a reference step
// gives no derivative kick (the paper does not say; this is the usual choice).

#include "controller_info.hpp"

namespace {

class pd_controller final : public flm::fmu::model {
public:
    explicit pd_controller(flm::fmu::model_context ctx) : model(std::move(ctx)) {
        parameter("K_p", &K_p_).unit("V/rad").describe("Proportional gain (Table 2: 100)");
        parameter("K_d", &K_d_).describe("Derivative gain on the hub velocity, V.s/rad (Table 2: 2)");
        input("r", &r_).unit("rad").describe("Reference hub angle");
        input("theta", &theta_).unit("rad").describe("Measured hub angle");
        input("theta_dot", &theta_dot_).unit("rad/s").describe("Measured hub velocity");
        output("V_m", &V_m_)
            .unit("V")
            .depends_on({"r", "theta", "theta_dot"})
            .describe("Motor voltage K_p (r - theta) - K_d theta_dot");
    }
    void update_outputs() override { V_m_ = K_p_ * (r_ - theta_) - K_d_ * theta_dot_; }
    void do_step(double, double) override {}

private:
    double K_p_ = 100.0;
    double K_d_ = 2.0;
    double r_ = 0.0, theta_ = 0.0, theta_dot_ = 0.0;
    double V_m_ = 0.0;
};

} // namespace

flm::fmu::model_info flm::fmu::describe_model() {
    return flm::controllers::controller_info("flm_pd", "PD controller of the paper (Eq. 8, Table 2)");
}

std::unique_ptr<flm::fmu::model> flm::fmu::create_model(model_context ctx) {
    return std::make_unique<pd_controller>(std::move(ctx));
}
