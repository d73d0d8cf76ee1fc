#pragma once
// An independent solution of the held-input plant for the accuracy tests: the exponential of the
// augmented matrix [[A, B, E], [0, 0, 0]] h in long double (64-bit mantissa, unit round-off 5.4e-20)
// by a Taylor series with scaling and squaring. It shares nothing with the code under test: not
// Eigen's Pade approximant (zoh_discretise), not double precision, not CVODE.

#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "flm/plant/state_space.hpp"

namespace flm::plant::test {

using ld = long double;
using matrix6 = Eigen::Matrix<ld, 6, 6>;
using vector4 = Eigen::Matrix<ld, 4, 1>;

/// exp(M) for a 6 x 6 long double matrix: M / 2^s with |M / 2^s|_1 <= 1/2, the Taylor series to
/// round-off (at most 30 terms: 0.5^30 / 30! is far below 1e-19), then s squarings.
inline matrix6 expm_taylor(const matrix6& M) {
    const ld norm = M.cwiseAbs().colwise().sum().maxCoeff();
    int s = 0;
    if (norm > 0.5L)
        s = static_cast<int>(std::ceil(std::log2(static_cast<double>(norm / 0.5L))));
    const matrix6 X = M / std::ldexp(1.0L, s);
    matrix6 sum = matrix6::Identity();
    matrix6 term = matrix6::Identity();
    for (int k = 1; k <= 30; ++k) {
        term = (term * X / static_cast<ld>(k)).eval();
        sum += term;
        if (term.cwiseAbs().maxCoeff() <= 1e-22L * sum.cwiseAbs().maxCoeff())
            break;
    }
    for (int i = 0; i < s; ++i)
        sum = (sum * sum).eval();
    return sum;
}

/// x(t + h) = Phi(h) x(t) + Gamma(h) [V_m; tau_d] in long double.
class reference_plant {
public:
    reference_plant(const state_space_model& m, double h) {
        matrix6 M = matrix6::Zero();
        M.topLeftCorner<4, 4>() = m.A.cast<ld>() * static_cast<ld>(h);
        M.block<4, 1>(0, 4) = m.B.cast<ld>() * static_cast<ld>(h);
        M.block<4, 1>(0, 5) = m.E.cast<ld>() * static_cast<ld>(h);
        const matrix6 E = expm_taylor(M);
        Phi_ = E.topLeftCorner<4, 4>();
        Gamma_ = E.topRightCorner<4, 2>();
    }
    [[nodiscard]] vector4 step(const vector4& x, double V_m, double tau_d) const {
        return Phi_ * x + Gamma_ * Eigen::Matrix<ld, 2, 1>(V_m, tau_d);
    }

private:
    Eigen::Matrix<ld, 4, 4> Phi_;
    Eigen::Matrix<ld, 4, 2> Gamma_;
};

} // namespace flm::plant::test
