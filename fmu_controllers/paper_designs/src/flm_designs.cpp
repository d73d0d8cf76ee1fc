#include "flm/design/flm_designs.hpp"

#include <cmath>
#include <string>

#include "flm/design/checks.hpp"
#include "flm/design/lqr.hpp"
#include "flm/plant/state_space.hpp"

namespace flm::design {

state_space_controller paper_eq16_controller() {
    // Printed values of Eq. (16); not derivable (see the header), so carried as data.
    state_space_controller K;
    K.A_k.resize(4, 4);
    K.A_k << 0.0, 1.915, 1.0, 0.0,          //
        0.0, -41.083, 0.0, 1.0,             //
        -123.465, 671.995, -38.683, -1.844, //
        123.465, -1279.57, 38.683, 1.844;
    K.B_k.resize(4, 1);
    K.B_k << -1.915, 41.083, -0.465, -0.659;
    K.C_k.resize(1, 4);
    K.C_k << -2.0, -0.025, -0.057, -0.030;
    K.D_k = Eigen::MatrixXd::Zero(1, 1);
    return K;
}

Eigen::RowVector4d paper_lqr_gain(const plant::plant_parameters& p_design) {
    const plant::state_space_model m = plant::state_space(p_design);
    const Eigen::Vector4d q(300.0, 300.0, 0.0, 0.0); // Eq. (6)-(7)
    const lqr_result r = lqr(m.A, m.B, q.asDiagonal().toDenseMatrix(), Eigen::MatrixXd::Identity(1, 1));
    return r.K.row(0);
}

namespace {
closed_loop make_outputs(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::RowVectorXd& u_row,
                         double u_from_r) {
    closed_loop cl;
    cl.A = A;
    cl.B = B;
    cl.C = Eigen::MatrixXd::Zero(3, A.cols());
    cl.C(0, 0) = 1.0;
    cl.C(1, 1) = 1.0;
    cl.C.row(2) = u_row;
    cl.D = Eigen::MatrixXd::Zero(3, 1);
    cl.D(2, 0) = u_from_r;
    return cl;
}
} // namespace

closed_loop lqr_closed_loop(const plant::plant_parameters& p, const Eigen::RowVector4d& K) {
    const plant::state_space_model m = plant::state_space(p);
    const double N = K(0); // docs/paper-notes.md: N = K(1) makes x = [r 0 0 0] the equilibrium
    return make_outputs(m.A - m.B * K, m.B * N, -K, N);
}

closed_loop pd_hinf_closed_loop(const plant::plant_parameters& p, double K_p, double K_d,
                                const state_space_controller& hinf) {
    require_square(hinf.A_k, "A_k of the PD/H-infinity controller", true);
    const Eigen::Index nk = hinf.A_k.rows();
    require_size(hinf.B_k, nk, 1, "B_k of the PD/H-infinity controller (input alpha)");
    require_size(hinf.C_k, 1, nk, "C_k of the PD/H-infinity controller (output u_hinf)");
    require_size(hinf.D_k, 1, 1, "D_k of the PD/H-infinity controller");
    // The same law on y = [r, theta, alpha, theta_dot, alpha_dot]: V_m = K_p (r - theta) - K_d theta_dot
    // + C_k x_k + D_k alpha, x_k' = A_k x_k + B_k alpha.
    state_space_controller k;
    k.A_k = hinf.A_k;
    k.B_k = Eigen::MatrixXd::Zero(nk, 5);
    k.B_k.col(2) = hinf.B_k;
    k.C_k = hinf.C_k;
    k.D_k.resize(1, 5);
    k.D_k << K_p, -K_p, hinf.D_k(0, 0), -K_d, 0.0;
    return controller_closed_loop(p, k);
}

closed_loop controller_closed_loop(const plant::plant_parameters& p, const state_space_controller& K) {
    require_square(K.A_k, "A_k", true);
    const Eigen::Index nk = K.A_k.rows();
    require_size(K.B_k, nk, 5, "B_k (inputs [r, theta, alpha, theta_dot, alpha_dot])");
    require_size(K.C_k, 1, nk, "C_k (output V_m)");
    require_size(K.D_k, 1, 5, "D_k");
    const plant::state_space_model m = plant::state_space(p);
    Eigen::RowVectorXd u_row(4 + nk); // u = D_x x + C_k x_k + D_r r
    u_row << K.D_k.rightCols(4), K.C_k;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4 + nk, 4 + nk);
    A.topLeftCorner(4, 4) = m.A;
    A.topRows(4) += m.B * u_row;
    A.bottomLeftCorner(nk, 4) = K.B_k.rightCols(4);
    A.bottomRightCorner(nk, nk) = K.A_k;
    Eigen::MatrixXd B(4 + nk, 1);
    B << m.B * K.D_k(0, 0), K.B_k.col(0);
    return make_outputs(A, B, u_row, K.D_k(0, 0));
}

