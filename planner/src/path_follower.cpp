#include "navbench/planner/path_follower.hpp"

#include <algorithm>

namespace navbench::planner {

std::size_t PathFollower::aim(const std::vector<Vec2>& waypoints_m, std::size_t next,
                              const Vec2& position_m, const SegmentFree& can_cut) const {
  if (waypoints_m.empty()) return 0;
  const std::size_t last = waypoints_m.size() - 1;
  next = std::min(next, last);
  while (next < last && ((waypoints_m[next] - position_m).norm() <= reach_radius_m ||
                         (can_cut && can_cut(position_m, waypoints_m[next + 1])))) {
    ++next;
  }
  return next;
}

}  // namespace navbench::planner
