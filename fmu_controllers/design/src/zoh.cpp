#include "flm/design/zoh.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

namespace flm::design {

zoh_result zoh_discretise(const Eigen::Ref<const Eigen::MatrixXd>& A,
                          const Eigen::Ref<const Eigen::MatrixXd>& B, double h) {
    // Checks first, so that nothing below can reach an eigen_assert (which aborts).
    if (A.rows() == 0 || A.rows() != A.cols()) {
        throw std::invalid_argument("zoh_discretise: A must be square and non-empty, got " +
                                    std::to_string(A.rows()) + "x" + std::to_string(A.cols()));
    }
    if (B.rows() != A.rows()) {
        throw std::invalid_argument("zoh_discretise: B must have as many rows as A (" +
                                    std::to_string(A.rows()) + "), got " + std::to_string(B.rows()) + "x" +
                                    std::to_string(B.cols()));
    }
    if (!std::isfinite(h) || h <= 0.0) {
        throw std::invalid_argument("zoh_discretise: h must be finite and positive, got " +
                                    std::to_string(h));
    }
    if (!A.allFinite() || !B.allFinite()) {
        throw std::invalid_argument("zoh_discretise: A and B must have finite entries");
    }

    const Eigen::Index n = A.rows();
    const Eigen::Index m = B.cols();
    // exp([[A, B], [0, 0]] h) = [[Phi, Gamma], [0, I]] (Van Loan 1978): one Pade scaling-and-squaring
    // evaluation gives both blocks without inverting A, so singular A (integrators) is fine.
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
    M.topLeftCorner(n, n) = A * h;
    M.topRightCorner(n, m) = B * h;
    const Eigen::MatrixXd E = M.exp();

    zoh_result r;
    r.Phi = E.topLeftCorner(n, n);
    r.Gamma = E.topRightCorner(n, m);
    return r;
}

} // namespace flm::design