generalised_plant flm_generalised_plant(const hinf_design_weights& w,
                                        const plant::plant_parameters& p_design) {
    for (const double v : {w.w_theta, w.w_alpha, w.w_theta_dot, w.w_alpha_dot, w.w_u, w.w_d, w.w_link, w.n_th,
                           w.n_al, w.n_vel}) {
        if (!(std::isfinite(v) && v > 0.0)) {
            throw std::invalid_argument(
                "flm::design::flm_generalised_plant: every weight must be positive and "
                "finite, got " +
                std::to_string(v));
        }
    }
    const plant::state_space_model m = plant::state_space(p_design);
    generalised_plant P;
    P.A = m.A;
    P.B1 = Eigen::MatrixXd::Zero(4, 6);
    P.B1.col(0) = w.w_d * m.B;
    P.B1(3, 1) = w.w_link;
    P.B2 = m.B;
    P.C1 = Eigen::MatrixXd::Zero(5, 4);
    P.C1.topRows(4) = Eigen::Vector4d(w.w_theta, w.w_alpha, w.w_theta_dot, w.w_alpha_dot).asDiagonal();
    P.D12 = Eigen::MatrixXd::Zero(5, 1);
    P.D12(4, 0) = w.w_u;
    P.C2 = Eigen::MatrixXd::Identity(4, 4);
    P.D21 = Eigen::MatrixXd::Zero(4, 6);
    P.D21.rightCols(4) = Eigen::Vector4d(w.n_th, w.n_al, w.n_vel, w.n_vel).asDiagonal();
    P.D11 = Eigen::MatrixXd::Zero(5, 6);
    P.D22 = Eigen::MatrixXd::Zero(4, 1);
    return P;
}

flm_hinf_design design_flm_hinf(const hinf_design_weights& w, const plant::plant_parameters& p_design) {
    hinf_options opt;
    opt.delta = w.delta;
    flm_hinf_design d;
    d.synthesis = hinf_synthesis(flm_generalised_plant(w, p_design), opt);
    d.gamma = d.synthesis.gamma;
    d.gamma_opt_estimate = d.synthesis.gamma_opt_estimate;
    d.weights = w;
    d.L_design = p_design.L;
    // Measurements of the design are x~ = [theta - r, alpha, theta_dot, alpha_dot]; expand to
    // [r, theta, alpha, theta_dot, alpha_dot]: the r column is minus the theta column.
    const state_space_controller& K = d.synthesis.controller;
    const Eigen::Index nk = K.A_k.rows();
    d.controller.A_k = K.A_k;
    d.controller.B_k.resize(nk, 5);
    d.controller.B_k << -K.B_k.col(0), K.B_k;
    d.controller.C_k = K.C_k;
    d.controller.D_k.resize(1, 5);
    d.controller.D_k << -K.D_k(0, 0), K.D_k;
    return d;
}

} // namespace flm::design
