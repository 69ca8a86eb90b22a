#pragma once
// Plain TBB's delay margin (docs/strategies.md, "TBB's delay margin"): a robot that plans
// from the stale vision state stops later than its plan believes, so the static obstacles
// grow by that extra stopping distance at the speed the robot closes on each.

#include "navbench/common/params.hpp"
#include "navbench/planner/bang_bang_2d.hpp"
#include "navbench/planner/motion_limits.hpp"
#include "navbench/planner/obstacles.hpp"

namespace navbench::planner {

struct DelayMarginParams {
  bool delay_margin = true;
  double margin_delay_s = 0.082;
  double margin_brake_fraction = 0.4;

  template <class V>
  void declare(V& v) {
    v.flag("delay_margin", delay_margin,
           "grow the static obstacles (defense areas, walls) by the extra stopping distance of "
           "the delayed loop toward each");
    v.number("margin_delay_s", margin_delay_s, "s", params::between(0.0, 1.0),
             "delay margin: vision + actuation delay the robot runs on unseen before its "
             "braking starts (thesis: 0.082)");
    v.number("margin_brake_fraction", margin_brake_fraction, "",
             params::Range{0.0, 1.0, true, false},
             "delay margin: the fraction of the braking limit the delayed loop achieves "
             "(measured 0.45 with noisy vision, docs/strategies.md)");
  }
};

/// How much further than its plan a robot closing on an obstacle at closing_mps stops when
/// it starts braking delay_s late and then brakes at brake_fraction of brake_mps2:
/// v * delay + v^2 / 2 * (1 / (fraction * brake) - 1 / brake), m; 0 for v <= 0.
double delayStoppingExcess(double closing_mps, double delay_s, double brake_fraction,
                           double brake_mps2);

/// `obstacles` with every static rectangle grown by delayStoppingExcess at the speed at which
/// `state` closes on it (its velocity toward the rectangle's nearest point; 0 when moving
/// away, or inside). Circles, moving and planned obstacles are unchanged.
ObstacleSet withDelayMargin(const ObstacleSet& obstacles, const State2D& state,
                            const DelayMarginParams& params, const MotionLimits& limits);

}  // namespace navbench::planner
