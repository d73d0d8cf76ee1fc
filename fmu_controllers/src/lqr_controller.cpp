// flm_lqr: the paper's LQR (Sec. 4, Fig. 3), designed inside the FMU from its parameters:
//   K = R^-1 B' P with A'P + PA - P B R^-1 B' P + Q = 0       (Eq. 4-5), Q = diag(q_1..q_4) (Eq. 6)
//   V_m = N r - K x,  N = K_1 (removes the steady-state error, docs/paper-notes.md)
// The design uses the plant at L_design (0.50 m, as the paper) and is kept for longer links.

#include "controller_model.hpp"
#include "flm/design/lqr.hpp"
#include "flm/plant/state_space.hpp"

namespace {

class lqr_controller final : public flm::controllers::controller_model {
public:
    explicit lqr_controller(flm::fmu::model_context ctx) : controller_model(std::move(ctx)) {
        declare_design_plant(p_, 0.5);
        parameter("q_1", &q_[0]).min(0).describe("Eq. 6 state weight on theta (paper: 300)");
        parameter("q_2", &q_[1]).min(0).describe("Eq. 6 state weight on alpha (paper: 300)");
        parameter("q_3", &q_[2]).min(0).describe("Eq. 6 state weight on theta_dot (paper: 0)");
        parameter("q_4", &q_[3]).min(0).describe("Eq. 6 state weight on alpha_dot (paper: 0)");
        parameter("R", &R_).min(0).describe("Eq. 5 input weight (paper: 1)");
        vector_variables(flm::fmu::declared_as::calculated_parameter, "K", K_,
                         flm::fmu::index_style::subscript)
            .describe("Eq. 4 LQR gain, designed from the parameters");
        calculated_parameter("N", &N_).unit("V/rad").describe("Reference gain N = K_1");
        input("r", &r_).unit("rad").describe("Reference hub angle");
        input("theta", &x_[0]).unit("rad").describe("Measured hub angle");
        input("alpha", &x_[1]).unit("rad").describe("Measured link deflection");
        input("theta_dot", &x_[2]).unit("rad/s").describe("Measured hub velocity");
        input("alpha_dot", &x_[3]).unit("rad/s").describe("Measured deflection velocity");
        output("V_m", &V_m_)
            .unit("V")
            .depends_on({"r", "theta", "alpha", "theta_dot", "alpha_dot"})
            .describe("Motor voltage N r - K x");
    }

    void update_parameters() override {
        const auto ss = flm::plant::state_space(p_);
        const Eigen::Matrix4d Q = q_.asDiagonal();
        const Eigen::Matrix<double, 1, 1> R(R_);
        const auto res = flm::design::lqr(ss.A, ss.B, Q, R);
        K_ = res.K.row(0).transpose();
        N_ = K_[0];
    }
    void update_outputs() override { V_m_ = N_ * r_ - K_.dot(x_); }
    void do_step(double, double) override {} // static gain: outputs follow the inputs

private:
    flm::plant::plant_parameters p_;
    Eigen::Vector4d q_{300.0, 300.0, 0.0, 0.0};
    double R_ = 1.0;
    Eigen::Vector4d K_ = Eigen::Vector4d::Zero();
    double N_ = 0.0;
    double r_ = 0.0;
    Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
    double V_m_ = 0.0;
};

} // namespace

flm::fmu::model_info flm::fmu::describe_model() {
    return flm::controllers::controller_info(
        "flm_lqr", "LQR of the paper (Eq. 4-7), designed in the FMU by solving the Riccati equation");
}

std::unique_ptr<flm::fmu::model> flm::fmu::create_model(model_context ctx) {
    return std::make_unique<lqr_controller>(std::move(ctx));
}
