// viaStates and timeThroughCorners (waypoint_timing.hpp): OMPL's bang-bang timing.
#include "navbench/planner/waypoint_timing.hpp"

#include <algorithm>
#include <cmath>

#include "navbench/planner/collision_checker.hpp"
#include "navbench/planner/obstacle_time.hpp"

namespace navbench::planner {
namespace {

// Via speeds tried, as fractions of the corner speed; the quickest collision-free one is
// used. The last (0) stops at every corner, so its legs are exactly the validated polyline.
constexpr double kViaSpeedScales[] = {1.0, 0.75, 0.5, 0.25, 0.0};

// The corner speed limits from the turn and the curvature (see viaStates), and the bisector.
void cornerLimits(const std::vector<Vec2>& waypoints_m, const Vec2& from_m,
                  const std::vector<double>& leg_in, const MotionLimits& limits, double factor,
                  double scale, std::vector<double>& speed, std::vector<Vec2>& direction) {
  const double a_mps2 = std::min(limits.accel_mps2, limits.brake_mps2);
  for (std::size_t i = 0; i + 1 < waypoints_m.size(); ++i) {
    const double l_in = leg_in[i];
    const double l_out = leg_in[i + 1];
    if (l_in < 1e-9 || l_out < 1e-9 || factor * scale <= 0.0) continue;
    const Vec2 in = (waypoints_m[i] - (i == 0 ? from_m : waypoints_m[i - 1])) / l_in;
    const Vec2 out = (waypoints_m[i + 1] - waypoints_m[i]) / l_out;
    const Vec2 bisector = in + out;
    if (bisector.norm() < 1e-9) continue;  // a reversal: stop there
    const double cos_turn = std::clamp(in.dot(out), -1.0, 1.0);
    const double turn_rad = std::acos(cos_turn);
    double v = factor * limits.vmax_mps * 0.5 * (1.0 + cos_turn);
    if (turn_rad > 1e-9) v = std::min(v, std::sqrt(a_mps2 * std::min(l_in, l_out) / turn_rad));
    speed[i] = scale * v;
    direction[i] = bisector.normalized();
  }
}

bool collidesInTime(const TrajectoryPath& path, bool escaping, const ObstacleSet& obstacles,
                    const CollisionCheckParams& check) {
  if (!escaping) return checkTrajectory(path, obstacles, check).collides;
  const double escape_end_s = path.segments().front().length_s;
  return checkTrajectory(TrajectoryTail{&path, escape_end_s}, advancedBy(obstacles, escape_end_s),
                         check)
      .collides;
}

}  // namespace

std::vector<State2D> viaStates(const Vec2& from_m, double from_speed_mps,
                               const std::vector<Vec2>& waypoints_m, double goal_speed_mps,
                               const MotionLimits& limits, double factor, double scale) {
  const std::size_t n = waypoints_m.size();
  std::vector<State2D> via;
  if (n < 2) return via;
  std::vector<double> speed(n, 0.0);  // index i: at waypoints_m[i]; the last is the goal
  std::vector<Vec2> direction(n, Vec2::Zero());
  std::vector<double> leg_in(n, 0.0);  // length of the leg arriving at waypoints_m[i]
  for (std::size_t i = 0; i < n; ++i) {
    leg_in[i] = (waypoints_m[i] - (i == 0 ? from_m : waypoints_m[i - 1])).norm();
  }
  cornerLimits(waypoints_m, from_m, leg_in, limits, factor, scale, speed, direction);
  speed[n - 1] = goal_speed_mps;
  double reachable = from_speed_mps;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    reachable = std::sqrt(reachable * reachable + 2.0 * limits.accel_mps2 * leg_in[i]);
    speed[i] = std::min(speed[i], reachable);
    reachable = speed[i];
  }
  double brakeable = goal_speed_mps;
  for (std::size_t i = n - 1; i-- > 0;) {
    brakeable = std::sqrt(brakeable * brakeable + 2.0 * limits.brake_mps2 * leg_in[i + 1]);
    speed[i] = std::min(speed[i], brakeable);
    brakeable = speed[i];
  }
  for (std::size_t i = 0; i + 1 < n; ++i) via.push_back({waypoints_m[i], speed[i] * direction[i]});
  return via;
}

TimedWaypoints timeThroughCorners(const State2D& start, const std::vector<Vec2>& waypoints_m,
                                  const Vec2& goal_velocity_mps, bool escaping,
                                  const MotionLimits& limits, const ObstacleSet& obstacles,
                                  const CornerTiming& timing) {
  const bool has_corners = waypoints_m.size() > 1 && timing.corner_speed_factor > 0.0;
  std::vector<TrajectoryPath> candidates;
  for (const double scale : kViaSpeedScales) {
    const std::vector<State2D> via =
        viaStates(start.position_m, start.velocity_mps.norm(), waypoints_m,
                  goal_velocity_mps.norm(), limits, timing.corner_speed_factor, scale);
    candidates.push_back(
        TrajectoryPath::through(start, via, {waypoints_m.back(), goal_velocity_mps}, limits));
    if (!has_corners) break;  // without corners every rung is the same trajectory
  }
  // Faster corners are not always faster overall (a bulge can cost more than it saves).
  // Stable, so ties keep rung order.
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return candidates[a].duration() < candidates[b].duration();
  });
  const CollisionCheckParams check{timing.check_dt_s, 0.0, true};
  for (const std::size_t i : order) {
    if (!collidesInTime(candidates[i], escaping, obstacles, check)) return {candidates[i], false};
  }
  // All collide: the one that stops at every corner follows the validated polyline.
  return {candidates.back(), true};
}

}  // namespace navbench::planner
