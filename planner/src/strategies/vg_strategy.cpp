#include <algorithm>
#include <cmath>

#include "navbench/planner/heading.hpp"
#include "navbench/planner/strategies/vg.hpp"
#include "navbench/planner/strategy_registry.hpp"

namespace navbench::planner {

void VgParams::validate(const std::string& strategy) const {
  requireParam(min_speed_mps >= 0.0, strategy, "min_speed_mps", ">= 0", min_speed_mps);
  requireParam(max_speed_mps > 0.0, strategy, "max_speed_mps", "> 0", max_speed_mps);
  requireParam(min_speed_mps <= max_speed_mps, strategy, "min_speed_mps", "<= max_speed_mps",
               min_speed_mps);
  requireParam(speed_gain_per_s > 0.0, strategy, "speed_gain_per_s", "> 0", speed_gain_per_s);
  requireParam(approach_decel_mps2 > 0.0, strategy, "approach_decel_mps2", "> 0",
               approach_decel_mps2);
  requireParam(switch_radius_m >= 0.0, strategy, "switch_radius_m", ">= 0", switch_radius_m);
  requireParam(circle_sides >= 3, strategy, "circle_sides", ">= 3", circle_sides);
  requireParam(vertex_margin_m >= 0.0, strategy, "vertex_margin_m", ">= 0", vertex_margin_m);
  requireParam(sample_dt_s > 0.0, strategy, "sample_dt_s", "> 0", sample_dt_s);
  requireParam(arrival_tolerance_m > 0.0, strategy, "arrival_tolerance_m", "> 0",
               arrival_tolerance_m);
  requireParam(max_rollout_s > 0.0, strategy, "max_rollout_s", "> 0", max_rollout_s);
}

Vec2 discreteNavigatorCommand(const std::vector<Vec2>& waypoints_m, const Vec2& position_m,
                              const VgParams& params, double vmax_mps, std::size_t& next_index) {
  if (waypoints_m.empty()) return Vec2::Zero();
  const std::size_t last = waypoints_m.size() - 1;
  next_index = std::clamp<std::size_t>(next_index, std::min<std::size_t>(1, last), last);
  // Switch only forward, and never past the goal: the goal is approached, not skipped.
  while (next_index < last &&
         (waypoints_m[next_index] - position_m).norm() <= params.switch_radius_m) {
    ++next_index;
  }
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

VgStrategy::VgStrategy(const VgParams& params) : params_(params) { params_.validate("vg"); }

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
  const WaypointPath path = planVisibilityPath(
      position, input.target_position_m, obstaclePolygons(input.obstacles, 0.0, graph));
  if (path.status != PathStatus::kFound || path.waypoints_m.size() < 2) {
    // Enclosed: stopping is the only safe command; the plan is to stay.
    out.samples.push_back({0.0, position, Vec2::Zero(), Vec2::Zero()});
    return out;
  }
  out.start_escaped = path.start_escaped;
  out.goal_moved = path.goal_moved;

  std::size_t next = 1;
  out.command_velocity_mps =
      discreteNavigatorCommand(path.waypoints_m, position, params_, input.limits.vmax_mps, next);
  out.reference_velocity_mps = out.command_velocity_mps;

  // The plan is the waypoint polyline itself, timed by walking along it at the speed the
  // navigator law commands at each point. (The robot cuts corners when it switches within
  // the radius; the plan does not, so it never enters a polygon.)
  const std::vector<Vec2>& w = path.waypoints_m;
  const std::size_t last = w.size() - 1;
  const auto speedAt = [&](const Vec2& q, std::size_t segment) {
    std::size_t target = segment + 1;
    return discreteNavigatorCommand(w, q, params_, input.limits.vmax_mps, target).norm();
  };
  const auto direction = [&](std::size_t segment) -> Vec2 {
    const Vec2 d = w[std::min(segment + 1, last)] - w[std::min(segment, last - 1)];
    const double n = d.norm();
    return n > 1e-12 ? Vec2(d / n) : Vec2::Zero();
  };
  std::size_t segment = 0;
  Vec2 q = w[0];
  double speed = speedAt(q, segment);
  double t_s = 0.0;
  out.samples.push_back({0.0, q, direction(segment) * speed, Vec2::Zero()});
  const auto steps = static_cast<long>(std::ceil(params_.max_rollout_s / params_.sample_dt_s));
  for (long i = 0; i < steps && segment < last; ++i) {
    double travel_m = speed * params_.sample_dt_s;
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
    t_s += params_.sample_dt_s;
    const bool arrived = segment == last || (w[last] - q).norm() <= params_.arrival_tolerance_m;
    speed = arrived ? 0.0 : speedAt(q, segment);
    out.samples.push_back({t_s, q, direction(segment) * speed, Vec2::Zero()});
    if (arrived) break;
  }
  out.estimated_time_to_goal_s = t_s;
  return out;
}

std::unique_ptr<NavigationStrategy> makeVgStrategy(const YAML::Node& params,
                                                   std::uint64_t /*seed: VG is deterministic*/) {
  VgParams p;
  parseParams("vg", params, p);
  return std::make_unique<VgStrategy>(p);
}

std::string vgDefaultsYaml() { return paramsYaml(VgParams{}); }

}  // namespace navbench::planner
