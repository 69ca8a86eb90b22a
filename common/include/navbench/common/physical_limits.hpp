#pragma once
// What a small-size robot can physically do, with a wide margin: a scenario or simulator
// limit beyond these is a typo or a unit slip (1e9, km/h for m/s) and is refused with the
// field's range message rather than clamped, so that a run never measures a robot that
// cannot exist. Top teams drive at 3 m/s with 3-6 m/s^2 (shared/reference.md, "Robot
// limits"); wheel friction (about 0.8 g) caps acceleration near 8 m/s^2.

#include "navbench/common/params.hpp"

namespace navbench {

inline constexpr double kMaxRobotSpeedMps = 10.0;
inline constexpr double kMaxRobotAccelMps2 = 20.0;

/// (0, kMaxRobotSpeedMps]: a positive speed limit a robot can have.
inline params::Range robotSpeedRange() { return {0.0, kMaxRobotSpeedMps, true, false}; }
/// (0, kMaxRobotAccelMps2]: a positive acceleration or braking limit a robot can have.
inline params::Range robotAccelRange() { return {0.0, kMaxRobotAccelMps2, true, false}; }

}  // namespace navbench
