#include "flm/design/lqr.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include <Eigen/Cholesky>

#include "flm/design/checks.hpp"

namespace flm::design {

lqr_result lqr(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
               const Eigen::Ref<const Eigen::MatrixXd>& Q, const Eigen::Ref<const Eigen::MatrixXd>& R) {
    require_square(A, "A in lqr");
    const Eigen::Index n = A.rows();
    FLM_DESIGN_THROW_UNLESS(B.rows() == n && B.cols() > 0, "B must have as many rows as A and >= 1 column");
    const Eigen::Index m = B.cols();
    require_size(Q, n, n, "Q in lqr");
    require_size(R, m, m, "R in lqr");
    require_finite(A, "A in lqr");
    require_finite(B, "B in lqr");
    require_symmetric(Q, "Q in lqr");
    require_symmetric(R, "R in lqr");
    if (!is_positive_semidefinite(Q)) {
        throw std::invalid_argument("flm::design::lqr: Q must be positive semidefinite (min eigenvalue " +
                                    std::to_string(min_symmetric_eigenvalue(Q)) + ")");
    }
    const Eigen::MatrixXd Rs = 0.5 * (R + R.transpose());
    Eigen::LLT<Eigen::MatrixXd> llt(Rs);
    if (llt.info() != Eigen::Success || min_symmetric_eigenvalue(Rs) <= 1e-14 * std::max(1.0, Rs.norm())) {
        throw std::invalid_argument("flm::design::lqr: R must be positive definite (min eigenvalue " +
                                    std::to_string(min_symmetric_eigenvalue(Rs)) +
                                    "); every input needs a positive weight");
    }
    if (const auto mode =
            find_uncontrollable_mode(A, B, -stability_margin, std::numeric_limits<double>::infinity())) {
        throw design_error(
            "flm::design::lqr: (A, B) is not stabilisable: the mode lambda = " + format_complex(*mode) +
            " is uncontrollable and not stable; check B (actuator placement) or the model");
    }
    if (const auto mode =
            find_unobservable_mode(Q, A, -stability_margin, std::numeric_limits<double>::infinity())) {
        throw design_error(
            "flm::design::lqr: (Q, A) is not detectable: the mode lambda = " + format_complex(*mode) +
            " is not stable and not penalised by Q; give a positive weight to a state it moves");
    }
    const Eigen::MatrixXd G = B * llt.solve(B.transpose());
    lqr_result result;
    result.care = solve_care(A, 0.5 * (G + G.transpose()), Q);
    result.P = result.care.X;
    result.K = llt.solve(B.transpose() * result.P);
    return result;
}

} // namespace flm::design
