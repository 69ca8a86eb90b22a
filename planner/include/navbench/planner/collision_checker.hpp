#pragma once
// Checks a trajectory against an ObstacleSet over time, by sampling.

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "navbench/planner/obstacles.hpp"

namespace navbench::planner {

struct CollisionCheckParams {
  /// Sample spacing, s. 0.025 s at 3 m/s is 7.5 cm of travel, under a robot radius.
  double dt_s = 0.025;
  /// The end point is also checked for this long after the trajectory ends, s (ER-Force
  /// holds it for 0.5 s against moving obstacles).
  double hold_end_s = 0.0;
  /// Stop at the first colliding sample; min_clearance_m then covers the samples up to it.
  bool stop_at_first_collision = true;
};

/// The outcome of one check; a collision is a value, not an error.
struct CollisionReport {
  bool collides = false;
  /// Time of the first sample inside an obstacle, s; +infinity when none.
  double first_collision_s = std::numeric_limits<double>::infinity();
  /// Smallest signed distance to any (inflated) obstacle over the checked samples, m.
  double min_clearance_m = std::numeric_limits<double>::infinity();
  double min_clearance_at_s = 0.0;
  int samples_checked = 0;
};

/// Samples t = 0, dt, 2 dt, ... and always the last instant duration() + hold_end_s, and
/// queries the obstacles at the same time. `Trajectory` needs position(t) and duration().
/// Throws std::invalid_argument unless dt_s > 0 and hold_end_s >= 0.
template <class Trajectory>
CollisionReport checkTrajectory(const Trajectory& trajectory, const ObstacleSet& obstacles,
                                const CollisionCheckParams& params = {}) {
  if (!(params.dt_s > 0.0) || !(params.hold_end_s >= 0.0)) {
    throw std::invalid_argument("checkTrajectory: need dt_s > 0 and hold_end_s >= 0, got dt_s=" +
                                std::to_string(params.dt_s) +
                                " hold_end_s=" + std::to_string(params.hold_end_s));
  }
  CollisionReport report;
  const double t_end_s = trajectory.duration() + params.hold_end_s;
  const auto steps = static_cast<long>(std::ceil(t_end_s / params.dt_s));
  for (long i = 0; i <= steps; ++i) {
    const double t_s = std::min(static_cast<double>(i) * params.dt_s, t_end_s);
    const double d = obstacles.distance(trajectory.position(t_s), t_s);
    ++report.samples_checked;
    if (d < report.min_clearance_m) {
      report.min_clearance_m = d;
      report.min_clearance_at_s = t_s;
    }
    if (d < 0.0 && !report.collides) {
      report.collides = true;
      report.first_collision_s = t_s;
      if (params.stop_at_first_collision) break;
    }
  }
  return report;
}

}  // namespace navbench::planner
