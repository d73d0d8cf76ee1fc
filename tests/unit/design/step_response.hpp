#pragma once
// Test helper: exact step response of a closed_loop (zero-order hold of a constant r is exact for a step)
// on the paper's grid (2 ms, 0..5 s, 2501 samples; docs/paper-notes.md), and the metrics of the acceptance
// tests.

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include "flm/design/flm_designs.hpp"

namespace flm::design::test {

struct step_metrics {
    double settling_time = 0.0; ///< last time |theta - 1| > 2 % (s); the first sample after it
    double overshoot = 0.0;     ///< (max theta - 1) / 1, in %
    double ess = 0.0;           ///< theta(5 s) - 1
    double alpha_p2p = 0.0;     ///< max alpha - min alpha (rad)
    double peak_u = 0.0;        ///< max |V_m| (V)
};

struct pole_metrics {
    double max_re = 0.0;      ///< spectral abscissa
    double min_damping = 1.0; ///< min over complex poles of -Re/|lambda| (1 for real poles)
};

inline pole_metrics poles(const Eigen::MatrixXd& A) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
    pole_metrics pm;
    pm.max_re = -1e300;
    for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
        const std::complex<double> l = es.eigenvalues()(i);
        pm.max_re = std::max(pm.max_re, l.real());
        pm.min_damping = std::min(pm.min_damping, -l.real() / std::abs(l));
    }
    return pm;
}

/// theta, alpha, V_m samples of a unit step in r, h = 2 ms, 2501 samples.
inline step_metrics unit_step(const closed_loop& cl, double h = 0.002, int samples = 2501) {
    const Eigen::Index n = cl.A.rows();
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
    M.topLeftCorner(n, n) = cl.A * h;
    M.topRightCorner(n, 1) = cl.B * h;
    const Eigen::MatrixXd Phi = M.exp();
    const Eigen::MatrixXd Ad = Phi.topLeftCorner(n, n);
    const Eigen::VectorXd Bd = Phi.topRightCorner(n, 1);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    step_metrics s;
    double th_max = -1e300, al_min = 1e300, al_max = -1e300;
    double last_out = 0.0;
    for (int k = 0; k < samples; ++k) {
        const Eigen::Vector3d y = cl.C * x + cl.D.col(0);
        const double t = h * k;
        th_max = std::max(th_max, y(0));
        al_min = std::min(al_min, y(1));
        al_max = std::max(al_max, y(1));
        s.peak_u = std::max(s.peak_u, std::abs(y(2)));
        if (std::abs(y(0) - 1.0) > 0.02) {
            last_out = t + h;
        }
        s.ess = y(0) - 1.0;
        x = Ad * x + Bd;
    }
    s.settling_time = last_out;
    s.overshoot = 100.0 * std::max(0.0, th_max - 1.0);
    s.alpha_p2p = al_max - al_min;
    return s;
}

} // namespace flm::design::test
