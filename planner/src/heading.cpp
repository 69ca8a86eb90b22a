#include "navbench/planner/heading.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace navbench::planner {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

MotionLimits angularAsMotion(const AngularLimits& limits) {
  if (!(std::isfinite(limits.omega_max_radps) && limits.omega_max_radps > 0.0 &&
        std::isfinite(limits.alpha_max_radps2) && limits.alpha_max_radps2 > 0.0)) {
    throw std::invalid_argument(
        "HeadingProfile: angular limits must be finite and > 0, got omega_max_radps=" +
        std::to_string(limits.omega_max_radps) +
        " alpha_max_radps2=" + std::to_string(limits.alpha_max_radps2));
  }
  return {limits.omega_max_radps, limits.alpha_max_radps2, limits.alpha_max_radps2};
}

}  // namespace

HeadingProfile::HeadingProfile(double heading_rad, double yaw_rate_radps, double target_heading_rad,
                               const AngularLimits& limits)
    : start_rad_(heading_rad) {
  if (!std::isfinite(heading_rad) || !std::isfinite(yaw_rate_radps) ||
      !std::isfinite(target_heading_rad)) {
    throw std::invalid_argument("HeadingProfile: non-finite heading, yaw rate or target");
  }
  const MotionLimits motion = angularAsMotion(limits);
  const double short_turn = wrapAngle(target_heading_rad - heading_rad);
  // A fast spin the other way can make the long way round quicker than braking and
  // turning back; the three nearest equivalent targets cover every case that matters.
  bool first = true;
  for (const double turn : {short_turn, short_turn - kTwoPi, short_turn + kTwoPi}) {
    BangBang1D candidate(0.0, yaw_rate_radps, turn, 0.0, motion);
    if (first || candidate.duration() < profile_.duration() - 1e-12) {
      profile_ = candidate;
      turn_rad_ = turn;
      first = false;
    }
  }
}

double HeadingProfile::headingAt(double t_s) const {
  return wrapAngle(start_rad_ + profile_.position(t_s));
}

double headingCommand(double heading_rad, double yaw_rate_radps, double target_heading_rad,
                      const AngularLimits& limits, double lookahead_s) {
  const HeadingProfile profile(heading_rad, yaw_rate_radps, target_heading_rad, limits);
  return profile.yawRateAt(lookahead_s);
}

}  // namespace navbench::planner
