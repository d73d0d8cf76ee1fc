#pragma once
// The plant FMU's admitted ranges beyond Table 1's (those are in flm/plant/table1.hpp): inputs, initial
// states and the Sec. 7.2 disturbance, each symmetric, [-limit, limit] (V_max: [0, voltage]). The FMU
// declares them as min/max and refuses a value outside with fmi2Error naming the variable; both solvers
// are verified against an independent solution at the ends (tests/unit/plant/plant_accuracy_test.cpp).

#include <numbers>

namespace flm::plant::admitted {

inline constexpr double voltage = 120.0;  ///< V: the paper's PD loop starts at K_p r = 100 V; 20 % margin
inline constexpr double torque = 1.0;     ///< N.m: deflects the link by about 0.7 rad
inline constexpr double angle = 100.0;    ///< rad: initial hub angle, about 16 turns
inline constexpr double deflection = 1.5; ///< rad: a linear flexible link stays below a right angle
inline constexpr double rate = 200.0; ///< rad/s: initial velocities (the hub reaches 176 rad/s at 100 V; the
                                      ///< link mode at 1.5 rad amplitude up to 180)
inline constexpr double jump = std::numbers::pi; ///< rad: the hub-angle jump (paper: 0.5), half a turn

} // namespace flm::plant::admitted
