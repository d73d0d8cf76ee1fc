// Continuous-time and exact sampled-data reference loops for the coupling error.
#include "flm/paper/reference_loops.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "flm/design/checks.hpp"
#include "flm/design/zoh.hpp"
#include "flm/plant/state_space.hpp"
#include "flm/plant/table1.hpp"

namespace flm::paper {
namespace {

constexpr int n_y = 5; // y = [r, theta, alpha, theta_dot, alpha_dot]

std::string idx1(const char* base, int i) {
    return std::string(base) + "[" + std::to_string(i + 1) + "]";
}
std::string idx2(const char* base, int i, int j) {
    return std::string(base) + "[" + std::to_string(i + 1) + "," + std::to_string(j + 1) + "]";
}

void check_sizes(const loop_controller& k) {
    const auto n = k.A_k.rows();
    if (k.A_k.cols() != n || k.B_k.rows() != n || k.B_k.cols() != n_y || k.C_k.rows() != 1 ||
        k.C_k.cols() != n || k.D_k.rows() != 1 || k.D_k.cols() != n_y)
        throw std::invalid_argument("loop_controller: expected A_k n x n, B_k n x 5, C_k 1 x n, D_k 1 x 5");
}

// y = Er r + Cy x
Eigen::MatrixXd Cy() {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n_y, 4);
    m.bottomRows(4).setIdentity();
    return m;
}
Eigen::VectorXd Er() {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n_y);
    e(0) = 1.0;
    return e;
}

// State transition of the closed loop over dt with r held (cached per dt value).
struct cl_stepper {
    const design::closed_loop& cl;
    double cached_dt = -1.0;
    design::zoh_result z;
    void step(Eigen::VectorXd& xi, double dt, double r) {
        if (dt <= 0.0)
            return;
        if (dt != cached_dt) {
            z = design::zoh_discretise(cl.A, cl.B, dt);
            cached_dt = dt;
        }
        xi = z.Phi * xi + z.Gamma * r;
    }
};

} // namespace

std::vector<std::string> controller_readback_names(std::string_view fmu) {
    std::vector<std::string> names;
    if (fmu == "flm_lqr") {
        names = {"K_1", "K_2", "K_3", "K_4", "N"};
    } else if (fmu == "flm_pd") {
        names = {"K_p", "K_d"};
    } else if (fmu == "flm_pd_hinf") {
        names = {"K_p", "K_d", "D_k"};
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j)
                names.push_back(idx2("A_k", i, j));
            names.push_back(idx1("B_k", i));
            names.push_back(idx1("C_k", i));
        }
    } else if (fmu == "flm_hinf_designed") {
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j)
                names.push_back(idx2("A_k", i, j));
            for (int j = 0; j < n_y; ++j)
                names.push_back(idx2("B_k", i, j));
            names.push_back(idx1("C_k", i));
        }
    } else {
        throw std::invalid_argument("controller_readback_names: unknown controller FMU '" + std::string(fmu) +
                                    "'");
    }
    return names;
}

loop_controller controller_from_fmu(std::string_view fmu, const value_lookup& get) {
    loop_controller k;
    k.D_k = Eigen::MatrixXd::Zero(1, n_y);
    auto states = [&](int n) {
        k.A_k = Eigen::MatrixXd::Zero(n, n);
        k.B_k = Eigen::MatrixXd::Zero(n, n_y);
        k.C_k = Eigen::MatrixXd::Zero(1, n);
    };
    if (fmu == "flm_lqr") { // V_m = N r - K x (Eq. 4, Fig. 3)
        states(0);
        k.D_k << get("N"), -get("K_1"), -get("K_2"), -get("K_3"), -get("K_4");
    } else if (fmu == "flm_pd") { // V_m = K_p (r - theta) - K_d theta_dot (Eq. 8)
        states(0);
        const double K_p = get("K_p"), K_d = get("K_d");
        k.D_k << K_p, -K_p, 0.0, -K_d, 0.0;
    } else if (fmu == "flm_pd_hinf") { // PD + Eq. 16 on alpha (Fig. 4, docs/paper-notes.md wiring)
        states(4);
        const double K_p = get("K_p"), K_d = get("K_d");
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j)
                k.A_k(i, j) = get(idx2("A_k", i, j));
            k.B_k(i, 2) = get(idx1("B_k", i));
            k.C_k(0, i) = get(idx1("C_k", i));
        }
        k.D_k << K_p, -K_p, get("D_k"), -K_d, 0.0;
    } else if (fmu == "flm_hinf_designed") { // x_k' = A_k x_k + B_k y, V_m = C_k x_k
        states(4);
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j)
                k.A_k(i, j) = get(idx2("A_k", i, j));
            for (int j = 0; j < n_y; ++j)
                k.B_k(i, j) = get(idx2("B_k", i, j));
            k.C_k(0, i) = get(idx1("C_k", i));
        }
    } else {
        throw std::invalid_argument("controller_from_fmu: unknown controller FMU '" + std::string(fmu) + "'");
    }
    return k;
}

