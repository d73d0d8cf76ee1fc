#include "flm/plant/exact_hold.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "flm/design/zoh.hpp"

namespace flm::plant {
namespace {

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

} // namespace

exact_hold_stepper::exact_hold_stepper(const state_space_model& m) : A_(m.A) {
    BE_.col(0) = m.B;
    BE_.col(1) = m.E;
    if (!A_.allFinite() || !BE_.allFinite())
        throw std::invalid_argument("exact_hold_stepper: the model's A, B and E must be finite");
}

const exact_hold_stepper::hold& exact_hold_stepper::hold_for(double h) {
    for (const auto& slot : cache_)
        if (slot.h == h)
            return slot;
    const design::zoh_result z = design::zoh_discretise(A_, BE_, h);
    if (!z.Phi.allFinite() || !z.Gamma.allFinite())
        throw std::domain_error("exact_hold_stepper: the matrix exponential over h = " + number(h) +
                                " s is not finite (step too long for this plant)");
    hold& slot = cache_[next_slot_];
    next_slot_ = (next_slot_ + 1) % cache_.size();
    slot.Phi = z.Phi;
    slot.Gamma = z.Gamma;
    slot.h = h;
    ++discretisations_;
    return slot;
}

void exact_hold_stepper::advance(double h, double V_m, double tau_d, Eigen::Vector4d& x) {
    if (!(std::isfinite(h) && h > 0.0))
        throw std::invalid_argument("exact_hold_stepper: step " + number(h) + " must be finite and > 0");
    if (!std::isfinite(V_m) || !std::isfinite(tau_d))
        throw std::invalid_argument("exact_hold_stepper: the held inputs must be finite");
    const hold& d = hold_for(h);
    const Eigen::Vector4d next = d.Phi * x + d.Gamma * Eigen::Vector2d(V_m, tau_d);
    if (!next.allFinite())
        throw std::domain_error("exact_hold_stepper: the state after h = " + number(h) +
                                " s is not finite (it overflowed)");
    x = next;
}

} // namespace flm::plant
