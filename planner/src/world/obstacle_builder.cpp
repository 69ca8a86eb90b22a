#include "navbench/planner/obstacle_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace navbench::planner {
namespace {

// A plan ObstacleSet::add accepts: non-empty, finite, time never going back.
bool usablePlan(const std::vector<TrajectoryPoint>& plan) {
  if (plan.empty()) return false;
  double previous_t_s = -std::numeric_limits<double>::infinity();
  for (const auto& sample : plan) {
    if (!std::isfinite(sample.t_s) || !sample.position_m.allFinite() || sample.t_s < previous_t_s) {
      return false;
    }
    previous_t_s = sample.t_s;
  }
  return true;
}

}  // namespace

std::vector<StaticRectangle> staticRectangles(const FieldGeometry& field,
                                              const ObstacleOptions& options) {
  std::vector<StaticRectangle> rectangles;
  const double half_l = field.halfLength();
  const double half_w = field.halfWidth();
  // Inner faces of the boundary walls.
  const double wall_x = half_l + field.boundary_width_m;
  const double wall_y = half_w + field.boundary_width_m;

  if (options.avoid_defense_areas) {
    const double half_dw = field.defense_width_m / 2.0;
    const double front_x = half_l - field.defense_depth_m;
    // Blue defends negative x. Behind the goal line the area continues to the wall, as
    // FieldGeometry::defenseAreaSignedDistance counts it.
    rectangles.push_back(
        {Vec2(-wall_x, -half_dw), Vec2(-front_x, half_dw), options.defense_area_margin_m});
    rectangles.push_back(
        {Vec2(front_x, -half_dw), Vec2(wall_x, half_dw), options.defense_area_margin_m});
  }
  if (options.avoid_field_boundary) {
    const double t = options.boundary_wall_thickness_m;
    rectangles.push_back({Vec2(wall_x, -wall_y - t), Vec2(wall_x + t, wall_y + t)});
    rectangles.push_back({Vec2(-wall_x - t, -wall_y - t), Vec2(-wall_x, wall_y + t)});
    rectangles.push_back({Vec2(-wall_x - t, wall_y), Vec2(wall_x + t, wall_y + t)});
    rectangles.push_back({Vec2(-wall_x - t, -wall_y - t), Vec2(wall_x + t, -wall_y)});
  }
  if (options.avoid_goal_walls) {
    const double gt = options.goal_wall_thickness_m;
    const double half_gw = field.goal_width_m / 2.0;
    const double back_x = half_l + field.goal_depth_m;
    // Like the simulator, the back wall fills the gap to the boundary wall (no robot fits).
    const double back_thickness = std::max(gt, wall_x - back_x);
    for (const double s : {1.0, -1.0}) {
      const auto box = [&](double x0, double x1, double y0, double y1) {
        return StaticRectangle{Vec2(std::min(s * x0, s * x1), y0),
                               Vec2(std::max(s * x0, s * x1), y1)};
      };
      rectangles.push_back(box(back_x, back_x + back_thickness, -half_gw - gt, half_gw + gt));
      rectangles.push_back(box(half_l, back_x, half_gw, half_gw + gt));
      rectangles.push_back(box(half_l, back_x, -half_gw - gt, -half_gw));
    }
  }
  return rectangles;
}

ObstacleSet buildObstacles(const WorldModel& world, const RobotKey& self,
                           const FieldGeometry& field, const ObstacleOptions& options,
                           const std::map<RobotKey, std::vector<TrajectoryPoint>>& teammate_plans,
                           double now_s) {
  ObstacleSet obstacles(field.robot_radius_m);
  const double robot_radius_m = field.robot_radius_m + options.extra_margin_m;
  for (const TrackedRobot& other : world.robots()) {
    if (other.robot == self) continue;
    if (other.robot.team == self.team) {
      const auto plan = teammate_plans.find(other.robot);
      if (plan != teammate_plans.end() && usablePlan(plan->second)) {
        obstacles.add(PlannedCircle{plan->second, robot_radius_m});
        continue;
      }
    }
    const RobotState now = other.filteredAt(now_s);
    obstacles.add(MovingCircle{now.position_m, now.velocity_mps, robot_radius_m,
                               options.prediction_horizon_s});
  }
  for (const StaticRectangle& rectangle : staticRectangles(field, options)) {
    obstacles.add(rectangle);
  }
  if (options.avoid_ball_center_m) {
    obstacles.add(StaticCircle{*options.avoid_ball_center_m, options.avoid_ball_radius_m});
  }
  return obstacles;
}

}  // namespace navbench::planner
