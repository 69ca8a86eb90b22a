#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "navbench/planner/heading.hpp"
#include "navbench/planner/path_follower.hpp"
#include "navbench/planner/strategies/vg.hpp"
#include "navbench/planner/waypoint_timing.hpp"

namespace navbench::planner {

void VgParams::validate() const {
  if (min_speed_mps > max_speed_mps) {
    throw std::invalid_argument("min_speed_mps must be <= max_speed_mps");
  }
}

Vec2 discreteNavigatorCommand(const std::vector<Vec2>& waypoints_m, const Vec2& position_m,
                              const VgParams& params, double vmax_mps, std::size_t& next_index) {
  if (waypoints_m.empty()) return Vec2::Zero();
  const std::size_t last = waypoints_m.size() - 1;
  // Switch only forward, and never past the goal: the goal is approached, not skipped.
  next_index = PathFollower{params.switch_radius_m}.aim(
      waypoints_m, std::max<std::size_t>(next_index, std::min<std::size_t>(1, last)), position_m);
  const Vec2 to_target = waypoints_m[next_index] - position_m;
  const double distance_m = to_target.norm();
  if (distance_m < 1e-9) return Vec2::Zero();
  const double vmax = std::min(params.max_speed_mps, vmax_mps);
  double speed = std::min({vmax, params.speed_gain_per_s * distance_m,
                           std::sqrt(2.0 * params.approach_decel_mps2 * distance_m)});
  // The floor keeps the robot moving through intermediate waypoints; at the goal the
  // proportional tail is what makes it settle instead of oscillating around it.
  if (next_index < last) speed = std::max(speed, std::min(params.min_speed_mps, vmax));
  return to_target * (speed / distance_m);
}

VgStrategy::VgStrategy(const VgParams& params) : params_(params) { params::check(params_, "vg"); }

PlanningOutput VgStrategy::plan(const PlanningInput& input) {
  validatePlanningInput(input, "vg");
  PlanningOutput out;
  const Vec2 position = input.filtered.position_m;
  out.planned_from = {position, input.filtered.velocity_mps};
  out.reference_position_m = position;
  out.command_omega_radps =
      headingCommand(input.filtered.heading_rad, input.filtered.yaw_rate_radps,
                     input.target_heading_rad, input.angular, input.cycle_dt_s);

  const VisibilityGraphParams graph{params_.circle_sides, params_.vertex_margin_m};
  const WaypointPath path = planVisibilityPath(position, input.target_position_m,
                                               obstaclePolygons(input.obstacles, 0.0, graph));
  if (path.status != PathStatus::kFound || path.waypoints_m.size() < 2) {
    // Enclosed: stopping is the only safe command; the plan is to stay.
    out.status = PlanStatus::kNoPath;
    out.samples.push_back({0.0, position, Vec2::Zero(), Vec2::Zero()});
    return out;
  }
  out.start_escaped = path.start_escaped;
  out.goal_moved = path.goal_moved;
  out.status = planStatusOf(true, false, out.start_escaped, out.goal_moved);

  std::size_t next = 1;
  out.command_velocity_mps =
      discreteNavigatorCommand(path.waypoints_m, position, params_, input.limits.vmax_mps, next);
  out.reference_velocity_mps = out.command_velocity_mps;

  // The plan is the waypoint polyline itself, walked at the speed the navigator law commands
  // at each point. (The robot cuts corners when it switches within the radius; the plan does
  // not, so it never enters a polygon.)
  const std::vector<Vec2>& w = path.waypoints_m;
  const auto speedAt = [&](const Vec2& q, std::size_t segment) {
    std::size_t target = segment + 1;
    return discreteNavigatorCommand(w, q, params_, input.limits.vmax_mps, target).norm();
  };
  out.samples = walkWaypoints(
      w, speedAt, {params_.sample_dt_s, params_.arrival_tolerance_m, params_.max_rollout_s});
  out.estimated_time_to_goal_s = out.samples.back().t_s;
  return out;
}

}  // namespace navbench::planner
