#pragma once
// The heading part of every strategy: a time-optimal angular bang-bang profile from the
// current heading and yaw rate to the target heading, the short way round (or the long way
// when the robot already spins that way fast enough for it to be quicker).

#include "navbench/planner/bang_bang_1d.hpp"
#include "navbench/planner/strategy.hpp"

namespace navbench::planner {

/// A BangBang1D over the unwrapped turn angle. Limits: |omega| <= omega_max_radps and
/// |alpha| <= alpha_max_radps2 (the same limit for speeding up and braking).
class HeadingProfile {
 public:
  /// A profile that holds heading 0.
  HeadingProfile() = default;
  /// Throws std::invalid_argument on non-finite inputs or non-positive limits.
  HeadingProfile(double heading_rad, double yaw_rate_radps, double target_heading_rad,
                 const AngularLimits& limits);

  double duration() const { return profile_.duration(); }
  /// Heading at t_s seconds from now, wrapped to (-pi, pi].
  double headingAt(double t_s) const;
  double yawRateAt(double t_s) const { return profile_.velocity(t_s); }
  /// Signed total turn the profile makes, rad (may exceed pi in magnitude).
  double turn() const { return turn_rad_; }

 private:
  double start_rad_ = 0.0;
  double turn_rad_ = 0.0;
  BangBang1D profile_;
};

/// The yaw-rate command for this cycle: the profile's rate `lookahead_s` ahead, which the
/// robot's rate-limited controller reaches by then (see docs/strategies.md "Commands").
double headingCommand(double heading_rad, double yaw_rate_radps, double target_heading_rad,
                      const AngularLimits& limits, double lookahead_s);

}  // namespace navbench::planner
