#include "planner_messages.hpp"

#include "navbench/node/wire.hpp"

namespace navbench::planner_node {

namespace {

nbmsg::trajectory_sample_t wireSample(const planner::TrajectoryPoint& p) {
  nbmsg::trajectory_sample_t s{};
  s.t = p.t_s;
  s.x = p.position_m.x();
  s.y = p.position_m.y();
  s.vx = p.velocity_mps.x();
  s.vy = p.velocity_mps.y();
  return s;
}

nbmsg::nav_obstacle_t circle(std::int8_t kind, const Vec2& center_m, const Vec2& velocity_mps,
                             double radius_m) {
  nbmsg::nav_obstacle_t o{};
  o.kind = kind;
  o.x = o.max_x = center_m.x();
  o.y = o.max_y = center_m.y();
  o.vx = velocity_mps.x();
  o.vy = velocity_mps.y();
  o.radius = radius_m;
  return o;
}

// A plan longer than the message should hold keeps its start and end, thinned evenly.
std::vector<nbmsg::trajectory_sample_t> wireSamples(
    const std::vector<planner::TrajectoryPoint>& samples) {
  std::vector<nbmsg::trajectory_sample_t> out;
  const std::size_t n = samples.size();
  const std::size_t step = n > kMaxSamples ? (n + kMaxSamples - 1) / kMaxSamples : 1;
  out.reserve(n / step + 1);
  for (std::size_t i = 0; i < n; i += step) out.push_back(wireSample(samples[i]));
  if (n > 0 && (n - 1) % step != 0) out.push_back(wireSample(samples.back()));
  return out;
}

}  // namespace

std::int8_t wirePlanStatus(planner::PlanStatus status) {
  switch (status) {
    case planner::PlanStatus::kOk:
      return nbmsg::nav_telemetry_t::PLAN_OK;
    case planner::PlanStatus::kNoPath:
      return nbmsg::nav_telemetry_t::PLAN_NO_PATH;
    case planner::PlanStatus::kStartBlocked:
      return nbmsg::nav_telemetry_t::PLAN_START_BLOCKED;
    case planner::PlanStatus::kGoalMoved:
      return nbmsg::nav_telemetry_t::PLAN_GOAL_MOVED;
    case planner::PlanStatus::kTimedOut:
      return nbmsg::nav_telemetry_t::PLAN_TIMED_OUT;
  }
  return nbmsg::nav_telemetry_t::PLAN_NO_PATH;
}

std::vector<nbmsg::nav_obstacle_t> wireObstacles(const planner::ObstacleSet& set) {
  using O = nbmsg::nav_obstacle_t;
  std::vector<O> out;
  out.reserve(set.size());
  for (const auto& c : set.circles()) {
    out.push_back(circle(O::KIND_CIRCLE, c.center_m, Vec2::Zero(), c.radius_m));
  }
  for (const auto& r : set.rectangles()) {
    O o{};
    o.kind = O::KIND_RECTANGLE;
    o.x = r.min_m.x();
    o.y = r.min_m.y();
    o.max_x = r.max_m.x();
    o.max_y = r.max_m.y();
    o.radius = r.corner_radius_m;
    out.push_back(o);
  }
  for (const auto& m : set.movingCircles()) {
    out.push_back(circle(O::KIND_MOVING, m.center_m, m.velocity_mps, m.radius_m));
  }
  for (const auto& p : set.plannedCircles()) {
    out.push_back(circle(O::KIND_PLANNED, p.centerAt(0.0), Vec2::Zero(), p.radius_m));
  }
  return out;
}

nbmsg::nav_telemetry_t telemetryMessage(const planner::RobotCycle& c, const CycleStamp& stamp) {
  nbmsg::nav_telemetry_t t{};
  t.utime = stamp.utime;
  t.vision_frame = stamp.vision_frame;
  t.team = node::wireTeam(stamp.team);
  t.robot_id = static_cast<int16_t>(c.robot_id);
  t.task_id = c.task_id;
  t.state = static_cast<int8_t>(c.state);
  t.strategy = stamp.strategy;
  t.plan_status = wirePlanStatus(c.plan_status);
  t.goal_x = c.goal_m.x();
  t.goal_y = c.goal_m.y();
  t.distance_to_goal = c.distance_to_goal_m;
  t.estimated_time_to_goal = c.estimated_time_to_goal_s;
  t.elapsed_time = c.elapsed_time_s;
  t.vision_x = c.vision.position_m.x();
  t.vision_y = c.vision.position_m.y();
  t.vision_vx = c.vision.velocity_mps.x();
  t.vision_vy = c.vision.velocity_mps.y();
  t.filtered_x = c.filtered.position_m.x();
  t.filtered_y = c.filtered.position_m.y();
  t.filtered_vx = c.filtered.velocity_mps.x();
  t.filtered_vy = c.filtered.velocity_mps.y();
  t.predicted_x = c.predicted.position_m.x();
  t.predicted_y = c.predicted.position_m.y();
  t.predicted_vx = c.predicted.velocity_mps.x();
  t.predicted_vy = c.predicted.velocity_mps.y();
  t.reference_x = c.reference_position_m.x();
  t.reference_y = c.reference_position_m.y();
  t.reference_vx = c.reference_velocity_mps.x();
  t.reference_vy = c.reference_velocity_mps.y();
  t.expected_x = c.expected_position_m.x();
  t.expected_y = c.expected_position_m.y();
  t.position_error = c.position_error_m;
  t.accumulated_position_error = c.accumulated_position_error_m;
  t.time_error = c.time_error_s;
  t.old_goal_distance = c.old_goal_distance_m;
  t.new_goal_distance = c.new_goal_distance_m;
  t.command_vx = c.command_velocity_mps.x();
  t.command_vy = c.command_velocity_mps.y();
  t.command_omega = c.command_omega_radps;
  t.planning_time_us = c.planning_time_us;
  t.samples = wireSamples(c.samples);
  t.num_samples = static_cast<int16_t>(t.samples.size());
  t.obstacles = wireObstacles(c.obstacles);
  t.num_obstacles = static_cast<int16_t>(t.obstacles.size());
  return t;
}

nbmsg::nav_telemetry_batch_t telemetryBatch(const std::vector<planner::RobotCycle>& cycles,
                                            const CycleStamp& stamp) {
  nbmsg::nav_telemetry_batch_t batch{};
  batch.utime = stamp.utime;
  batch.vision_frame = stamp.vision_frame;
  batch.team = node::wireTeam(stamp.team);
  for (const planner::RobotCycle& c : cycles) {
    if (c.has_telemetry) batch.robots.push_back(telemetryMessage(c, stamp));
  }
  batch.num_robots = static_cast<int16_t>(batch.robots.size());
  return batch;
}

}  // namespace navbench::planner_node
