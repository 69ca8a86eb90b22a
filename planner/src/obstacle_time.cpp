#include "navbench/planner/obstacle_time.hpp"

#include <cmath>

namespace navbench::planner {

ObstacleSet advancedBy(const ObstacleSet& obstacles, double t0_s) {
  ObstacleSet out(0.0);  // members are already inflated
  for (const auto& c : obstacles.circles()) out.add(c);
  for (const auto& r : obstacles.rectangles()) out.add(r);
  for (const auto& m : obstacles.movingCircles()) {
    out.add(MovingCircle{m.centerAt(t0_s), m.velocity_mps, m.radius_m,
                         std::max(0.0, m.horizon_s - t0_s)});
  }
  for (const auto& planned : obstacles.plannedCircles()) {
    PlannedCircle shifted = planned;
    for (auto& sample : shifted.samples) sample.t_s -= t0_s;
    out.add(shifted);
  }
  return out;
}

ObstacleSet sweptObstacles(const ObstacleSet& obstacles, double horizon_s, double dt_s) {
  ObstacleSet out(0.0);
  for (const auto& c : obstacles.circles()) out.add(c);
  for (const auto& r : obstacles.rectangles()) out.add(r);
  for (const auto& m : obstacles.movingCircles()) {
    const double until_s = std::min(horizon_s, m.horizon_s);
    const auto steps = static_cast<int>(std::ceil(until_s / dt_s));
    for (int k = 0; k <= steps; ++k) {
      out.add(StaticCircle{m.centerAt(std::min(k * dt_s, until_s)), m.radius_m});
    }
  }
  for (const auto& planned : obstacles.plannedCircles()) {
    const auto steps = static_cast<int>(std::ceil(horizon_s / dt_s));
    for (int k = 0; k <= steps; ++k) {
      out.add(StaticCircle{planned.centerAt(std::min(k * dt_s, horizon_s)), planned.radius_m});
    }
  }
  return out;
}

}  // namespace navbench::planner
