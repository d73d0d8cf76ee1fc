#include "flm/design/hamiltonian_care.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>

#include "flm/design/checks.hpp"

namespace flm::design {

Eigen::MatrixXd hamiltonian_matrix(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                   const Eigen::Ref<const Eigen::MatrixXd>& G,
                                   const Eigen::Ref<const Eigen::MatrixXd>& Q) {
    require_square(A, "A in hamiltonian_matrix");
    const Eigen::Index n = A.rows();
    require_size(G, n, n, "G in hamiltonian_matrix");
    require_size(Q, n, n, "Q in hamiltonian_matrix");
    Eigen::MatrixXd H(2 * n, 2 * n);
    H << A, -G, -Q, -A.transpose();
    return H;
}

double hamiltonian_axis_distance(const Eigen::Ref<const Eigen::MatrixXd>& H) {
    require_square(H, "H in hamiltonian_axis_distance");
    require_finite(H, "H in hamiltonian_axis_distance");
    const Eigen::VectorXcd lambdas = eigenvalues(H, "the Hamiltonian (check the scaling of A, G and Q)");
    const double scale = std::max(1.0, H.cwiseAbs().colwise().sum().maxCoeff());
    return lambdas.real().cwiseAbs().minCoeff() / scale;
}

Eigen::MatrixXd solve_lyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                               const Eigen::Ref<const Eigen::MatrixXd>& C) {
    require_square(A, "A in solve_lyapunov");
    const Eigen::Index n = A.rows();
    require_size(C, n, n, "C in solve_lyapunov");
    require_finite(A, "A in solve_lyapunov");
    require_finite(C, "C in solve_lyapunov");
    // A = U T U^H with T upper triangular; A real so A' = U T^H U^H and T^H Y + Y T = -U^H C U, Y = U^H X U.
    Eigen::ComplexSchur<Eigen::MatrixXd> schur(A);
    if (schur.info() != Eigen::Success) {
        throw design_error("flm::design::solve_lyapunov: the Schur decomposition did not converge");
    }
    const Eigen::MatrixXcd& T = schur.matrixT();
    const Eigen::MatrixXcd& U = schur.matrixU();
    const Eigen::MatrixXcd Ct = -(U.adjoint() * C.cast<std::complex<double>>() * U);
    Eigen::MatrixXcd Y = Eigen::MatrixXcd::Zero(n, n);
    const double scale = std::max(1.0, T.cwiseAbs().maxCoeff());
    for (Eigen::Index j = 0; j < n; ++j) {
        for (Eigen::Index i = 0; i < n; ++i) {
            std::complex<double> s = Ct(i, j);
            for (Eigen::Index k = 0; k < i; ++k) {
                s -= std::conj(T(k, i)) * Y(k, j);
            }
            for (Eigen::Index k = 0; k < j; ++k) {
                s -= Y(i, k) * T(k, j);
            }
            const std::complex<double> d = std::conj(T(i, i)) + T(j, j);
            if (std::abs(d) <= 1e-14 * scale) {
                throw design_error("flm::design::solve_lyapunov: A has eigenvalues lambda_i, lambda_j with "
                                   "conj(lambda_i) + lambda_j = 0 (e.g. on the imaginary axis), so "
                                   "A'X + XA + C = 0 is singular; check that the closed loop is stable");
            }
            Y(i, j) = s / d;
        }
    }
    const Eigen::MatrixXd X = (U * Y * U.adjoint()).real();
    return 0.5 * (X + X.transpose());
}

namespace {

double norm1(const Eigen::MatrixXd& M) {
    return M.cwiseAbs().colwise().sum().maxCoeff();
}

// Matrix sign function by the determinant-scaled Newton iteration. Returns the number of iterations.
int sign_function(Eigen::MatrixXd& Z, const care_options& opt) {
    const Eigen::Index N = Z.rows();
    double previous_change = std::numeric_limits<double>::infinity();
    bool scaling = true;
    for (int k = 1; k <= opt.max_sign_iterations; ++k) {
        Eigen::PartialPivLU<Eigen::MatrixXd> lu(Z);
        const Eigen::VectorXd diagU = lu.matrixLU().diagonal();
        if ((diagU.array() == 0.0).any() || !diagU.allFinite()) {
            throw design_error("flm::design::solve_care: the sign iteration met a singular iterate; the "
                               "Hamiltonian has eigenvalues on (or very near) the imaginary axis");
        }
        double c = 1.0;
        if (scaling) {
            // c = |det Z|^(-1/N), computed through logs to avoid overflow.
            const double log_det = diagU.array().abs().log().sum();
            c = std::exp(-log_det / static_cast<double>(N));
        }
        const Eigen::MatrixXd Znew = 0.5 * (c * Z + lu.inverse() / c);
        const double change = norm1(Znew - Z) / norm1(Znew);
        Z = Znew;
        if (!Z.allFinite()) {
            break;
        }
        if (change <= opt.sign_tol) {
            return k;
        }
        // Near convergence the scaling spoils quadratic convergence; switch it off (Higham, Functions of
        // Matrices, 5.5). Rounding stagnation ends the iteration; Newton refinement then cleans up X.
        if (change < 1e-2) {
            scaling = false;
        }
        if (change < 1e-8 && change > 0.5 * previous_change) {
            return k;
        }
        previous_change = change;
    }
    throw design_error("flm::design::solve_care: the matrix-sign iteration did not converge in " +
                       std::to_string(opt.max_sign_iterations) +
                       " iterations; the Hamiltonian is probably near-singular or has eigenvalues close to "
                       "the imaginary axis (check stabilisability / detectability, or increase gamma)");
}

double lyapunov_inverse_norm(const Eigen::MatrixXd& Ac) {
    const Eigen::Index n = Ac.rows();
    Eigen::MatrixXd M =
        Eigen::MatrixXd::Identity(n, n) + Eigen::MatrixXd::Ones(n, n) / static_cast<double>(n);
    M /= M.norm();
    double estimate = 0.0;
    const Eigen::MatrixXd AcT = Ac.transpose();
    for (int k = 0; k < 8; ++k) {
        const Eigen::MatrixXd P = solve_lyapunov(Ac, M); // Omega^-1 applied to M
        estimate = std::max(estimate, P.norm());
        Eigen::MatrixXd Madj =
            solve_lyapunov(AcT, P); // adjoint, for the power iteration on Omega^-* Omega^-1
        const double nm = Madj.norm();
        if (!(nm > 0.0)) {
            break;
        }
        M = Madj / nm;
    }
    return estimate;
}

} // namespace

