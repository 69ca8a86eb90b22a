#include "navbench/planner/delay_margin.hpp"

#include <algorithm>

namespace navbench::planner {

double delayStoppingExcess(double closing_mps, double delay_s, double brake_fraction,
                           double brake_mps2) {
  if (!(closing_mps > 0.0)) return 0.0;
  return closing_mps * delay_s +
         0.5 * closing_mps * closing_mps * (1.0 / brake_fraction - 1.0) / brake_mps2;
}

ObstacleSet withDelayMargin(const ObstacleSet& obstacles, const State2D& state,
                            const DelayMarginParams& params, const MotionLimits& limits) {
  const double radius_m = obstacles.robotRadius();
  ObstacleSet out(radius_m);
  // ObstacleSet::add inflates by the robot radius, so each stored (inflated) obstacle is
  // handed back with that radius taken off again.
  for (const StaticCircle& c : obstacles.circles()) {
    out.add(StaticCircle{c.center_m, c.radius_m - radius_m});
  }
  for (const StaticRectangle& r : obstacles.rectangles()) {
    const Vec2 nearest = state.position_m.cwiseMax(r.min_m).cwiseMin(r.max_m);
    const Vec2 toward = nearest - state.position_m;
    const double gap_m = toward.norm();
    // Inside the box (or on it) there is nothing left to close; the start escapes anyway.
    const double closing_mps =
        gap_m > 1e-9 ? std::max(0.0, state.velocity_mps.dot(toward) / gap_m) : 0.0;
    const double margin_m = delayStoppingExcess(closing_mps, params.margin_delay_s,
                                                params.margin_brake_fraction, limits.brake_mps2);
    out.add(StaticRectangle{r.min_m, r.max_m, r.corner_radius_m - radius_m + margin_m});
  }
  for (const MovingCircle& c : obstacles.movingCircles()) {
    out.add(MovingCircle{c.center_m, c.velocity_mps, c.radius_m - radius_m, c.horizon_s});
  }
  for (const PlannedCircle& c : obstacles.plannedCircles()) {
    out.add(PlannedCircle{c.samples, c.radius_m - radius_m});
  }
  return out;
}

}  // namespace navbench::planner
