#include "controller_model.hpp"

#include <stdexcept>

#include "flm/design/flm_designs.hpp"
#include "flm/plant/zoh.hpp"

namespace flm::controllers {

template <int N, int M> void held_lti<N, M>::assign(const design::state_space_controller& k) {
    if (k.A_k.rows() != N || k.A_k.cols() != N || k.B_k.rows() != N || k.B_k.cols() != M ||
        k.C_k.rows() != 1 || k.C_k.cols() != N || k.D_k.rows() != 1 || k.D_k.cols() != M) {
        throw fmu::error("controller design has order " + std::to_string(k.A_k.rows()) + " with " +
                         std::to_string(k.B_k.cols()) + " inputs; this FMU carries order " +
                         std::to_string(N) + " with " + std::to_string(M) + " inputs");
    }
    A = k.A_k;
    B = k.B_k;
    C = k.C_k;
    D = k.D_k;
    invalidate();
}

template <int N, int M> void held_lti<N, M>::step(state& x, const input& y, double h) {
    if (h != h_) {
        const auto z = plant::zoh_discretise(A, B, h); // exact for the held input
        Phi_ = z.Phi;
        Gamma_ = z.Gamma;
        h_ = h;
    }
    x = Phi_ * x + Gamma_ * y;
    if (!x.allFinite())
        throw fmu::error("the controller state is no longer finite");
}

template class held_lti<4, 1>;
template class held_lti<4, 5>;

eq16_block::eq16_block() {
    lti.assign(design::paper_eq16_controller());
}

void controller_model::declare_design_plant(plant::plant_parameters& p, double L_design_default) {
    p.L = L_design_default;
    parameter("B_eq", &p.B_eq)
        .unit("N.m.s/rad")
        .min(0)
        .describe("Plant for the design: high-gear viscous damping");
    parameter("J_eq", &p.J_eq).unit("kg.m2").min(0).describe("Plant for the design: high-gear inertia");
    parameter("eta_m", &p.eta_m).min(0).max(1).describe("Plant for the design: motor efficiency");
    parameter("eta_g", &p.eta_g).min(0).max(1).describe("Plant for the design: gearbox efficiency");
    parameter("K_m", &p.K_m).unit("V.s/rad").min(0).describe("Plant for the design: back-emf constant");
    parameter("K_g", &p.K_g).min(0).describe("Plant for the design: high-gear ratio");
    parameter("K_t", &p.K_t).unit("N.m/A").min(0).describe("Plant for the design: motor torque constant");
    parameter("R_m", &p.R_m).unit("Ohm").min(0).describe("Plant for the design: armature resistance");
    parameter("M", &p.M).unit("kg/m").min(0).describe("Plant for the design: link mass per unit length");
    parameter("K_s", &p.K_s).unit("N.m/rad").min(0).describe("Plant for the design: link stiffness");
    parameter("L_design", &p.L)
        .unit("m")
        .display_unit("cm")
        .min(0)
        .describe("Link length the controller is designed for; the design is kept for other plant lengths");
}

void controller_model::declare_eq16(eq16_block& b) {
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            parameter("A_k[" + std::to_string(i + 1) + "," + std::to_string(j + 1) + "]", &b.lti.A(i, j))
                .describe("Eq. 16 controller matrix A_k (paper's printed value)");
        }
    }
    for (int i = 0; i < 4; ++i) {
        parameter("B_k[" + std::to_string(i + 1) + "]", &b.lti.B(i, 0))
            .describe("Eq. 16 input matrix B_k (alpha)");
    }
    for (int i = 0; i < 4; ++i) {
        parameter("C_k[" + std::to_string(i + 1) + "]", &b.lti.C(0, i))
            .describe("Eq. 16 output matrix C_k (= F)");
    }
    parameter("D_k", &b.lti.D(0, 0)).describe("Eq. 16 feedthrough (0 for the central controller)");
    for (int i = 0; i < 4; ++i) {
        local("x_k[" + std::to_string(i + 1) + "]", &b.x_k(i)).describe("Eq. 16 controller state");
    }
}

fmu::model_info controller_info(const std::string& id, const std::string& description) {
    fmu::model_info info;
    info.model_identifier = id;
    info.model_name = id;
    info.description = description;
    info.experiment = {0.0, 5.0, std::nullopt, 1e-4};
    return info;
}

} // namespace flm::controllers
