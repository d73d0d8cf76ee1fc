#pragma once
// The paper's study as a list of runs: {LQR, PD-Hinf, Hinf-designed, PD} x L {0.50, 0.75, 1.00 m}
// x {no disturbance, theta jumps +0.5 rad at t = 2 s}. Run ids name the generated .ssp files
// (build/examples/paper/<run_id>.ssp) and the result files (results/<run_id>.csv).

#include <string>
#include <string_view>
#include <vector>

namespace flm::paper {

/// Sec. 7.2 reading of docs/paper-notes.md: theta jumps by this angle at this time (plant parameters).
inline constexpr double paper_disturbance_time = 2.0;
inline constexpr double paper_disturbance_angle = 0.5;

struct paper_run {
    std::string run_id;         ///< e.g. "LQR_L050_nodist", "PD-Hinf_L100_dist"
    std::string controller;     ///< "LQR", "PD-Hinf", "Hinf-designed", "PD"
    std::string controller_fmu; ///< modelIdentifier: flm_lqr, flm_pd_hinf, flm_hinf_designed, flm_pd
    double L_m = 0.5;
    std::string L_tag; ///< "L050", "L075", "L100" (the condition ids of paper_values.csv)
    bool disturbance = false;
};

/// The four controllers in report order; the first two are the paper's.
[[nodiscard]] const std::vector<std::string>& paper_controllers();
/// The modelIdentifier of a controller name. @throws std::invalid_argument for an unknown name
[[nodiscard]] std::string controller_fmu_of(std::string_view controller);
/// "L050" for 0.50 m (rounded to cm).
[[nodiscard]] std::string length_tag(double L_m);
/// "<controller>_<L tag>_<dist|nodist>".
[[nodiscard]] std::string make_run_id(std::string_view controller, double L_m, bool disturbance);

/// All 24 runs: controller-major (paper_controllers() order), then L, then no disturbance before disturbance.
[[nodiscard]] std::vector<paper_run> paper_runs();

/// The runs whose controller is in `controllers` and whose L (to the cm) is in `lengths`; an empty list
/// keeps everything. Order preserved. @throws std::invalid_argument naming an unknown controller or a
/// length that is not one of 0.50, 0.75, 1.00
[[nodiscard]] std::vector<paper_run> select_runs(const std::vector<paper_run>& runs,
                                                 const std::vector<std::string>& controllers,
                                                 const std::vector<double>& lengths);

} // namespace flm::paper
