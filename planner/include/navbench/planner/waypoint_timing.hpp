#pragma once
// Waypoint timing: a polyline (start first, goal last) given times. Two laws:
//  * walkWaypoints (VG): walk the polyline at a speed law, one sample per step;
//  * timeThroughCorners (OMPL): bang-bang legs through via states at the corners, at
//    several corner speeds, the quickest collision-free one against the time-aware
//    obstacles.

#include <cstddef>
#include <functional>
#include <vector>

#include "navbench/planner/bang_bang_2d.hpp"
#include "navbench/planner/obstacles.hpp"
#include "navbench/planner/trajectory_path.hpp"

namespace navbench::planner {

/// The speed to walk at from `at_m` on segment `segment` (waypoints segment -> segment+1), m/s.
using SpeedLaw = std::function<double(const Vec2& at_m, std::size_t segment)>;

struct WaypointWalk {
  double sample_dt_s = 0.05;          ///< one sample per step of this, s
  double arrival_tolerance_m = 0.01;  ///< the walk ends this close to the goal, m
  double max_s = 20.0;                ///< ...or after this long, s
};

/// Samples from t = 0 at waypoints_m[0]: each step moves speed * dt along the polyline
/// (passing corners within one step), the velocity points along the current segment, and
/// the speed is re-read from `speed_at` after every step; 0 on arrival, where it ends.
/// Needs at least two waypoints (a single one gives the sample at t = 0).
std::vector<TrajectoryPoint> walkWaypoints(const std::vector<Vec2>& waypoints_m,
                                           const SpeedLaw& speed_at, const WaypointWalk& walk);

/// The via states of the corners waypoints_m[0 .. n-2] after `from_m` (the goal,
/// waypoints_m.back(), is no via). A corner is passed along the bisector of its two legs, so
/// the trajectory stays on the outside of a turn around the obstacle that made it. Its speed
/// is the least of: factor * vmax * (1 + cos turn) / 2 (full speed straight on, half at 90
/// degrees, zero for a reversal); sqrt(a * L / turn), L the shorter leg (a corner bends like
/// an arc of radius >= L / turn, so this bounds the centripetal acceleration); and what is
/// reachable along the polyline from from_speed_mps (accel limit) and toward goal_speed_mps
/// (braking limit). a is the smaller of the two limits; `scale` multiplies the corner speeds.
std::vector<State2D> viaStates(const Vec2& from_m, double from_speed_mps,
                               const std::vector<Vec2>& waypoints_m, double goal_speed_mps,
                               const MotionLimits& limits, double factor, double scale);

struct CornerTiming {
  double corner_speed_factor = 1.0;  ///< via speed with no turn, fraction of vmax
  double check_dt_s = 0.025;         ///< collision check spacing, s
};

struct TimedWaypoints {
  TrajectoryPath path;
  bool collides = true;  ///< every corner-speed rung collides; path is the one stopping at each
};

/// start -> waypoints_m (goal last, at goal_velocity_mps), timed with corner speeds scaled by
/// 1, 0.75, 0.5, 0.25 and 0, and checked against `obstacles` in time (every check_dt_s). The
/// quickest collision-free rung wins: timing is cheap, checking is not, so rungs are checked
/// in order of duration. With `escaping` the first leg leaves an obstacle and is not checked;
/// the rest is, against the obstacles as they will be when that leg ends.
TimedWaypoints timeThroughCorners(const State2D& start, const std::vector<Vec2>& waypoints_m,
                                  const Vec2& goal_velocity_mps, bool escaping,
                                  const MotionLimits& limits, const ObstacleSet& obstacles,
                                  const CornerTiming& timing);

}  // namespace navbench::planner