care_result solve_care(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& G,
                       const Eigen::Ref<const Eigen::MatrixXd>& Q, const care_options& options) {
    require_square(A, "A in solve_care");
    const Eigen::Index n = A.rows();
    require_size(G, n, n, "G in solve_care");
    require_size(Q, n, n, "Q in solve_care");
    require_finite(A, "A in solve_care");
    require_symmetric(G, "G in solve_care");
    require_symmetric(Q, "Q in solve_care");

    const Eigen::MatrixXd Gs = 0.5 * (G + G.transpose());
    const Eigen::MatrixXd Qs = 0.5 * (Q + Q.transpose());
    const Eigen::MatrixXd H = hamiltonian_matrix(A, Gs, Qs);
    const double axis = hamiltonian_axis_distance(H);
    if (axis <= options.imaginary_axis_tol) {
        throw design_error("flm::design::solve_care: Hamiltonian has eigenvalues on the imaginary axis "
                           "(relative distance " +
                           std::to_string(axis) +
                           "), so no stabilising solution exists; check that (A, G) is stabilisable and "
                           "(Q, A) detectable, or (H-infinity) that gamma is above the optimum");
    }

    care_result result;
    Eigen::MatrixXd W = H;
    result.sign_iterations = sign_function(W, options);
    if (!W.allFinite()) {
        throw design_error("flm::design::solve_care: the sign iteration overflowed; the Hamiltonian is "
                           "badly scaled or near-singular");
    }

    // (W + I) [I; X] = 0  =>  [W12; W22 + I] X = -[W11 + I; W21].
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd M(2 * n, n);
    Eigen::MatrixXd rhs(2 * n, n);
    M << W.topRightCorner(n, n), W.bottomRightCorner(n, n) + I;
    rhs << -(W.topLeftCorner(n, n) + I), -W.bottomLeftCorner(n, n);
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M);
    qr.setThreshold(1e-12);
    if (qr.rank() < n) {
        throw design_error("flm::design::solve_care: the stable invariant subspace of the Hamiltonian is not "
                           "the graph of a matrix X ([I; X] basis singular), so no stabilising solution "
                           "exists; check stabilisability of (A, G)");
    }
    Eigen::MatrixXd X = qr.solve(rhs);
    X = (0.5 * (X + X.transpose())).eval(); // eval: X' aliases X

    // Newton (Kleinman) refinement: (A - G X)' D + D (A - G X) + Res(X) = 0, X <- X + D.
    double res = relative_care_residual(A, Gs, Qs, X);
    for (int k = 0; k < options.max_newton_steps && res > 1e-15; ++k) {
        const Eigen::MatrixXd Ac = A - Gs * X;
        if (!is_hurwitz(Ac)) {
            break;
        }
        Eigen::MatrixXd D;
        try {
            D = solve_lyapunov(Ac, care_residual(A, Gs, Qs, X));
        } catch (const design_error&) {
            break;
        }
        const Eigen::MatrixXd Xn = X + D;
        const double res_n = relative_care_residual(A, Gs, Qs, Xn);
        if (!(res_n < res)) {
            break;
        }
        X = Xn;
        res = res_n;
        ++result.newton_steps;
    }

    result.X = X;
    result.residual = res;
    if (!X.allFinite() || !(res <= options.residual_tol)) {
        throw design_error("flm::design::solve_care: relative Riccati residual " + std::to_string(res) +
                           " exceeds " + std::to_string(options.residual_tol) +
                           "; the problem is ill-conditioned (check the scaling of A, G, Q)");
    }
    if (symmetry_error(X) > 1e-10) {
        throw design_error("flm::design::solve_care: the solution is not symmetric; ill-conditioned problem");
    }
    const Eigen::MatrixXd Ac = A - Gs * X;
    const double abscissa = spectral_abscissa(Ac);
    if (!(abscissa < 0.0)) {
        throw design_error("flm::design::solve_care: closed loop A - G X is not stable (max Re = " +
                           std::to_string(abscissa) +
                           "); the solution found is not the stabilising one; check stabilisability of "
                           "(A, G) and detectability of (Q, A)");
    }
    const double nX = X.norm();
    if (nX > 0.0) {
        result.condition_estimate =
            lyapunov_inverse_norm(Ac) * (Qs.norm() + 2.0 * A.norm() * nX + Gs.norm() * nX * nX) / nX;
    }
    return result;
}

} // namespace flm::design
