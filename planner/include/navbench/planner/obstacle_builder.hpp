#pragma once
// Turns the world model and the field into the obstacles one robot plans against.

#include <map>
#include <optional>
#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/common/types.hpp"
#include "navbench/planner/bang_bang_2d.hpp"
#include "navbench/planner/obstacles.hpp"
#include "navbench/planner/world_model.hpp"

namespace navbench::planner {

struct ObstacleOptions {
  /// Both defense areas, from the task flag. Each is its rectangle extended behind the goal
  /// line to the boundary wall, as the referee measures it (FieldGeometry).
  bool avoid_defense_areas = true;
  /// Extra distance kept from the defense areas, m (the rules ask 0.2 m in STOP).
  double defense_area_margin_m = 0.0;
  /// Keep the robot inside the field and its run-off: the boundary walls as rectangles just
  /// outside the run-off area.
  bool avoid_field_boundary = true;
  double boundary_wall_thickness_m = 0.2;
  /// The goals' side and back walls as thin rectangles (same placement as the simulator).
  bool avoid_goal_walls = true;
  double goal_wall_thickness_m = 0.02;
  /// Other robots are circles moving at their filtered velocity for this long, then still, s.
  double prediction_horizon_s = 0.8;
  /// Added to every robot obstacle's radius (e.g. more room in STOP), m.
  double extra_margin_m = 0.0;
  /// STOP: keep avoid_ball_radius_m between the ball's centre and the robot's body.
  std::optional<Vec2> avoid_ball_center_m;
  double avoid_ball_radius_m = 0.5;
};

/// The static rectangles alone (defense areas, boundary walls, goal walls) as physical
/// geometry (not inflated), each group only if asked, in a fixed order: defense areas
/// (blue, yellow), boundary walls (+x, -x, +y, -y), goal walls (per goal, +x then -x: back,
/// +y side, -y side).
std::vector<StaticRectangle> staticRectangles(const FieldGeometry& field,
                                              const ObstacleOptions& options);

/// Obstacles for robot `self`: every other live tracked robot (own team and opponents) as a
/// moving circle from its filtered state extrapolated to now_s, EXCEPT teammates present in
/// `teammate_plans`, which follow their planned trajectory (t = 0 is now) as a
/// PlannedCircle. A plan that is empty or not finite, or goes back in time, is ignored (that
/// teammate is a moving circle). Plans of robots not tracked (or of `self`, or of the other
/// team) are ignored. Static: defense areas (if asked), field boundary, goal walls, the
/// ball circle. Robots are circles of field.robot_radius_m + extra_margin_m; the set
/// inflates everything once by field.robot_radius_m.
ObstacleSet buildObstacles(const WorldModel& world, const RobotKey& self,
                           const FieldGeometry& field, const ObstacleOptions& options,
                           const std::map<RobotKey, std::vector<TrajectoryPoint>>& teammate_plans,
                           double now_s);

}  // namespace navbench::planner
