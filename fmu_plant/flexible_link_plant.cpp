// flm_plant: the rotary flexible link of paper Sec. 3 as an FMI 2.0 co-simulation FMU.
//   x = [theta, alpha, theta_dot, alpha_dot],  x' = A x + B V_m + E tau_d   (Eq. 1, Table 1)
//   tip = theta + alpha                                                     (Eq. 2)
// advanced over each communication step with the inputs held, plus the paper's disturbance
// (Sec. 7.2): the hub angle jumps by disturbance_angle at disturbance_time. Two solvers:
//   solver = "exact_hold"  (default) x(t + h) = Phi(h) x + Gamma(h) u, exact for this linear plant;
//   solver = "cvode"       SUNDIALS CVODE (Adams), restarted at every step because the held input jumps:
//                          the independent check of the first. fmu_plant/README.md says why and how well.

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "flm/fmu/model.hpp"
#include "flm/plant/admitted_ranges.hpp"
#include "flm/plant/cvode_integrator.hpp"
#include "flm/plant/exact_hold.hpp"
#include "flm/plant/state_space.hpp"
#include "flm/plant/table1_variables.hpp"

namespace {

using flm::plant::cvode_integrator;
using flm::plant::exact_hold_stepper;

namespace admitted = flm::plant::admitted;

class flexible_link_plant final : public flm::fmu::model {
public:
    explicit flexible_link_plant(flm::fmu::model_context ctx) : model(std::move(ctx)) {
        flm::plant::declare_table1(variables(), p_);
        parameter("theta_0", &theta_0_)
            .unit("rad")
            .display_unit("deg")
            .min(-admitted::angle)
            .max(admitted::angle)
            .describe("Initial hub angle");
        parameter("alpha_0", &alpha_0_)
            .unit("rad")
            .display_unit("deg")
            .min(-admitted::deflection)
            .max(admitted::deflection)
            .describe("Initial link deflection");
        parameter("theta_dot_0", &theta_dot_0_)
            .unit("rad/s")
            .min(-admitted::rate)
            .max(admitted::rate)
            .describe("Initial hub velocity");
        parameter("alpha_dot_0", &alpha_dot_0_)
            .unit("rad/s")
            .min(-admitted::rate)
            .max(admitted::rate)
            .describe("Initial deflection velocity");
        parameter("solver", &solver_)
            .describe("\"exact_hold\" (default): exact solution with the inputs held over each step (matrix "
                      "exponential; rtol/atol unused); \"cvode\": SUNDIALS CVODE, tolerances rtol/atol");
        parameter("rtol", &rtol_)
            .min(0)
            .describe("CVODE relative tolerance (fmi2SetupExperiment's tolerance overrides it when defined)");
        parameter("atol", &atol_).unit("rad").min(0).describe("CVODE absolute tolerance");
        parameter("V_max", &V_max_)
            .unit("V")
            .min(0)
            .max(admitted::voltage)
            .describe("Voltage saturation |V_m| <= V_max; 0 = none (paper)");
        parameter("disturbance_time", &t_d_).unit("s").describe("Time of the hub-angle jump (Sec. 7.2)");
        parameter("disturbance_angle", &d_angle_)
            .unit("rad")
            .min(-admitted::jump)
            .max(admitted::jump)
            .describe("Size of the hub-angle jump at disturbance_time; 0 = no disturbance");
        calculated_parameter("J_link", &J_link_).unit("kg.m2").describe("Link inertia M L^3 / 3");
        input("V_m", &V_m_)
            .unit("V")
            .min(-admitted::voltage)
            .max(admitted::voltage)
            .describe("Motor voltage");
        input("tau_d", &tau_d_)
            .unit("N.m")
            .min(-admitted::torque)
            .max(admitted::torque)
            .describe("External torque on the link: J_link (theta'' + alpha'') = "
                      "-K_s alpha + tau_d");
        output("theta", &x_[0]).unit("rad").display_unit("deg").describe("Hub angle");
        output("alpha", &x_[1]).unit("rad").display_unit("deg").describe("Link deflection");
        output("theta_dot", &x_[2]).unit("rad/s").display_unit("deg/s").describe("Hub angular velocity");
        output("alpha_dot", &x_[3])
            .unit("rad/s")
            .display_unit("deg/s")
            .describe("Deflection angular velocity");
        output("tip", &tip_).unit("rad").display_unit("deg").describe("Tip angle theta + alpha (Eq. 2)");
    }

    void setup_experiment(double start, std::optional<double> /*stop*/, std::optional<double> tol) override {
        start_ = start;
        tolerance_ = tol;
    }

    void update_parameters() override {
        if (solver_ != "cvode" && solver_ != "exact_hold")
            throw std::invalid_argument("solver = \"" + solver_ + "\": expected \"cvode\" or \"exact_hold\"");
        use_exact_ = solver_ == "exact_hold";
        ss_ = flm::plant::state_space(p_); // throws on non-physical parameters
        J_link_ = p_.J_link();
        if (initializing()) {
            x_ << theta_0_, alpha_0_, theta_dot_0_, alpha_dot_0_;
            disturbance_applied_ = false;
        }
        integrator_.reset(); // parameters changed: rebuild with the new A, B and tolerances
        exact_.reset();
    }

