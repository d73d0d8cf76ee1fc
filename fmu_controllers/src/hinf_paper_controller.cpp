// flm_hinf_paper: the paper's printed H-infinity controller, Eq. 16, unpacked as Eq. 11
// (docs/paper-notes.md): x_k' = A_k x_k + B_k alpha, u = C_k x_k + D_k alpha. It cannot be re-derived
// (with alpha alone the hub angle is not detectable), so it is carried as the paper's data.

#include "controller_model.hpp"

namespace {

class hinf_paper_controller final : public flm::controllers::controller_model {
public:
    explicit hinf_paper_controller(flm::fmu::model_context ctx) : controller_model(std::move(ctx)) {
        declare_eq16(k_);
        input("r", &r_).unit("rad").describe(
            "Reference (unused by Eq. 16; kept for a uniform controller interface)");
        input("alpha", &alpha_).unit("rad").describe("Measured link deflection");
        output("V_m", &V_m_)
            .unit("V")
            .depends_on({"alpha"})
            .describe("Controller output C_k x_k + D_k alpha");
    }
    void update_parameters() override {
        k_.lti.invalidate();
        if (initializing())
            k_.x_k.setZero();
    }
    void update_outputs() override { V_m_ = k_.lti.output(k_.x_k, Eigen::Matrix<double, 1, 1>(alpha_)); }
    void do_step(double, double h) override { k_.lti.step(k_.x_k, Eigen::Matrix<double, 1, 1>(alpha_), h); }

private:
    flm::controllers::eq16_block k_;
    double r_ = 0.0, alpha_ = 0.0;
    double V_m_ = 0.0;
};

} // namespace

flm::fmu::model_info flm::fmu::describe_model() {
    return flm::controllers::controller_info(
        "flm_hinf_paper",
        "The paper's printed H-infinity central controller (Eq. 16), driven by the deflection alpha");
}

std::unique_ptr<flm::fmu::model> flm::fmu::create_model(model_context ctx) {
    return std::make_unique<hinf_paper_controller>(std::move(ctx));
}
