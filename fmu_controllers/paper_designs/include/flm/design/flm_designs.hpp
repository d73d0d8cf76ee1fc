#pragma once
// The flexible-link manipulator's designs: the paper's LQR (Eq. 4-7) and PD/H-infinity (Eq. 8, 16) closed
// loops, and flm-fmu's own robust H-infinity controller (design_flm_hinf).

#include <Eigen/Core>

#include "flm/design/hinf_synthesis.hpp"
#include "flm/plant/plant_parameters.hpp"

namespace flm::design {

/// A closed loop driven by the reference r (rad): xi' = A xi + B r, [theta; alpha; V_m] = C xi + D r.
/// xi = [theta, alpha, theta_dot, alpha_dot, controller states...].
struct closed_loop {
    Eigen::MatrixXd A;
    Eigen::MatrixXd B; ///< xi x 1
    Eigen::MatrixXd C; ///< 3 x xi: rows theta, alpha, V_m
    Eigen::MatrixXd D; ///< 3 x 1
};

/// Eq. (16) as printed, unpacked as in Eq. (11) (docs/paper-notes.md): A_k = rows/cols 1-4, B_k = column 5
/// rows 1-4, C_k = row 5 cols 1-4 = [-2 -0.025 -0.057 -0.030], D_k = 0; the measurement is alpha only. It is
/// DATA, not a design: with only alpha measured the hub angle (a pure integrator) is not detectable, so the
/// H-infinity problem of Sec. 5.2 is ill-posed and no solver can re-derive Eq. (16) (hinf_synthesis rejects
/// it: "(C2, A) detectable").
[[nodiscard]] state_space_controller paper_eq16_controller();

/// Eq. (7)-style LQR gain at the given parameters: Q = diag(300, 300, 0, 0), R = 1 (Eq. 6-7), 1 x 4.
[[nodiscard]] Eigen::RowVector4d paper_lqr_gain(const plant::plant_parameters& p_design);

/// LQR loop (Fig. 3): u = N r - K x with N = K(1) (docs/paper-notes.md), plant state_space(p).
[[nodiscard]] closed_loop lqr_closed_loop(const plant::plant_parameters& p, const Eigen::RowVector4d& K);

/// PD/H-infinity loop (Fig. 4, docs/paper-notes.md wiring): u = K_p (r - theta) - K_d theta_dot + u_hinf,
/// u_hinf = C_k x_k + D_k alpha, x_k' = A_k x_k + B_k alpha. Defaults: Table 2 (K_p = 100, K_d = 2), Eq. 16.
/// @throws std::invalid_argument if the controller does not have one input and one output.
[[nodiscard]] closed_loop pd_hinf_closed_loop(const plant::plant_parameters& p, double K_p = 100.0,
                                              double K_d = 2.0,
                                              const state_space_controller& hinf = paper_eq16_controller());

/// Weights of flm-fmu's robust H-infinity design (future FMU parameters). Generalised plant (Eq. 9) on
/// state_space(p_design), in error coordinates x~ = x - [r 0 0 0] (A's first column is zero, so
/// x~' = A x~ + B u and the reference needs no extra state; zero steady-state error follows from stability):
///   w = [d_u, d_link, n_theta, n_alpha, n_theta_dot, n_alpha_dot]
///   x~' = A x~ + B (u + w_d d_u) + w_link e4 d_link
///   z = [w_theta x~1, w_alpha x~2, w_theta_dot x~3, w_alpha_dot x~4, w_u u]
///   y = [x~1 + n_th n_theta, x~2 + n_al n_alpha, x~3 + n_vel n_theta_dot, x~4 + n_vel n_alpha_dot]
/// Justification of each weight (defaults; goes into the README). Found by iterating against the acceptance
/// tests (tests/unit/design/flm_designs_test.cpp) with the controller designed once at flm_hinf_L_design:
/// - w_theta = 3 (1/rad): hub tracking error. With w_u = 1 it sets the hub loop's proportional action near
///   3 V/rad (the LQR of Eq. 7 has 17.3): a rigid-mode bandwidth of a few rad/s, enough for 2 % settling
///   within 2 s yet far below the link mode (27-36 rad/s over 100-50 cm), so the link is barely excited.
///   This, not a large gain, is what keeps alpha small (docs/paper-notes.md bound) and the loop robust to L.
/// - w_alpha = 8 (1/rad): deflection; penalises the link mode directly (vibration suppression). It is also
///   the output side of the length-uncertainty channel (with w_link).
/// - w_theta_dot = 0.9 (s/rad): hub velocity; damps the rigid mode, whose plant pole moves from -16.7 (50 cm)
///   to -3.6 rad/s (100 cm). It keeps the overshoot at 100 cm below 10 % (7 %).
/// - w_alpha_dot = 0.4 (s/rad): deflection rate; damps the link mode, the one that loses damping at 50 cm
///   (min damping ratio 0.31 there).
/// - w_u = 1 (1/V): motor voltage. Peak |V_m| for a 1 rad step is about 1.9 V, well inside +-10 V.
/// - w_d = 1: disturbance at the motor input (V), the classical input-multiplicative robustness channel;
///   it also makes the hub integrator's mode excited by w (j-omega rank condition of the Y equation).
/// - w_link = 80: additive disturbance in the link equation (row 4 of A), the direction in which the length
///   uncertainty enters: A(4,2) = -K_s (J_eq + J_link)/(J_eq J_link) goes from -1282 (50 cm) to -750
///   (100 cm), i.e. a perturbation delta * alpha in row 4. With gamma = 5.55 > 1 this is a shaping weight,
///   not a small-gain certificate: robustness over 50-100 cm is verified by the acceptance tests. 80 is what
///   gives the link-mode damping margin at 50 cm.
/// - n_th = n_al = 0.05 rad, n_vel = 0.5 rad/s: measurement-noise weights (encoders and differentiated
///   velocities). Smaller values make the observer in the central controller faster (poles beyond
///   -2000 rad/s at 0.01/0.05, too fast for a 2 ms FMU step); these keep its poles within about 215 rad/s
///   while every closed-loop Re(lambda) stays <= -2.4.
/// - delta = 0.05: gamma = 1.05 gamma_opt, away from the optimum where (I - gamma^-2 Y X) is near singular.
struct hinf_design_weights {
    double w_theta = 3.0;
    double w_alpha = 8.0;
    double w_theta_dot = 0.9;
    double w_alpha_dot = 0.4;
    double w_u = 1.0;
    double w_d = 1.0;
    double w_link = 80.0;
    double n_th = 0.05;
    double n_al = 0.05;
    double n_vel = 0.5;
    double delta = 0.05; ///< final gamma = (1 + delta) gamma_opt
};

/// Link length the robust controller is designed at (m). 0.65 m sits near the middle of the range of
/// A(4,2) over 50-100 cm in the stiffness sense (K_s/J_link goes 608 -> 77), so the model error is split
/// between the two ends (with the first weight set tried, 0.75 m left the 50 cm link mode at damping 0.07).
inline constexpr double flm_hinf_L_design = 0.65;

/// flm-fmu's robust controller. Input vector y = [r, theta, alpha, theta_dot, alpha_dot] (rad, rad/s),
/// output V_m (V): x_k' = A_k x_k + B_k y, V_m = C_k x_k + D_k y (D_k = 0). The velocities are measured, as
/// the paper's LQR assumes (the plant FMU outputs them; the rig derives them from its encoders): the
/// design then stays close to full-state feedback, whose robustness over 50-100 cm the acceptance tests
/// confirm. A variant measuring theta and alpha only was not explored.
/// The reference enters as the error theta - r (one degree of freedom, built into the first column of B_k).
struct flm_hinf_design {
    state_space_controller controller; ///< 5 inputs, 1 output
    double gamma = 0.0;
    double gamma_opt_estimate = 0.0;
    hinf_design_weights weights;
    double L_design = 0.0;
    hinf_result synthesis; ///< X_inf, Y_inf and the gamma log, for inspection
};

/// The generalised plant of hinf_design_weights at p_design (exposed for tests and inspection).
/// @throws std::invalid_argument if a weight is not positive and finite (or a parameter is invalid).
[[nodiscard]] generalised_plant flm_generalised_plant(const hinf_design_weights& w,
                                                      const plant::plant_parameters& p_design);

/// Eq. (9)-(15) on flm_generalised_plant: our robust controller, designed once at p_design.
/// @throws std::invalid_argument for a bad weight; design_error if the synthesis fails.
[[nodiscard]] flm_hinf_design design_flm_hinf(const hinf_design_weights& w,
                                              const plant::plant_parameters& p_design);

/// Closed loop of state_space(p) with a controller whose input is [r, theta, alpha, theta_dot, alpha_dot]
/// and output V_m (e.g. flm_hinf_design::controller). @throws std::invalid_argument on wrong sizes.
[[nodiscard]] closed_loop controller_closed_loop(const plant::plant_parameters& p,
                                                 const state_space_controller& K);

} // namespace flm::design