    void update_outputs() override { tip_ = x_[0] + x_[1]; }

    void exit_initialization_mode() override {
        if (d_angle_ != 0.0 && start_ + tol(start_) >= t_d_)
            apply_disturbance();
        update_outputs();
    }

    void do_step(double t, double h) override {
        const double t_end = t + h;
        const double u = V_max_ > 0.0 ? std::clamp(V_m_, -V_max_, V_max_) : V_m_;
        start_solver(t);
        double t_now = t;
        if (d_angle_ != 0.0 && !disturbance_applied_) {
            if (t_d_ > t + tol(t_d_) && t_d_ < t_end - tol(t_d_)) {
                // Strictly inside the step: stop there, jump, restart, continue.
                advance(t_d_, t_d_ - t, u);
                t_now = t_d_;
                apply_disturbance();
                restart_solver(t_now);
            } else if (t_d_ <= t + tol(t_d_)) {
                apply_disturbance();
                restart_solver(t_now);
            }
        }
        advance(t_end, t_now == t ? h : t_end - t_now, u);
        // Right-continuous jump: a step ending at t_d already shows theta + angle.
        if (d_angle_ != 0.0 && !disturbance_applied_ && std::fabs(t_end - t_d_) <= tol(t_d_)) {
            apply_disturbance();
            restart_solver(t_end);
        }
        update_outputs();
    }

    void save_internal_state(flm::fmu::state_writer& w) const override {
        w.put_u32(disturbance_applied_ ? 1U : 0U);
    }
    void load_internal_state(flm::fmu::state_reader& r) override {
        disturbance_applied_ = r.get_u32() != 0;
        integrator_.reset();
    }
    // CVODE's history cannot be saved: after a save or a restore the next step starts afresh
    // from the saved state, so both continuations are bit-identical (FMU-state contract).
    void fmu_state_saved() override { integrator_.reset(); }
    void fmu_state_restored() override { integrator_.reset(); }

private:
    static double tol(double t) { return 1e-9 * std::max(1.0, std::fabs(t)); }

    void apply_disturbance() {
        x_[0] += d_angle_;
        disturbance_applied_ = true;
    }

    bool exact() const { return use_exact_; }

    // Makes the solver ready to start at t: CVODE continues only when it already stands at t.
    void start_solver(double t) {
        if (exact()) {
            if (!exact_)
                exact_ = std::make_unique<exact_hold_stepper>(ss_);
            return;
        }
        if (integrator_ && std::fabs(integrator_->time() - t) <= tol(t))
            return;
        if (!integrator_) {
            const double rtol = tolerance_.value_or(rtol_);
            integrator_ = std::make_unique<cvode_integrator>(rtol, atol_);
            integrator_->set_error_sink(
                [this](const std::string& msg) { log(flm::fmu::log_level::warning, "logSolver", msg); });
        }
        integrator_->reset(ss_, t, x_);
    }

    // After a jump of x at t.
    void restart_solver(double t) {
        if (!exact())
            integrator_->set_state(t, x_);
    }

    // To t_to, a duration dt later (dt passed as given, so that the fixed step hits exact_'s cache).
    void advance(double t_to, double dt, double u) {
        if (exact())
            exact_->advance(dt, u, tau_d_, x_);
        else
            integrator_->advance(t_to, u, tau_d_, x_);
    }

    flm::plant::plant_parameters p_;
    double theta_0_ = 0.0, alpha_0_ = 0.0, theta_dot_0_ = 0.0, alpha_dot_0_ = 0.0;
    std::string solver_ = "exact_hold";
    bool use_exact_ = false;
    double rtol_ = cvode_integrator::default_rtol;
    double atol_ = cvode_integrator::default_atol;
    double V_max_ = 0.0;
    double t_d_ = 2.0;
    double d_angle_ = 0.0;
    double J_link_ = 0.0;
    double V_m_ = 0.0;
    double tau_d_ = 0.0;
    Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
    double tip_ = 0.0;

    std::optional<double> tolerance_;
    double start_ = 0.0;
    bool disturbance_applied_ = false;
    flm::plant::state_space_model ss_{};
    std::unique_ptr<cvode_integrator> integrator_;
    std::unique_ptr<exact_hold_stepper> exact_;
};

} // namespace

flm::fmu::model_info flm::fmu::describe_model() {
    model_info info;
    info.model_identifier = "flm_plant";
    info.model_name = "flm_plant";
    info.description = "Single flexible-link manipulator (servo-driven rotary flexible link), paper Eq. 1-3, "
                       "integrated with SUNDIALS CVODE or solved exactly over each held-input step";
    info.experiment = {0.0, 5.0, std::nullopt, 1e-4};
    info.extra_log_categories = {{"logSolver", "CVODE warnings and errors"}};
    return info;
}

std::unique_ptr<flm::fmu::model> flm::fmu::create_model(model_context ctx) {
    return std::make_unique<flexible_link_plant>(std::move(ctx));
}
