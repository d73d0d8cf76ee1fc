#pragma once
// Reference loops for the coupling error of a co-simulated run, built from values read back
// from the FMUs:
//  - the continuous-time closed loop (no sampling at all): what co-simulation at step h costs;
//  - the exact sampled-data loop at the same step: plant ZOH over h with V_m held, controller ZOH over h
//    with its measurement held, and V_m(t_k) computed from the plant outputs at t_k (no delay). That is
//    the master's Gauss-Seidel order (master/README.md "Transfer order and delay"), so the difference
//    is the plant integrator's error alone.
// Both apply the paper's disturbance the way flm_plant does: theta jumps at t_d, right-continuously (a
// sample at t_d is post-jump; a step containing t_d is split there).

#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "flm/design/flm_designs.hpp"
#include "flm/plant/plant_parameters.hpp"

namespace flm::paper {

/// Every controller of the study in one form: y = [r, theta, alpha, theta_dot, alpha_dot],
/// x_k' = A_k x_k + B_k y, V_m = C_k x_k + D_k y. A static gain has n = 0 states.
struct loop_controller {
    Eigen::MatrixXd A_k; ///< n x n
    Eigen::MatrixXd B_k; ///< n x 5
    Eigen::MatrixXd C_k; ///< 1 x n
    Eigen::MatrixXd D_k; ///< 1 x 5
};

/// Reads a named variable of an FMU (a real, parameter or calculatedParameter).
using value_lookup = std::function<double(const std::string& name)>;

/// Names that controller_from_fmu() reads for a controller FMU (for the caller to fetch).
/// @throws std::invalid_argument for an unknown modelIdentifier
[[nodiscard]] std::vector<std::string> controller_readback_names(std::string_view controller_fmu);

/// The controller of a controller FMU from its read-back values: flm_lqr (K_1..K_4, N), flm_pd (K_p, K_d),
/// flm_pd_hinf (K_p, K_d, A_k[i,j], B_k[i], C_k[i], D_k; Eq. 16 driven by alpha), flm_hinf_designed
/// (A_k[i,j] 4x4, B_k[i,j] 4x5, C_k[i]). @throws std::invalid_argument for an unknown modelIdentifier
[[nodiscard]] loop_controller controller_from_fmu(std::string_view controller_fmu, const value_lookup& get);

/// Names of flm_plant read back by plant_from_fmu().
[[nodiscard]] const std::vector<std::string>& plant_readback_names();
/// Plant parameters (Table 1 and L) from flm_plant's read-back values.
[[nodiscard]] plant::plant_parameters plant_from_fmu(const value_lookup& get);

/// The continuous-time closed loop xi = [x; x_k], driven by r; C rows theta, alpha, V_m.
/// @throws std::invalid_argument on inconsistent controller sizes
[[nodiscard]] design::closed_loop continuous_loop(const plant::plant_parameters& p, const loop_controller& k);

/// Closed-loop eigenvalues (A of continuous_loop), sorted by real part, then imaginary part.
[[nodiscard]] std::vector<std::complex<double>> closed_loop_eigenvalues(const design::closed_loop& cl);

/// theta at t: jumps by `angle` at `time`.
struct theta_jump {
    double time = 2.0;
    double angle = 0.5;
};

struct loop_samples {
    std::vector<double> theta;
    std::vector<double> alpha;
    std::vector<double> V_m;
};

/// Continuous loop from xi(0) = 0 with r = r_value for t >= 0, sampled at `times` (increasing, >= 0).
[[nodiscard]] loop_samples continuous_response(const design::closed_loop& cl,
                                               const std::vector<double>& times, double r_value,
                                               std::optional<theta_jump> jump);

/// The master's step plan: `full_steps` steps of h (t_k = k h), then an optional shorter last step;
/// samples at k = 0, every `output_every` steps, and at the end.
struct sampled_plan {
    double h = 1e-4;
    long long full_steps = 0;
    double last_step = 0.0;
    long long output_every = 1;
};

/// The exact sampled-data loop from rest with r = r_value held, sampled as the master records.
[[nodiscard]] loop_samples sampled_data_response(const plant::plant_parameters& p, const loop_controller& k,
                                                 const sampled_plan& plan, double r_value,
                                                 std::optional<theta_jump> jump);

/// max over samples of max(|theta - theta_ref|, |alpha - alpha_ref|). @throws std::invalid_argument on
/// different lengths
[[nodiscard]] double max_state_difference(const std::vector<double>& theta, const std::vector<double>& alpha,
                                          const loop_samples& ref);

} // namespace flm::paper
