#include "flm/design/hinf_norm.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "flm/design/checks.hpp"

namespace flm::design {

namespace {
void check_system(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                  const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::MatrixXd>& D) {
    require_square(A, "A in hinf_norm", true);
    FLM_DESIGN_THROW_UNLESS(B.rows() == A.rows(), "B must have as many rows as A");
    FLM_DESIGN_THROW_UNLESS(C.cols() == A.rows(), "C must have as many columns as A");
    FLM_DESIGN_THROW_UNLESS(D.rows() == C.rows() && D.cols() == B.cols(),
                            "D must be (rows of C) x (columns of B)");
    require_finite(A, "A in hinf_norm");
    require_finite(B, "B in hinf_norm");
    require_finite(C, "C in hinf_norm");
    require_finite(D, "D in hinf_norm");
}

double sigma_max_static(const Eigen::MatrixXd& D) {
    if (D.size() == 0) {
        return 0.0;
    }
    return Eigen::JacobiSVD<Eigen::MatrixXd>(D).singularValues()(0);
}

double sigma_unchecked(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                       const Eigen::MatrixXd& D, double omega) {
    const Eigen::Index n = A.rows();
    if (B.cols() == 0 || C.rows() == 0) {
        return 0.0;
    }
    Eigen::MatrixXcd M = -A.cast<std::complex<double>>();
    M.diagonal().array() += std::complex<double>(0.0, omega);
    Eigen::MatrixXcd G = D.cast<std::complex<double>>();
    if (n > 0) {
        G += C.cast<std::complex<double>>() *
             Eigen::PartialPivLU<Eigen::MatrixXcd>(M).solve(B.cast<std::complex<double>>());
    }
    return Eigen::JacobiSVD<Eigen::MatrixXcd>(G).singularValues()(0);
}
} // namespace

double sigma_max_at(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                    const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::MatrixXd>& D,
                    double omega) {
    check_system(A, B, C, D);
    return sigma_unchecked(A, B, C, D, omega);
}

double hinf_norm(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                 const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::MatrixXd>& D,
                 double rel_tol) {
    check_system(A, B, C, D);
    FLM_DESIGN_THROW_UNLESS(rel_tol > 0.0 && rel_tol < 0.1, "rel_tol must be in (0, 0.1)");
    const Eigen::MatrixXd Am = A, Bm = B, Cm = C, Dm = D;
    const Eigen::Index n = A.rows();
    const Eigen::Index m = B.cols();
    const Eigen::Index p = C.rows();
    if (n == 0 || m == 0 || p == 0) {
        return sigma_max_static(Dm);
    }
    const Eigen::VectorXcd poles = eigenvalues(Am, "A in hinf_norm");
    if (poles.real().maxCoeff() >= 0.0) {
        return std::numeric_limits<double>::infinity();
    }

    // Initial lower bound (Bruinsma & Steinbuch): sigma_max at 0, at infinity (D) and at each pole's
    // |lambda|.
    double lb = std::max(sigma_max_static(Dm), sigma_unchecked(Am, Bm, Cm, Dm, 0.0));
    for (Eigen::Index i = 0; i < n; ++i) {
        lb = std::max(lb, sigma_unchecked(Am, Bm, Cm, Dm, std::abs(poles(i))));
        lb = std::max(lb, sigma_unchecked(Am, Bm, Cm, Dm, std::abs(poles(i).imag())));
    }
    if (lb == 0.0) {
        return 0.0; // G(s) == D == 0 at every tested point; a nonzero G would have shown at some pole
    }

    const Eigen::MatrixXd Im = Eigen::MatrixXd::Identity(m, m);
    const Eigen::MatrixXd Ip = Eigen::MatrixXd::Identity(p, p);
    for (int iteration = 0; iteration < 100; ++iteration) {
        const double gamma = (1.0 + 2.0 * rel_tol) * lb;
        const Eigen::MatrixXd R = Dm.transpose() * Dm - gamma * gamma * Im;
        const Eigen::MatrixXd S = Dm * Dm.transpose() - gamma * gamma * Ip;
        const Eigen::PartialPivLU<Eigen::MatrixXd> Rlu(R);
        const Eigen::MatrixXd RinvDtC = Rlu.solve(Dm.transpose() * Cm);
        const Eigen::MatrixXd RinvBt = Rlu.solve(Bm.transpose());
        Eigen::MatrixXd H(2 * n, 2 * n);
        H << Am - Bm * RinvDtC, -gamma * Bm * RinvBt,
            gamma * Cm.transpose() * Eigen::PartialPivLU<Eigen::MatrixXd>(S).solve(Cm),
            -Am.transpose() + Cm.transpose() * Dm * RinvBt;
        const Eigen::VectorXcd lambdas = eigenvalues(H, "the Hamiltonian in hinf_norm");
        const double scale = std::max(1.0, H.cwiseAbs().colwise().sum().maxCoeff());
        std::vector<double> omegas{0.0};
        for (Eigen::Index i = 0; i < 2 * n; ++i) {
            const std::complex<double> lambda = lambdas(i);
            if (std::abs(lambda.real()) <= 1e-9 * scale && lambda.imag() > 0.0) {
                omegas.push_back(lambda.imag());
            }
        }
        if (omegas.size() == 1) {
            return 0.5 * (lb + gamma);
        }
        std::sort(omegas.begin(), omegas.end());
        double lb_new = lb;
        for (std::size_t i = 0; i + 1 < omegas.size(); ++i) {
            lb_new = std::max(lb_new, sigma_unchecked(Am, Bm, Cm, Dm, 0.5 * (omegas[i] + omegas[i + 1])));
        }
        lb_new = std::max(lb_new, sigma_unchecked(Am, Bm, Cm, Dm, omegas.back()));
        if (lb_new <= gamma) {
            // Crossings that do not raise the bound are rounding artefacts: gamma is an upper bound.
            return 0.5 * (lb + gamma);
        }
        lb = lb_new;
    }
    throw design_error(
        "flm::design::hinf_norm: the Hamiltonian iteration did not converge in 100 steps; check "
        "the scaling of the system");
}

} // namespace flm::design