const std::vector<std::string>& plant_readback_names() {
    static const std::vector<std::string> names{"B_eq", "J_eq", "eta_m", "eta_g", "K_m", "K_g",
                                                "K_t",  "R_m",  "M",     "K_s",   "L"};
    return names;
}

plant::plant_parameters plant_from_fmu(const value_lookup& get) {
    plant::plant_parameters p;
    for (const auto& d : plant::table1())
        p.*d.value = get(std::string(d.name));
    return p;
}

design::closed_loop continuous_loop(const plant::plant_parameters& p, const loop_controller& k) {
    check_sizes(k);
    const auto ss = plant::state_space(p);
    const Eigen::Index n = k.A_k.rows();
    const Eigen::MatrixXd A = ss.A;
    const Eigen::MatrixXd B = ss.B;
    design::closed_loop cl;
    cl.A = Eigen::MatrixXd::Zero(4 + n, 4 + n);
    cl.A.topLeftCorner(4, 4) = A + B * k.D_k * Cy();
    cl.B = Eigen::MatrixXd::Zero(4 + n, 1);
    cl.B.topRows(4) = B * (k.D_k * Er());
    cl.C = Eigen::MatrixXd::Zero(3, 4 + n);
    cl.C(0, 0) = 1.0;
    cl.C(1, 1) = 1.0;
    cl.C.block(2, 0, 1, 4) = k.D_k * Cy();
    cl.D = Eigen::MatrixXd::Zero(3, 1);
    cl.D(2, 0) = (k.D_k * Er())(0);
    if (n > 0) {
        cl.A.topRightCorner(4, n) = B * k.C_k;
        cl.A.bottomLeftCorner(n, 4) = k.B_k * Cy();
        cl.A.bottomRightCorner(n, n) = k.A_k;
        cl.B.bottomRows(n) = k.B_k * Er();
        cl.C.block(2, 4, 1, n) = k.C_k;
    }
    return cl;
}

std::vector<std::complex<double>> closed_loop_eigenvalues(const design::closed_loop& cl) {
    const Eigen::VectorXcd lambdas = design::eigenvalues(cl.A, "the closed loop's A");
    std::vector<std::complex<double>> ev(lambdas.begin(), lambdas.end());
    std::sort(ev.begin(), ev.end(), [](const auto& a, const auto& b) {
        return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
    });
    return ev;
}

loop_samples continuous_response(const design::closed_loop& cl, const std::vector<double>& times,
                                 double r_value, std::optional<theta_jump> jump) {
    loop_samples out;
    Eigen::VectorXd xi = Eigen::VectorXd::Zero(cl.A.rows());
    cl_stepper step{cl, -1.0, {}};
    bool jumped = false;
    double t = 0.0;
    auto apply_jump_if_due = [&](double now) {
        if (jump && !jumped && jump->time <= now + 1e-9 * std::max(1.0, std::abs(now))) {
            xi(0) += jump->angle;
            jumped = true;
        }
    };
    apply_jump_if_due(0.0);
    for (const double ti : times) {
        if (ti < t)
            throw std::invalid_argument("continuous_response: times must be increasing and >= 0");
        if (jump && !jumped && jump->time < ti - 1e-9 * std::max(1.0, ti)) {
            step.step(xi, jump->time - t, r_value); // stop at t_d, jump, continue (right-continuous)
            t = jump->time;
            apply_jump_if_due(t);
        }
        step.step(xi, ti - t, r_value);
        t = ti;
        apply_jump_if_due(t);
        const Eigen::VectorXd y = cl.C * xi + cl.D * r_value;
        out.theta.push_back(y(0));
        out.alpha.push_back(y(1));
        out.V_m.push_back(y(2));
    }
    return out;
}

