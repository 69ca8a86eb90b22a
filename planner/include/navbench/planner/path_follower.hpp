#pragma once
// Following a waypoint polyline: which waypoint to head for now. One rule for VG's discrete
// navigator (a waypoint within the switch radius is passed) and OMPL's path reuse (a corner
// within 5 cm is passed, and so is one the robot can already cut with a free segment).

#include <cstddef>
#include <functional>
#include <vector>

#include "navbench/common/types.hpp"

namespace navbench::planner {

/// Whether the straight segment from -> to is free (for cutting a corner).
using SegmentFree = std::function<bool(const Vec2& from_m, const Vec2& to_m)>;

struct PathFollower {
  /// A waypoint within this distance of the robot counts as reached, m.
  double reach_radius_m = 0.1;

  /// The index of the waypoint to head for: from `next` on, every waypoint before the last
  /// (the goal) is passed while it is reached from `position_m` or, with `can_cut`, while
  /// can_cut(position_m, the waypoint after it) holds. Never goes back, never past the goal;
  /// `next` beyond the goal gives the goal. 0 for an empty path.
  std::size_t aim(const std::vector<Vec2>& waypoints_m, std::size_t next, const Vec2& position_m,
                  const SegmentFree& can_cut = {}) const;
};

}  // namespace navbench::planner
