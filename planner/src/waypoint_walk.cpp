// walkWaypoints (waypoint_timing.hpp): VG's timed rollout of its polyline.
#include <algorithm>
#include <cmath>

#include "navbench/planner/waypoint_timing.hpp"

namespace navbench::planner {

std::vector<TrajectoryPoint> walkWaypoints(const std::vector<Vec2>& w, const SpeedLaw& speed_at,
                                           const WaypointWalk& walk) {
  std::vector<TrajectoryPoint> samples;
  if (w.empty()) return samples;
  if (w.size() < 2) {
    samples.push_back({0.0, w[0], Vec2::Zero(), Vec2::Zero()});
    return samples;
  }
  const std::size_t last = w.size() - 1;
  const auto direction = [&](std::size_t segment) -> Vec2 {
    const Vec2 d = w[std::min(segment + 1, last)] - w[std::min(segment, last - 1)];
    const double n = d.norm();
    return n > 1e-12 ? Vec2(d / n) : Vec2::Zero();
  };
  std::size_t segment = 0;
  Vec2 q = w[0];
  double speed = speed_at(q, segment);
  double t_s = 0.0;
  samples.push_back({0.0, q, direction(segment) * speed, Vec2::Zero()});
  const auto steps = static_cast<long>(std::ceil(walk.max_s / walk.sample_dt_s));
  for (long i = 0; i < steps && segment < last; ++i) {
    double travel_m = speed * walk.sample_dt_s;
    while (travel_m > 0.0 && segment < last) {
      const double left_m = (w[segment + 1] - q).norm();
      if (travel_m >= left_m) {
        q = w[segment + 1];
        travel_m -= left_m;
        ++segment;
      } else {
        q += direction(segment) * travel_m;
        travel_m = 0.0;
      }
    }
    t_s += walk.sample_dt_s;
    const bool arrived = segment == last || (w[last] - q).norm() <= walk.arrival_tolerance_m;
    speed = arrived ? 0.0 : speed_at(q, segment);
    samples.push_back({t_s, q, direction(segment) * speed, Vec2::Zero()});
    if (arrived) break;
  }
  return samples;
}

}  // namespace navbench::planner
