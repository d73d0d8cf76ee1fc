// flm_hinf_designed: flm-fmu's robust H-infinity controller, synthesised inside the FMU
// (gamma iteration, X_inf and Y_inf Riccati equations, Glover-Doyle central controller,
// Eq. 9-15 corrected as docs/paper-notes.md says) from a well-posed generalised plant built on the plant
// model at L_design. Measurements: r, theta, alpha, theta_dot, alpha_dot; u = V_m.

#include "controller_model.hpp"
#include "flm/design/flm_designs.hpp"

namespace {

class hinf_designed_controller final : public flm::controllers::controller_model {
public:
    explicit hinf_designed_controller(flm::fmu::model_context ctx) : controller_model(std::move(ctx)) {
        declare_design_plant(p_, flm::design::flm_hinf_L_design);
        parameter("w_theta", &w_.w_theta).unit("1/rad").min(0).describe("Weight on the hub tracking error");
        parameter("w_alpha", &w_.w_alpha).unit("1/rad").min(0).describe("Weight on the link deflection");
        parameter("w_theta_dot", &w_.w_theta_dot).min(0).describe("Weight on the hub velocity (s/rad)");
        parameter("w_alpha_dot", &w_.w_alpha_dot).min(0).describe("Weight on the deflection rate (s/rad)");
        parameter("w_u", &w_.w_u).min(0).describe("Weight on the motor voltage (1/V)");
        parameter("w_d", &w_.w_d).min(0).describe("Input-disturbance weight (V), robustness channel");
        parameter("w_link", &w_.w_link)
            .min(0)
            .describe("Link-equation disturbance weight (length uncertainty)");
        parameter("n_th", &w_.n_th).unit("rad").min(0).describe("Hub-angle measurement-noise weight");
        parameter("n_al", &w_.n_al).unit("rad").min(0).describe("Deflection measurement-noise weight");
        parameter("n_vel", &w_.n_vel).unit("rad/s").min(0).describe("Velocity measurement-noise weight");
        parameter("delta", &w_.delta).min(0).describe("Final gamma = (1 + delta) gamma_opt");
        calculated_parameter("gamma", &gamma_).describe("H-infinity level of the final design");
        calculated_parameter("gamma_opt", &gamma_opt_).describe("Estimated optimal H-infinity level");
        // The synthesised controller itself, so that users and tests can inspect it.
        using flm::fmu::declared_as;
        matrix_variables(declared_as::calculated_parameter, "A_k", k_.A)
            .describe("Designed controller matrix A_k");
        matrix_variables(declared_as::calculated_parameter, "B_k", k_.B)
            .describe("Designed controller matrix B_k (columns r, theta, alpha, theta_dot, alpha_dot)");
        vector_variables(declared_as::calculated_parameter, "C_k", k_.C).describe("Designed controller C_k");
        input("r", &y_[0]).unit("rad").describe("Reference hub angle");
        input("theta", &y_[1]).unit("rad").describe("Measured hub angle");
        input("alpha", &y_[2]).unit("rad").describe("Measured link deflection");
        input("theta_dot", &y_[3]).unit("rad/s").describe("Measured hub velocity");
        input("alpha_dot", &y_[4]).unit("rad/s").describe("Measured deflection velocity");
        // The central controller has D_k = 0: V_m depends on the inputs only through its state.
        output("V_m", &V_m_).unit("V").describe("Motor voltage C_k x_k");
        vector_variables(declared_as::local, "x_k", x_k_).describe("Controller state");
    }

    void update_parameters() override {
        const auto d = flm::design::design_flm_hinf(w_, p_);
        k_.assign(d.controller);
        if (!k_.D.isZero(0.0))
            throw flm::fmu::error("the central controller must have D_k = 0");
        gamma_ = d.gamma;
        gamma_opt_ = d.gamma_opt_estimate;
        if (initializing())
            x_k_.setZero();
    }
    void update_outputs() override { V_m_ = k_.output(x_k_, y_); }
    void do_step(double, double h) override { k_.step(x_k_, y_, h); }

private:
    flm::plant::plant_parameters p_;
    flm::design::hinf_design_weights w_;
    double gamma_ = 0.0, gamma_opt_ = 0.0;
    Eigen::Matrix<double, 5, 1> y_ = Eigen::Matrix<double, 5, 1>::Zero();
    double V_m_ = 0.0;
    Eigen::Vector4d x_k_ = Eigen::Vector4d::Zero();
    flm::controllers::held_lti<4, 5> k_;
};

} // namespace

flm::fmu::model_info flm::fmu::describe_model() {
    return flm::controllers::controller_info(
        "flm_hinf_designed",
        "flm-fmu's robust H-infinity controller, synthesised in the FMU (gamma iteration, Glover-Doyle)");
}

std::unique_ptr<flm::fmu::model> flm::fmu::create_model(model_context ctx) {
    return std::make_unique<hinf_designed_controller>(std::move(ctx));
}
