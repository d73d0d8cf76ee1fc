#include "controller_model.hpp"

#include <stdexcept>

#include "flm/design/flm_designs.hpp"
#include "flm/design/zoh.hpp"
#include "flm/plant/table1_variables.hpp"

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
        const auto z = design::zoh_discretise(A, B, h); // exact for the held input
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
    plant::declare_table1(
        variables(), p,
        {"Plant for the design: ", "L_design",
         "Link length the controller is designed for; the design is kept for other plant lengths"});
}

void controller_model::declare_eq16(eq16_block& b) {
    matrix_parameter("A_k", b.lti.A).describe("Eq. 16 controller matrix A_k (paper's printed value)");
    vector_parameter("B_k", b.lti.B).describe("Eq. 16 input matrix B_k (alpha)");
    vector_parameter("C_k", b.lti.C).describe("Eq. 16 output matrix C_k (= F)");
    parameter("D_k", &b.lti.D(0, 0)).describe("Eq. 16 feedthrough (0 for the central controller)");
    vector_variables(fmu::declared_as::local, "x_k", b.x_k).describe("Eq. 16 controller state");
}

} // namespace flm::controllers
