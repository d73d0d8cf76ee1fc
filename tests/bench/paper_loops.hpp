#pragma once
// The input trajectory both plant benchmarks drive (tests/unit/plant/bench_cvode.cpp through the
// integrator, tests/bench/fmu_step_bench.cpp through the FMU), so that their figures compare like for
// like: the paper's runs, a 1 rad step reference at t = 0 on the 50 cm plant, the controller's voltage
// computed from the plant's state at every 0.1 ms communication point and held over the step, 0 to 5 s,
// then the run starts again from rest.

#include <array>

namespace flm::bench {

/// A static state-feedback law V_m = N r - K x of the paper.
struct paper_loop {
    const char* name;
    std::array<double, 4> K; ///< on [theta, alpha, theta_dot, alpha_dot]
    double N;                ///< reference gain
};

/// flm_lqr's design at 50 cm (Eq. 4-7 on the physical plant, docs/paper-notes.md), N = K_1.
inline constexpr paper_loop lqr_loop{"LQR", {17.3205, -7.886, 0.827, 0.328}, 17.3205};
/// Table 2's PD: V_m = K_p (r - theta) - K_d theta_dot, K_p = 100, K_d = 2.
inline constexpr paper_loop pd_loop{"PD", {100.0, 0.0, 2.0, 0.0}, 100.0};

inline constexpr double reference = 1.0;     ///< rad, from t = 0
inline constexpr double step = 1e-4;         ///< s, the paper's communication step
inline constexpr long steps_per_run = 50000; ///< 5 s

[[nodiscard]] inline double voltage(const paper_loop& l, const double x[4]) {
    return l.N * reference - (l.K[0] * x[0] + l.K[1] * x[1] + l.K[2] * x[2] + l.K[3] * x[3]);
}

} // namespace flm::bench
