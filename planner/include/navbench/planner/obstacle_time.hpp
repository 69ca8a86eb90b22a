#pragma once
// Obstacles and trajectories seen from a later instant, and moving obstacles swept into
// static copies: what checking a plan's tail, or planning around where robots will be,
// needs.

#include <algorithm>

#include "navbench/common/types.hpp"
#include "navbench/planner/obstacles.hpp"
#include "navbench/planner/trajectory_path.hpp"

namespace navbench::planner {

/// The part of a trajectory after t0_s, seen with its own clock (t = 0 at t0_s), for
/// checkTrajectory.
struct TrajectoryTail {
  const TrajectoryPath* path;
  double t0_s;
  double duration() const { return std::max(0.0, path->duration() - t0_s); }
  Vec2 position(double t_s) const { return path->position(t_s + t0_s); }
};

/// The (already inflated) obstacles as they will be t0_s from now, with a clock starting then.
ObstacleSet advancedBy(const ObstacleSet& obstacles, double t0_s);

/// Moving and planned robots replaced by static copies along their motion every dt_s up to
/// horizon_s (a moving robot's own horizon caps it); static obstacles unchanged.
ObstacleSet sweptObstacles(const ObstacleSet& obstacles, double horizon_s, double dt_s);

}  // namespace navbench::planner
