#include "flm/design/checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace flm::design {

namespace detail {
void throw_precondition_failed(const char* function, const char* condition, const std::string& hint) {
    throw std::invalid_argument(std::string("flm::design::") + function + ": precondition '" + condition +
                                "' failed: " + hint);
}
} // namespace detail

namespace {
std::string dims(const Eigen::Ref<const Eigen::MatrixXd>& M) {
    return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}
} // namespace

void require_size(const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::Index rows, Eigen::Index cols,
                  const std::string& what) {
    if (M.rows() != rows || M.cols() != cols) {
        throw std::invalid_argument("flm::design: " + what + " must be " + std::to_string(rows) + "x" +
                                    std::to_string(cols) + ", got " + dims(M) +
                                    "; check the dimensions of the system matrices");
    }
}

void require_square(const Eigen::Ref<const Eigen::MatrixXd>& M, const std::string& what, bool allow_empty) {
    if (M.rows() != M.cols() || (!allow_empty && M.rows() == 0)) {
        throw std::invalid_argument("flm::design: " + what + " must be a non-empty square matrix, got " +
                                    dims(M));
    }
}

void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& M, const std::string& what) {
    if (!M.allFinite()) {
        throw std::invalid_argument("flm::design: " + what + " has a NaN or infinite entry");
    }
}

double symmetry_error(const Eigen::Ref<const Eigen::MatrixXd>& M) {
    FLM_DESIGN_THROW_UNLESS(M.rows() == M.cols(), "symmetry_error needs a square matrix");
    if (M.size() == 0) {
        return 0.0;
    }
    const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
    return (M - M.transpose()).cwiseAbs().maxCoeff() / scale;
}

void require_symmetric(const Eigen::Ref<const Eigen::MatrixXd>& M, const std::string& what, double rel_tol) {
    require_square(M, what, true);
    require_finite(M, what);
    const double err = symmetry_error(M);
    if (err > rel_tol) {
        throw std::invalid_argument("flm::design: " + what + " must be symmetric (relative asymmetry " +
                                    std::to_string(err) + " > " + std::to_string(rel_tol) +
                                    "); pass (M + M')/2 if it is symmetric up to rounding");
    }
}

double min_symmetric_eigenvalue(const Eigen::Ref<const Eigen::MatrixXd>& M) {
    FLM_DESIGN_THROW_UNLESS(M.rows() == M.cols() && M.rows() > 0, "needs a non-empty square matrix");
    const Eigen::MatrixXd S = 0.5 * (M + M.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S, Eigen::EigenvaluesOnly);
    return es.eigenvalues().minCoeff();
}

bool is_positive_semidefinite(const Eigen::Ref<const Eigen::MatrixXd>& M, double rel_tol) {
    FLM_DESIGN_THROW_UNLESS(M.rows() == M.cols(), "needs a square matrix");
    if (M.size() == 0) {
        return true;
    }
    const Eigen::MatrixXd S = 0.5 * (M + M.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S, Eigen::EigenvaluesOnly);
    const double scale = std::max(1.0, es.eigenvalues().cwiseAbs().maxCoeff());
    return es.eigenvalues().minCoeff() >= -rel_tol * scale;
}

Eigen::MatrixXd care_residual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::MatrixXd>& G,
                              const Eigen::Ref<const Eigen::MatrixXd>& Q,
                              const Eigen::Ref<const Eigen::MatrixXd>& X) {
    require_square(A, "A in care_residual");
    const Eigen::Index n = A.rows();
    require_size(G, n, n, "G in care_residual");
    require_size(Q, n, n, "Q in care_residual");
    require_size(X, n, n, "X in care_residual");
    return A.transpose() * X + X * A - X * G * X + Q;
}

double relative_care_residual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::MatrixXd>& G,
                              const Eigen::Ref<const Eigen::MatrixXd>& Q,
                              const Eigen::Ref<const Eigen::MatrixXd>& X) {
    const Eigen::MatrixXd Res = care_residual(A, G, Q, X);
    const double nX = X.norm();
    const double denom = Q.norm() + 2.0 * A.norm() * nX + G.norm() * nX * nX;
    return denom > 0.0 ? Res.norm() / denom : Res.norm();
}

Eigen::VectorXcd eigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& A, const std::string& what) {
    require_square(A, what, true);
    require_finite(A, what);
    if (A.size() == 0) {
        return {};
    }
    Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
    if (es.info() != Eigen::Success) {
        throw design_error("flm::design: the eigenvalue iteration on " + what +
                           " did not converge; check its scaling");
    }
    return es.eigenvalues();
}

double spectral_abscissa(const Eigen::Ref<const Eigen::MatrixXd>& A) {
    FLM_DESIGN_THROW_UNLESS(A.rows() == A.cols(), "spectral_abscissa needs a square matrix");
    if (A.size() == 0) {
        return -std::numeric_limits<double>::infinity();
    }
    return eigenvalues(A, "A in spectral_abscissa").real().maxCoeff();
}

bool is_hurwitz(const Eigen::Ref<const Eigen::MatrixXd>& A, double margin) {
    return spectral_abscissa(A) < -margin;
}

namespace {
// Shared PBH loop: M(lambda) = [A - lambda I, B] (controllability) with B n x m.
std::optional<std::complex<double>> pbh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double re_min,
                                        double re_max, double rank_tol) {
    const Eigen::Index n = A.rows();
    if (n == 0) {
        return std::nullopt;
    }
    const Eigen::VectorXcd lambdas = eigenvalues(A, "A in the PBH test");
    Eigen::MatrixXd AB(n, n + B.cols());
    AB << A, B;
    const double scale = std::max(1.0, AB.norm());
    for (Eigen::Index i = 0; i < n; ++i) {
        const std::complex<double> lambda = lambdas(i);
        if (lambda.real() < re_min || lambda.real() > re_max) {
            continue;
        }
        Eigen::MatrixXcd M(n, n + B.cols());
        M.leftCols(n) = A.cast<std::complex<double>>() - lambda * Eigen::MatrixXcd::Identity(n, n);
        M.rightCols(B.cols()) = B.cast<std::complex<double>>();
        Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M);
        if (svd.singularValues()(n - 1) <= rank_tol * scale) {
            return lambda;
        }
    }
    return std::nullopt;
}
} // namespace

std::optional<std::complex<double>> find_uncontrollable_mode(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                                             const Eigen::Ref<const Eigen::MatrixXd>& B,
                                                             double re_min, double re_max, double rank_tol) {
    require_square(A, "A in the controllability test", true);
    require_size(B, A.rows(), B.cols(), "B in the controllability test");
    return pbh(A, B, re_min, re_max, rank_tol);
}

std::optional<std::complex<double>> find_unobservable_mode(const Eigen::Ref<const Eigen::MatrixXd>& C,
                                                           const Eigen::Ref<const Eigen::MatrixXd>& A,
                                                           double re_min, double re_max, double rank_tol) {
    require_square(A, "A in the observability test", true);
    require_size(C, C.rows(), A.cols(), "C in the observability test");
    // Duality: [A - lambda I; C] loses rank iff [A' - conj(lambda) I, C'] does; A is real so the spectrum
    // of A' is that of A.
    return pbh(A.transpose(), C.transpose(), re_min, re_max, rank_tol);
}

std::string format_complex(std::complex<double> z) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g%+.6gj", z.real(), z.imag());
    return buf;
}

} // namespace flm::design
