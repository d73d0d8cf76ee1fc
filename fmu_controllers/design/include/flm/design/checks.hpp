#pragma once
// Verification helpers shared by the solvers and the tests (Drake's SolveCAREandVerify idea):
// dimensions, symmetry, definiteness, Riccati residual, stability, stabilisability/detectability (PBH).

#include <complex>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "flm/design/errors.hpp"

namespace flm::design {

/// Throws std::invalid_argument unless M is rows x cols. `what` names the matrix, e.g. "B in lqr".
void require_size(const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::Index rows, Eigen::Index cols,
                  const std::string& what);
/// Throws std::invalid_argument unless M is square (and non-empty unless allow_empty).
void require_square(const Eigen::Ref<const Eigen::MatrixXd>& M, const std::string& what,
                    bool allow_empty = false);
/// Throws std::invalid_argument if M has a NaN or infinite entry.
void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& M, const std::string& what);
/// Throws std::invalid_argument unless M is square and symmetric to a relative tolerance
/// (|M - M'|_max <= rel_tol * max(1, |M|_max)).
void require_symmetric(const Eigen::Ref<const Eigen::MatrixXd>& M, const std::string& what,
                       double rel_tol = 1e-10);

/// |M - M'|_max / max(1, |M|_max); 0 for an exactly symmetric matrix. Precondition: M square.
[[nodiscard]] double symmetry_error(const Eigen::Ref<const Eigen::MatrixXd>& M);
/// Smallest eigenvalue of the symmetric part of M. Precondition: M square, non-empty.
[[nodiscard]] double min_symmetric_eigenvalue(const Eigen::Ref<const Eigen::MatrixXd>& M);
/// True if the symmetric part of M has all eigenvalues >= -rel_tol * max(1, |M|_2).
[[nodiscard]] bool is_positive_semidefinite(const Eigen::Ref<const Eigen::MatrixXd>& M,
                                            double rel_tol = 1e-9);

/// Riccati residual A'X + XA - XGX + Q (Eq. 5 with G = B R^-1 B'; Eq. 14 with G = B2 B2' - gamma^-2 B1 B1').
[[nodiscard]] Eigen::MatrixXd care_residual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                            const Eigen::Ref<const Eigen::MatrixXd>& G,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                            const Eigen::Ref<const Eigen::MatrixXd>& X);
/// |residual|_F / (|Q|_F + 2 |A|_F |X|_F + |G|_F |X|_F^2), a backward-error-like relative residual.
[[nodiscard]] double relative_care_residual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                            const Eigen::Ref<const Eigen::MatrixXd>& G,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                            const Eigen::Ref<const Eigen::MatrixXd>& X);

/// Eigenvalues of a square matrix (eigenvalues only, unordered): the library's one eigenvalue solver, so
/// that the decomposition is compiled once. `what` names the matrix in the error message.
/// @throws std::invalid_argument unless A is square and finite; design_error if the iteration does not
///         converge.
[[nodiscard]] Eigen::VectorXcd eigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                           const std::string& what = "the matrix");

/// Largest real part of the eigenvalues of a square matrix (-inf for an empty one).
[[nodiscard]] double spectral_abscissa(const Eigen::Ref<const Eigen::MatrixXd>& A);
/// True if every eigenvalue of A has Re < -margin.
[[nodiscard]] bool is_hurwitz(const Eigen::Ref<const Eigen::MatrixXd>& A, double margin = 0.0);

/// PBH test: the first eigenvalue lambda of A with re_min <= Re(lambda) <= re_max at which
/// [A - lambda I, B] loses rank (smallest singular value <= rank_tol * max(1, |[A, B]|_F)), i.e. an
/// uncontrollable mode in that strip; nullopt if there is none. Stabilisable: re_min = -1e-9, re_max = inf.
/// @throws std::invalid_argument if A is not square or B has not A's row count.
[[nodiscard]] std::optional<std::complex<double>>
find_uncontrollable_mode(const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::MatrixXd>& B, double re_min, double re_max,
                         double rank_tol = 1e-9);
/// Dual PBH test: an eigenvalue of A in the strip at which [A - lambda I; C] loses rank (an unobservable
/// mode there), or nullopt. @throws std::invalid_argument if A is not square or C has not A's column count.
[[nodiscard]] std::optional<std::complex<double>>
find_unobservable_mode(const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::MatrixXd>& A,
                       double re_min, double re_max, double rank_tol = 1e-9);

/// Real parts above this count as "not in the open left half-plane" in the stabilisability and
/// detectability tests (absolute; the plant's slowest stable modes are O(1)).
inline constexpr double stability_margin = 1e-9;

/// Formats a complex eigenvalue for messages, e.g. "-0.97+6.1j".
[[nodiscard]] std::string format_complex(std::complex<double> z);

} // namespace flm::design