loop_samples sampled_data_response(const plant::plant_parameters& p, const loop_controller& k,
                                   const sampled_plan& plan, double r_value, std::optional<theta_jump> jump) {
    check_sizes(k);
    if (!(plan.h > 0.0) || plan.full_steps < 0 || plan.output_every < 1)
        throw std::invalid_argument("sampled_data_response: bad plan");
    const auto ss = plant::state_space(p);
    const Eigen::MatrixXd A = ss.A;
    const Eigen::MatrixXd B = ss.B;
    const Eigen::Index n = k.A_k.rows();
    struct plant_step {
        double dt = -1.0;
        design::zoh_result z;
    };
    std::vector<plant_step> cache; // h, last step, and the pieces around t_d
    auto plant_zoh = [&](double dt) -> const design::zoh_result& {
        for (const auto& c : cache)
            if (c.dt == dt)
                return c.z;
        cache.push_back({dt, design::zoh_discretise(A, B, dt)});
        return cache.back().z;
    };
    std::optional<design::zoh_result> ctrl_h, ctrl_last;
    if (n > 0) {
        ctrl_h = design::zoh_discretise(k.A_k, k.B_k, plan.h);
        if (plan.last_step > 0.0)
            ctrl_last = design::zoh_discretise(k.A_k, k.B_k, plan.last_step);
    }
    (void)plant_zoh(plan.h);

    Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
    Eigen::VectorXd xk = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd y(n_y);
    bool jumped = false;
    auto jump_due = [&](double now) {
        return jump && !jumped && jump->time <= now + 1e-9 * std::max(1.0, std::abs(now));
    };
    if (jump_due(0.0)) {
        x(0) += jump->angle;
        jumped = true;
    }
    loop_samples out;
    auto measure = [&] {
        y(0) = r_value;
        y.tail(4) = x;
        const double u = (k.D_k * y)(0) + (n > 0 ? (k.C_k * xk)(0) : 0.0);
        return u;
    };
    auto record = [&](double u) {
        out.theta.push_back(x(0));
        out.alpha.push_back(x(1));
        out.V_m.push_back(u);
    };
    const long long total = plan.full_steps + (plan.last_step > 0.0 ? 1 : 0);
    double u = measure(); // u_0 from the plant outputs at t_0: Gauss-Seidel, no delay
    record(u);
    for (long long s = 0; s < total; ++s) {
        const bool last = s >= plan.full_steps;
        const double t0 = static_cast<double>(s) * plan.h;
        const double dt = last ? plan.last_step : plan.h;
        const double t1 = t0 + dt;
        // Plant over [t0, t1] with u held; split at t_d when the step contains it.
        if (jump && !jumped && jump->time > t0 && jump->time < t1 - 1e-9 * std::max(1.0, t1)) {
            const double d1 = jump->time - t0;
            x = plant_zoh(d1).Phi * x + plant_zoh(d1).Gamma * u;
            x(0) += jump->angle;
            jumped = true;
            const double d2 = t1 - jump->time;
            x = plant_zoh(d2).Phi * x + plant_zoh(d2).Gamma * u;
        } else {
            const auto& z = plant_zoh(dt);
            x = z.Phi * x + z.Gamma * u;
            if (jump_due(t1)) { // a step ending at t_d already shows the jump
                x(0) += jump->angle;
                jumped = true;
            }
        }
        // Controller over [t0, t1] with y(t0) held (y still holds the measurement of t0).
        if (n > 0) {
            const auto& zc = last ? *ctrl_last : *ctrl_h;
            xk = zc.Phi * xk + zc.Gamma * y;
        }
        u = measure();
        if (last || (s + 1) % plan.output_every == 0)
            record(u);
    }
    return out;
}

double max_state_difference(const std::vector<double>& theta, const std::vector<double>& alpha,
                            const loop_samples& ref) {
    if (theta.size() != ref.theta.size() || alpha.size() != ref.alpha.size())
        throw std::invalid_argument("max_state_difference: " + std::to_string(theta.size()) +
                                    " samples against " + std::to_string(ref.theta.size()) +
                                    " reference samples");
    double m = 0.0;
    for (std::size_t i = 0; i < theta.size(); ++i)
        m = std::max({m, std::abs(theta[i] - ref.theta[i]), std::abs(alpha[i] - ref.alpha[i])});
    return m;
}

} // namespace flm::paper
