#pragma once
// What the controller FMUs share: the plant's physical parameters for designs done inside the
// FMU, a linear controller block propagated exactly over each communication step, and the
// Eq. 16 controller as parameters.

#include <string>

#include <Eigen/Core>

#include "controller_info.hpp"
#include "flm/design/hinf_synthesis.hpp"
#include "flm/fmu/model.hpp"
#include "flm/plant/plant_parameters.hpp"

namespace flm::controllers {

/// A linear controller x_k' = A_k x_k + B_k y, u = C_k x_k + D_k y with y held over each step,
/// propagated exactly (zero-order hold via the matrix exponential), never by forward Euler.
template <int N, int M> class held_lti {
public:
    using state = Eigen::Matrix<double, N, 1>;
    using input = Eigen::Matrix<double, M, 1>;
    Eigen::Matrix<double, N, N> A = Eigen::Matrix<double, N, N>::Zero();
    Eigen::Matrix<double, N, M> B = Eigen::Matrix<double, N, M>::Zero();
    Eigen::Matrix<double, 1, N> C = Eigen::Matrix<double, 1, N>::Zero();
    Eigen::Matrix<double, 1, M> D = Eigen::Matrix<double, 1, M>::Zero();

    /// Copies a design, checking its sizes (a mismatch is an error, never an Eigen assertion).
    void assign(const design::state_space_controller& k);
    /// Forget the cached discretisation (after A or B changed).
    void invalidate() { h_ = 0.0; }
    [[nodiscard]] double output(const state& x, const input& y) const { return (C * x + D * y)(0, 0); }
    void step(state& x, const input& y, double h);

private:
    double h_ = 0.0;
    Eigen::Matrix<double, N, N> Phi_;
    Eigen::Matrix<double, N, M> Gamma_;
};

/// The paper's Eq. 16 controller (data, docs/paper-notes.md) and its state, driven by alpha.
struct eq16_block {
    eq16_block(); ///< defaults: the printed Eq. 16
    held_lti<4, 1> lti;
    Eigen::Vector4d x_k = Eigen::Vector4d::Zero();
};

/// Base class of the controller FMUs: the model API plus the shared declarations.
class controller_model : public fmu::model {
public:
    using model::model;

protected:
    /// The plant's Table 1 parameters under the plant FMU's names, with the design length as L_design.
    void declare_design_plant(plant::plant_parameters& p, double L_design_default);
    /// Eq. 16's matrices as parameters A_k[i,j], B_k[i], C_k[i], D_k (1-based) and the controller
    /// states as locals x_k[i].
    void declare_eq16(eq16_block& b);
};

} // namespace flm::controllers
