#pragma once
// Test helpers independent of the library under test: a frequency sweep of sigma_max and a message matcher.

#include <cmath>
#include <complex>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace flm::design::test {

/// max over a log grid [w_lo, w_hi] (points samples, plus omega = 0) of sigma_max(C (jwI - A)^-1 B + D),
/// computed here with a dense complex solve, not with flm::design. A lower bound of the H-infinity norm.
inline double sweep_sigma_max(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                              const Eigen::MatrixXd& D, double w_lo = 1e-3, double w_hi = 1e4,
                              int points = 4000) {
    double best = 0.0;
    for (int k = -1; k < points; ++k) {
        const double w = k < 0 ? 0.0 : w_lo * std::pow(w_hi / w_lo, k / static_cast<double>(points - 1));
        Eigen::MatrixXcd M = std::complex<double>(0.0, w) * Eigen::MatrixXcd::Identity(A.rows(), A.rows()) -
                             A.cast<std::complex<double>>();
        const Eigen::MatrixXcd G =
            C.cast<std::complex<double>>() * M.fullPivLu().solve(B.cast<std::complex<double>>()) +
            D.cast<std::complex<double>>();
        best = std::max(best, Eigen::JacobiSVD<Eigen::MatrixXcd>(G).singularValues()(0));
    }
    return best;
}

/// Runs f, expects an exception of type E whose what() contains `needle`.
template <class E, class F> void expect_throw_with(F&& f, const std::string& needle) {
    try {
        f();
        ADD_FAILURE() << "expected an exception containing \"" << needle << "\"";
    } catch (const E& e) {
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message was: " << e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type; message: " << e.what();
    }
}

} // namespace flm::design::test
