#include "navbench/planner/team_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "navbench/planner/strategy_registry.hpp"

namespace navbench::planner {

const char* navStateName(NavState state) {
  switch (state) {
    case NavState::kIdle:
      return "idle";
    case NavState::kStart:
      return "start";
    case NavState::kPathExecution:
      return "path_execution";
    case NavState::kChangeTarget:
      return "change_target";
    case NavState::kFinish:
      return "finish";
    case NavState::kHalt:
      return "halt";
  }
  return "unknown";
}

TrajectoryPoint interpolate(const std::vector<TrajectoryPoint>& plan, double t_s) {
  if (plan.empty()) return {};
  if (t_s <= plan.front().t_s) return plan.front();
  if (t_s >= plan.back().t_s) {
    TrajectoryPoint last = plan.back();
    last.t_s = t_s;
    return last;
  }
  const auto after = std::upper_bound(plan.begin(), plan.end(), t_s,
                                      [](double t, const TrajectoryPoint& p) { return t < p.t_s; });
  const TrajectoryPoint& b = *after;
  const TrajectoryPoint& a = *(after - 1);
  const double span_s = b.t_s - a.t_s;
  const double w = span_s > 0.0 ? (t_s - a.t_s) / span_s : 0.0;
  TrajectoryPoint out;
  out.t_s = t_s;
  out.position_m = a.position_m + w * (b.position_m - a.position_m);
  out.velocity_mps = a.velocity_mps + w * (b.velocity_mps - a.velocity_mps);
  out.acceleration_mps2 = a.acceleration_mps2;
  return out;
}

namespace {

// The plan as seen `shift_s` later: samples before the shift are dropped, times move back,
// so a teammate's last-cycle plan can stand in for this cycle's.
std::vector<TrajectoryPoint> shifted(const std::vector<TrajectoryPoint>& plan, double shift_s) {
  std::vector<TrajectoryPoint> out;
  if (plan.empty()) return out;
  out.push_back(interpolate(plan, shift_s));
  out.back().t_s = 0.0;
  for (const auto& p : plan) {
    if (p.t_s <= shift_s) continue;
    TrajectoryPoint q = p;
    q.t_s -= shift_s;
    out.push_back(q);
  }
  return out;
}

bool finite(const NavTask& task) {
  return task.target_m.allFinite() && std::isfinite(task.target_heading_rad) &&
         task.target_velocity_mps.allFinite() && std::isfinite(task.max_speed_mps);
}

}  // namespace

TeamPlanner::TeamPlanner(Team team, TeamPlannerParams params, MonotonicClock clock)
    : team_(team), params_(std::move(params)), clock_(std::move(clock)) {
  validate(params_.limits);
  if (params_.max_robots < 1) throw std::invalid_argument("max_robots must be >= 1");
  // Build one instance up front so that an unknown strategy or a bad parameter fails at
  // start-up, not at the first task.
  (void)makeStrategy(params_.strategy, params_.strategy_params, params_.seed, clock_);
}

TeamPlanner::Robot& TeamPlanner::robot(int id) {
  Robot& r = robots_[id];
  if (!r.strategy) {
    // Seeds differ per robot so that two robots never sample in lockstep with each other,
    // and stay fixed per (seed, id) for determinism.
    r.strategy = makeStrategy(params_.strategy, params_.strategy_params,
                              params_.seed * 1000003ULL + static_cast<std::uint64_t>(id), clock_);
  }
  return r;
}

std::optional<TaskRejection> TeamPlanner::submit(const NavTask& task) {
  const std::string who = "task " + std::to_string(task.task_id) + " for " + teamName(team_) +
                          " robot " + std::to_string(task.robot_id);
  if (task.robot_id < 0 || task.robot_id >= params_.max_robots) {
    return TaskRejection{"unknown_robot", who + ": unknown robot id (expected 0.." +
                                              std::to_string(params_.max_robots - 1) + ")"};
  }
  Robot& r = robot(task.robot_id);
  auto hold = [&r](std::string kind, std::string reason) {
    // A rejected task must not leave the robot driving toward its previous target.
    r.task.reset();
    r.state = NavState::kIdle;
    r.strategy->reset();
    return TaskRejection{std::move(kind), std::move(reason)};
  };
  if (!finite(task)) return hold("not_finite", who + ": a target field is NaN or infinite");
  if (!params_.field.insideField(task.target_m,
                                 params_.field.boundary_width_m - params_.field.robot_radius_m)) {
    return hold("outside_field", who + ": target (" + std::to_string(task.target_m.x()) + ", " +
                                     std::to_string(task.target_m.y()) + ") is outside the field");
  }
  const bool same_task = r.task && r.task->task_id == task.task_id;
  if (same_task) {
    if ((r.task->target_m - task.target_m).norm() > 1e-6 ||
        std::abs(wrapAngle(r.task->target_heading_rad - task.target_heading_rad)) > 1e-9) {
      r.old_goal_m = r.task->target_m;
      r.target_changed = true;
    }
    r.task = task;
    if (r.state == NavState::kIdle) r.state = NavState::kStart;
    return std::nullopt;
  }
  r.task = task;
  r.target_changed = false;
  r.state = NavState::kStart;
  r.strategy->reset();
  r.accumulated_error_m = 0.0;
  r.last_plan.clear();
  r.segment_plan.clear();
  r.task_start_s = std::numeric_limits<double>::quiet_NaN();  // set by the first cycle
  return std::nullopt;
}

std::optional<TaskRejection> TeamPlanner::cancel(std::int64_t task_id) {
  for (auto& [id, r] : robots_) {
    if (r.task && r.task->task_id == task_id) {
      r.task.reset();
      r.state = NavState::kIdle;
      r.strategy->reset();
      return std::nullopt;
    }
  }
  return TaskRejection{"no_such_task", "cancel for task " + std::to_string(task_id) + ": no " +
                                           teamName(team_) + " robot runs it"};
}

void TeamPlanner::setGamePhase(GamePhase phase) {
  if (phase == phase_) return;
  phase_ = phase;
  for (auto& [id, r] : robots_) {
    if (!r.task) continue;
    if (phase == GamePhase::kHalt) {
      r.state = NavState::kHalt;
    } else if (r.state == NavState::kHalt) {
      // Resume the same task; the plan so far is stale after the stop.
      r.state = NavState::kStart;
      r.strategy->reset();
      r.last_plan.clear();
    }
  }
}

void TeamPlanner::remember(Robot& r, double now_s, const Vec2& velocity_mps, double omega_radps) {
  r.commands.push_back(SentCommand{now_s, velocity_mps, omega_radps});
  while (!r.commands.empty() && r.commands.front().t_s < now_s - params_.command_history_s) {
    r.commands.pop_front();
  }
}

std::vector<RobotCycle> TeamPlanner::cycle(double now_s, const WorldModel& world) {
  std::vector<RobotCycle> out;
  // Teammates' plans: this cycle's for robots already planned, last cycle's (shifted to
  // now) for the rest, so every robot sees where its teammates intend to go.
  std::map<RobotKey, std::vector<TrajectoryPoint>> plans;
  for (const auto& [id, r] : robots_) {
    if (r.task && !r.last_plan.empty() && r.state != NavState::kHalt) {
      plans[RobotKey{team_, id}] = shifted(r.last_plan, now_s - r.last_plan_time_s);
    }
  }
  for (const TrackedRobot& tracked : world.robots()) {
    if (tracked.robot.team != team_) continue;
    const int id = tracked.robot.id;
    if (id < 0 || id >= params_.max_robots) continue;
    Robot& r = robot(id);
    if (!r.task || r.state == NavState::kIdle) {
      RobotCycle idle;
      idle.robot_id = id;
      remember(r, now_s, Vec2::Zero(), 0.0);
      out.push_back(idle);
      continue;
    }
    RobotCycle c = planRobot(id, r, now_s, world, tracked, plans);
    if (!r.last_plan.empty()) plans[RobotKey{team_, id}] = r.last_plan;
    out.push_back(std::move(c));
  }
  return out;
}

void TeamPlanner::halt(Robot& r, double now_s, const TrackedRobot& tracked, RobotCycle& c) {
  // HALT: brake to a stop. Zero is the command; the robot's own braking limit does the rest
  // (the simulator ramps like the real drive).
  c.state = NavState::kHalt;
  c.predicted = {tracked.filtered.position_m, tracked.filtered.velocity_mps};
  c.distance_to_goal_m = (r.task->target_m - tracked.filtered.position_m).norm();
  remember(r, now_s, Vec2::Zero(), 0.0);
  r.last_plan.clear();
}

// The strategy's input for robot `id`; `options` gets the obstacle options of this task and
// game phase.
PlanningInput TeamPlanner::planningInput(int id, const Robot& r, double now_s,
                                         const TrackedRobot& tracked, ObstacleOptions& options,
                                         const WorldModel& world) const {
  const NavTask& task = *r.task;
  PlanningInput input;
  input.now_s = now_s;
  input.robot = RobotKey{team_, id};
  input.vision = tracked.vision;
  input.filtered = tracked.filtered;
  input.recent_commands = r.commands;
  input.target_position_m = task.target_m;
  input.target_velocity_mps = task.target_velocity_mps;
  input.target_heading_rad = task.target_heading_rad;
  input.limits = params_.limits;
  if (task.max_speed_mps > 0.0) {
    input.limits.vmax_mps = std::min(input.limits.vmax_mps, task.max_speed_mps);
  }
  options = params_.obstacles;
  options.avoid_defense_areas = task.avoid_defense_areas;
  if (phase_ == GamePhase::kStop) {
    input.limits.vmax_mps = std::min(input.limits.vmax_mps, params_.stop_speed_mps);
    if (const auto ball = world.ball()) {
      options.avoid_ball_center_m = ball->position_m;
      options.avoid_ball_radius_m = params_.stop_ball_distance_m;
    }
  }
  input.angular = params_.angular;
  input.field = params_.field;
  return input;
}

// Obstacles, then the strategy's plan; the wall-clock time both take is the planning time.
PlanningOutput TeamPlanner::timedPlan(Robot& r, PlanningInput& input, const WorldModel& world,
                                      const ObstacleOptions& options,
                                      const std::map<RobotKey, std::vector<TrajectoryPoint>>& plans,
                                      RobotCycle& c) const {
  std::map<RobotKey, std::vector<TrajectoryPoint>> others = plans;
  others.erase(input.robot);
  const double started_s = clock_ ? clock_() : 0.0;
  input.obstacles = buildObstacles(world, input.robot, params_.field, options, others, input.now_s);
  PlanningOutput plan = r.strategy->plan(input);
  if (clock_) c.planning_time_us = static_cast<std::int64_t>((clock_() - started_s) * 1e6);
  c.plan_status = plan.status;
  // The telemetry reports what the strategy saw; the input is done with its obstacles.
  c.obstacles = std::move(input.obstacles);
  return plan;
}

// What NAV_TELEMETRY reports about this cycle's plan, and the command within the limit.
void TeamPlanner::record(Robot& r, const PlanningOutput& plan, double now_s,
                         const TrackedRobot& tracked, bool change_cycle, RobotCycle& c) {
  const NavTask& task = *r.task;
  // The reference "now" is what the previous cycle's plan said the robot should be doing
  // at this instant; the plan made this cycle starts at the planning state, so comparing
  // against it would measure nothing.
  if (!r.last_plan.empty()) {
    const TrajectoryPoint ref = interpolate(r.last_plan, now_s - r.last_plan_time_s);
    c.reference_position_m = ref.position_m;
    c.reference_velocity_mps = ref.velocity_mps;
  } else {
    c.reference_position_m = plan.reference_position_m;
    c.reference_velocity_mps = plan.reference_velocity_mps;
  }
  const bool new_segment = r.state == NavState::kStart || change_cycle || r.segment_plan.empty();
  if (new_segment) {
    r.segment_plan = plan.samples;
    r.segment_start_s = now_s;
    r.segment_estimate_s = plan.estimated_time_to_goal_s;
  }
  c.expected_position_m = interpolate(r.segment_plan, now_s - r.segment_start_s).position_m;
  c.position_error_m = (tracked.filtered.position_m - c.reference_position_m).norm();
  r.accumulated_error_m += c.position_error_m;
  c.accumulated_position_error_m = r.accumulated_error_m;
  c.estimated_time_to_goal_s = plan.estimated_time_to_goal_s;
  c.time_error_s =
      r.segment_estimate_s - ((now_s - r.segment_start_s) + plan.estimated_time_to_goal_s);
  c.predicted = plan.planned_from;
  c.distance_to_goal_m = (task.target_m - plan.planned_from.position_m).norm();
  if (change_cycle) {
    c.old_goal_distance_m = (r.old_goal_m - tracked.filtered.position_m).norm();
    c.new_goal_distance_m = (task.target_m - tracked.filtered.position_m).norm();
  }
  c.samples = plan.samples;
  c.command_velocity_mps = plan.command_velocity_mps;
  c.command_omega_radps = plan.command_omega_radps;
}

// Finish: at the target (filtered position and speed); judged on the filter, not the
// prediction, so that it means "the robot is seen there".
void TeamPlanner::finishOrGoOn(Robot& r, const PlanningOutput& plan, double now_s,
                               const TrackedRobot& tracked, RobotCycle& c) {
  const NavTask& task = *r.task;
  const double distance_m = (task.target_m - tracked.filtered.position_m).norm();
  const bool arrived = distance_m <= params_.finish_tolerance_m &&
                       tracked.filtered.velocity_mps.norm() <= params_.finish_speed_mps &&
                       task.target_velocity_mps.norm() == 0.0;
  c.state = r.state;
  if (arrived) {
    c.state = NavState::kFinish;
    c.command_velocity_mps = Vec2::Zero();
    r.task.reset();
    r.state = NavState::kIdle;
    r.strategy->reset();
    r.last_plan.clear();
  } else {
    r.state = NavState::kPathExecution;
    r.last_plan = plan.samples;
    r.last_plan_time_s = now_s;
  }
}

RobotCycle TeamPlanner::planRobot(int id, Robot& r, double now_s, const WorldModel& world,
                                  const TrackedRobot& tracked,
                                  const std::map<RobotKey, std::vector<TrajectoryPoint>>& plans) {
  const NavTask& task = *r.task;
  RobotCycle c;
  c.robot_id = id;
  c.task_id = task.task_id;
  c.has_telemetry = true;
  c.goal_m = task.target_m;
  c.vision = tracked.vision;
  c.filtered = tracked.filtered;
  if (std::isnan(r.task_start_s)) r.task_start_s = now_s;
  c.elapsed_time_s = now_s - r.task_start_s;
  if (r.state == NavState::kHalt) {
    halt(r, now_s, tracked, c);
    return c;
  }

  bool change_cycle = false;
  if (r.target_changed) {
    r.target_changed = false;
    change_cycle = r.state != NavState::kStart;
    if (change_cycle) r.state = NavState::kChangeTarget;
  }
  ObstacleOptions options;
  PlanningInput input = planningInput(id, r, now_s, tracked, options, world);
  const PlanningOutput plan = timedPlan(r, input, world, options, plans, c);
  record(r, plan, now_s, tracked, change_cycle, c);
  // The speed limit in force (robot, task cap, STOP) is hard. A strategy may command a
  // little more: a 2D bang-bang plan from a start just above vmax lets one axis keep its
  // speed while the other accelerates, and fed back through vision that creeps up every
  // cycle (measured: +0.2 % per cycle from 0.8 m/s). Clamping here breaks that loop for
  // every strategy.
  if (c.command_velocity_mps.norm() > input.limits.vmax_mps) {
    c.command_velocity_mps *= input.limits.vmax_mps / c.command_velocity_mps.norm();
  }
  finishOrGoOn(r, plan, now_s, tracked, c);
  remember(r, now_s, c.command_velocity_mps, c.command_omega_radps);
  return c;
}

}  // namespace navbench::planner
