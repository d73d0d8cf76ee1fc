// flm_pd_hinf: the paper's PD/H-infinity integrated controller (Fig. 4) in the wiring that is
// stable at every length (docs/paper-notes.md):
//   V_m = K_p (r - theta) - K_d theta_dot + u_hinf,   u_hinf from Eq. 16 driven by alpha.

#include "controller_model.hpp"

namespace {

class pd_hinf_controller final : public flm::controllers::controller_model {
public:
    explicit pd_hinf_controller(flm::fmu::model_context ctx) : controller_model(std::move(ctx)) {
        parameter("K_p", &K_p_).unit("V/rad").describe("Proportional gain (Table 2: 100)");
        parameter("K_d", &K_d_).describe("Derivative gain on the hub velocity, V.s/rad (Table 2: 2)");
        declare_eq16(k_);
        input("r", &r_).unit("rad").describe("Reference hub angle");
        input("theta", &theta_).unit("rad").describe("Measured hub angle");
        input("theta_dot", &theta_dot_).unit("rad/s").describe("Measured hub velocity");
        input("alpha", &alpha_).unit("rad").describe("Measured link deflection (drives Eq. 16)");
        output("V_m", &V_m_)
            .unit("V")
            .depends_on({"r", "theta", "theta_dot", "alpha"})
            .describe("Motor voltage K_p (r - theta) - K_d theta_dot + u_hinf");
        output("u_hinf", &u_hinf_).unit("V").depends_on({"alpha"}).describe("The H-infinity part's output");
    }
    void update_parameters() override {
        k_.lti.invalidate();
        if (initializing())
            k_.x_k.setZero();
    }
    void update_outputs() override {
        u_hinf_ = k_.lti.output(k_.x_k, Eigen::Matrix<double, 1, 1>(alpha_));
        V_m_ = K_p_ * (r_ - theta_) - K_d_ * theta_dot_ + u_hinf_;
    }
    void do_step(double, double h) override { k_.lti.step(k_.x_k, Eigen::Matrix<double, 1, 1>(alpha_), h); }

private:
    double K_p_ = 100.0;
    double K_d_ = 2.0;
    flm::controllers::eq16_block k_;
    double r_ = 0.0, theta_ = 0.0, theta_dot_ = 0.0, alpha_ = 0.0;
    double V_m_ = 0.0, u_hinf_ = 0.0;
};

} // namespace

flm::fmu::model_info flm::fmu::describe_model() {
    return flm::controllers::controller_info(
        "flm_pd_hinf",
        "PD/H-infinity integrated controller of the paper (Fig. 4): PD on the hub plus Eq. 16 on alpha");
}

std::unique_ptr<flm::fmu::model> flm::fmu::create_model(model_context ctx) {
    return std::make_unique<pd_hinf_controller>(std::move(ctx));
}
