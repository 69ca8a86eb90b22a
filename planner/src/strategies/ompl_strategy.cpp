// Strategy "ompl" (docs/strategies.md, section "OMPL").
//
// One cycle:
//  1. Start inside an obstacle: escape to the nearest free point first. Goal inside one: use
//     the nearest free point and report goal_moved (endsOf, nearestFree).
//  2. Reuse the stored waypoints if the target has not moved and the remaining polyline is
//     still free; no OMPL call then.
//  3. Otherwise try the straight line, and only if it is blocked ask OMPL for a path against
//     the obstacles at "now" (tryFresh). New paths keep a planning clearance; a stored one
//     stays reusable while it is valid in the hard model.
//  4. Time the waypoints with bang-bang legs through the corners and check the result against
//     the time-aware obstacles. A path that collides in time with a moving robot is planned
//     once more against the robots swept over a horizon (trySwept).
#include "navbench/planner/strategies/ompl_strategy.hpp"

#include <stdexcept>
#include <utility>

#include "navbench/planner/free_space.hpp"
#include "navbench/planner/heading.hpp"
#include "navbench/planner/obstacle_time.hpp"
#include "navbench/planner/path_follower.hpp"
#include "navbench/planner/state_predictor.hpp"
#include "navbench/planner/waypoint_timing.hpp"

namespace navbench::planner {
namespace {

// A stored waypoint closer than this to the robot counts as reached and is dropped, m.
constexpr double kWaypointReached_m = 0.05;

// Where a blocked start escapes to and a blocked goal moves: into the box (twice the margin
// in), then the exact nearest point outside the obstacle polygons, checked in our model; if
// that is not free (it may lie outside the box, the polygons being circumscribing), rings in
// our model, 1 cm apart up to 3 m, 32 directions each, the first free point.
NearestFreeSearch escapeSearch(double margin_m) {
  NearestFreeSearch search;
  search.bounds_inset_m = 2.0 * margin_m;
  search.polygons = VisibilityGraphParams{};
  search.rings.max_radius_m = 3.0;
  search.rings.ring_step_m = 0.01;
  search.rings.far_ring_step_m = 0.01;
  search.rings.min_points = 32;
  search.rings.max_points = 32;
  search.rings.pick = RingSearch::Pick::kFirst;
  return search;
}

}  // namespace

struct OmplStrategy::Ends {
  std::optional<Vec2> anchor;  ///< where the path proper starts: the start or its escape point
  std::optional<Vec2> goal;    ///< the target, or its nearest free point
  bool escaping = false;       ///< anchor differs from the start
  bool start_inside = false;   ///< the start is inside an obstacle or outside the box
  bool goal_inside = false;
  Vec2 goal_velocity_mps = Vec2::Zero();
};

struct OmplStrategy::Search {
  Search(const State2D& start_in, const Ends& ends_in, const PlanningInput& input_in,
         const OmplStrategyParams& params_in)
      : start(start_in), ends(ends_in), input(input_in), params(params_in) {}

  const State2D& start;
  const Ends& ends;
  const PlanningInput& input;
  const OmplStrategyParams& params;
  std::optional<TimedWaypoints> chosen;
  std::vector<Vec2> chosen_waypoints;
  bool fresh = true;       ///< chosen is a new path, not the stored one
  bool timed_out = false;  ///< an OMPL call of this cycle was ended by the wall-clock cap
  std::optional<TimedWaypoints> best_effort;  ///< free now, but collides in time
  std::vector<Vec2> best_effort_waypoints;

  TimedWaypoints timed(std::vector<Vec2> w) const {
    if (ends.escaping) w.insert(w.begin(), *ends.anchor);
    return timeThroughCorners(start, w, ends.goal_velocity_mps, ends.escaping, input.limits,
                              input.obstacles, {params.corner_speed_factor, params.check_dt_s});
  }
  // Takes `w` when its timing is free; otherwise keeps it as the best effort if asked.
  bool take(const std::vector<Vec2>& w, bool keep_best_effort) {
    TimedWaypoints plan = timed(w);
    if (!plan.collides) {
      chosen = std::move(plan);
      chosen_waypoints = w;
      return true;
    }
    if (keep_best_effort) {
      best_effort = std::move(plan);
      best_effort_waypoints = w;
    }
    return false;
  }
};

void OmplStrategyParams::validate() const {
  if (planning_clearance_m < validity_margin_m) {
    throw std::invalid_argument("planning_clearance_m must be >= validity_margin_m");
  }
}

OmplStrategy::OmplStrategy(const OmplStrategyParams& params, std::uint64_t seed,
                           MonotonicClock clock)
    : params_(params), seed_(seed), clock_(std::move(clock)) {
  params::check(params_, "ompl");
  configureOmplOnce(seed);
}

void OmplStrategy::reset() {
  stored_ = StoredPlan();
  stats_ = {};
  ompl_call_index_ = 0;
}

GeometricPath OmplStrategy::callOmpl(const ClearanceSpace& space, const Vec2& from_m,
                                     const Vec2& goal_m, Search& search) {
  ++stats_.ompl_calls;
  GeometricPath r =
      solveWithOmpl(space, from_m, goal_m, params_.solve, seed_, ++ompl_call_index_, clock_);
  if (r.wall_clock_capped) {
    ++stats_.wall_clock_capped;
    search.timed_out = true;
  }
  if (!r.found) ++stats_.ompl_failures;
  return r;
}

std::optional<std::vector<Vec2>> OmplStrategy::reusableWaypoints(const ClearanceSpace& hard,
                                                                 const ClearanceSpace& planning,
                                                                 const Vec2& anchor_m,
                                                                 const Vec2& goal_m,
                                                                 const Vec2& target_m) const {
  const double threshold = params_.replan_target_threshold_m;
  if (!stored_.valid || (target_m - stored_.target_m).norm() > threshold ||
      (goal_m - stored_.waypoints_m.back()).norm() > threshold) {
    return std::nullopt;
  }
  std::vector<Vec2> waypoints = stored_.waypoints_m;
  waypoints.back() = goal_m;  // follows a target drift below the threshold
  // Progress: drop corners that are reached, or that can already be cut with the planning
  // clearance. What remains only has to be valid in the hard model: a robot a little off
  // its path keeps it, which avoids replanning (and flicker) on every tracking error.
  const std::size_t aim = PathFollower{kWaypointReached_m}.aim(
      waypoints, 0, anchor_m,
      [&planning](const Vec2& a, const Vec2& b) { return planning.segmentValid(a, b); });
  waypoints.erase(waypoints.begin(), waypoints.begin() + static_cast<std::ptrdiff_t>(aim));
  Vec2 from = anchor_m;
  for (const Vec2& w : waypoints) {
    if (!hard.segmentValid(from, w)) return std::nullopt;
    from = w;
  }
  return waypoints;
}

OmplStrategy::Ends OmplStrategy::endsOf(const State2D& start, const PlanningInput& input,
                                        const ClearanceSpace& free) const {
  // A point within the validity margin but not inside (0 <= distance < margin) is moved the
  // same way as one inside, without being reported.
  const NearestFreeSearch search = escapeSearch(free.margin());
  Ends ends;
  ends.start_inside = !free.box().contains(start.position_m) ||
                      input.obstacles.distance(start.position_m, 0.0) < 0.0;
  ends.anchor = start.position_m;
  if (!free.valid(start.position_m)) {
    ends.anchor = nearestFree(free.hard(), start.position_m, search);
  }
  ends.escaping = ends.anchor && *ends.anchor != start.position_m;

  ends.goal_inside = !free.box().contains(input.target_position_m) ||
                     input.obstacles.distance(input.target_position_m, 0.0) < 0.0;
  ends.goal = input.target_position_m;
  if (!free.valid(input.target_position_m)) {
    ends.goal = nearestFree(free.hard(), input.target_position_m, search);
  }
  // A goal velocity above the limit could never be reached; keep its direction.
  ends.goal_velocity_mps = input.target_velocity_mps;
  if (ends.goal_velocity_mps.norm() > input.limits.vmax_mps) {
    ends.goal_velocity_mps *= input.limits.vmax_mps / ends.goal_velocity_mps.norm();
  }
  return ends;
}

// A fresh path: the straight line if free now, otherwise OMPL.
void OmplStrategy::tryFresh(const ClearanceSpace& free, const ClearanceSpace& planning, Search& s) {
  const Vec2& anchor = *s.ends.anchor;
  const Vec2& goal = *s.ends.goal;
  std::vector<Vec2> waypoints;
  if (planning.segmentValid(anchor, goal)) {
    ++stats_.straight_line_plans;
    waypoints = {goal};
  } else {
    GeometricPath r = callOmpl(planning, anchor, goal, s);
    // A gap narrower than twice the clearance is closed to the first call; try again with
    // the margin alone before giving up.
    if (!r.found && params_.planning_clearance_m > params_.validity_margin_m) {
      r = callOmpl(free, anchor, goal, s);
    }
    if (r.found) waypoints = std::move(r.waypoints_m);
  }
  if (!waypoints.empty()) s.take(waypoints, true);
}

// The fresh path collides in time with a moving robot: plan around where the robots will be.
void OmplStrategy::trySwept(const ClearanceSpace& free, Search& s) {
  const ObstacleSet& obstacles = s.input.obstacles;
  if (!(params_.sweep_horizon_s > 0.0) ||
      (obstacles.movingCircles().empty() && obstacles.plannedCircles().empty())) {
    return;
  }
  const Vec2& anchor = *s.ends.anchor;
  const Vec2& goal = *s.ends.goal;
  const ObstacleSet swept = sweptObstacles(obstacles, params_.sweep_horizon_s, params_.sweep_dt_s);
  const ClearanceSpace swept_free(swept, free.box(), params_.validity_margin_m,
                                  params_.planning_clearance_m, {anchor, goal});
  if (!swept_free.valid(anchor) || !swept_free.valid(goal)) return;
  ++stats_.swept_replans;
  const GeometricPath r = swept_free.segmentValid(anchor, goal)
                              ? GeometricPath{true, false, {goal}}
                              : callOmpl(swept_free, anchor, goal, s);
  if (r.found) s.take(r.waypoints_m, false);
}

OmplStrategy::Search OmplStrategy::search(const State2D& start, const Ends& ends,
                                          const PlanningInput& input, const ClearanceSpace& free) {
  Search s(start, ends, input, params_);
  const ClearanceSpace planning(input.obstacles, free.box(), params_.validity_margin_m,
                                params_.planning_clearance_m, {*ends.anchor, *ends.goal});
  // 1. The stored path, if it still holds.
  if (auto reuse =
          reusableWaypoints(free, planning, *ends.anchor, *ends.goal, input.target_position_m)) {
    if (s.take(*reuse, false)) {
      s.fresh = false;
      ++stats_.reused_cycles;
    }
  }
  // 2. A fresh path; 3. around the swept robots.
  if (!s.chosen) tryFresh(free, planning, s);
  if (!s.chosen) trySwept(free, s);
  // 4. Free now but predicted to collide: drive it anyway and replan next cycle.
  if (!s.chosen && s.best_effort) {
    ++stats_.unchecked_plans;
    s.chosen = std::move(s.best_effort);
    s.chosen_waypoints = s.best_effort_waypoints;
  }
  return s;
}

// No path at all (enclosed goal, or the budget ran out): brake to a stop where the robot is
// heading, and try again next cycle. The time estimate is then the obstacle-free bang-bang
// time, a lower bound.
void OmplStrategy::brakeToStop(const State2D& start, const Ends& ends, const PlanningInput& input,
                               PlanningOutput& out) {
  stored_ = StoredPlan();
  const double speed = start.velocity_mps.norm();
  const Vec2 stop =
      start.position_m + start.velocity_mps * (speed / (2.0 * input.limits.brake_mps2));
  TrajectoryPath brake(start);
  brake.appendTo({stop, Vec2::Zero()}, input.limits);
  out.samples = sampleTrajectory(brake, params_.sample_dt_s);
  out.command_velocity_mps = brake.velocity(params_.command_lookahead_cycles * input.cycle_dt_s);
  out.reference_position_m = start.position_m;
  out.reference_velocity_mps = start.velocity_mps;
  out.estimated_time_to_goal_s =
      BangBang2D(start, {ends.goal.value_or(input.target_position_m), ends.goal_velocity_mps},
                 input.limits)
          .duration();
}

PlanningOutput OmplStrategy::plan(const PlanningInput& input) {
  validatePlanningInput(input, "ompl");
  ++stats_.cycles;
  // Like TBBES, plan from where the robot will be when this cycle's command acts: without it
  // the plan's braking starts one loop delay late and the robot overshoots every goal
  // (measured on navbench-sim: about 1 m at 1 m/s).
  const RobotState& seen = params_.plan_from_vision ? input.vision : input.filtered;
  const RobotState from =
      params_.predict_delay_s > 0.0
          ? predictState(seen, input.recent_commands, input.now_s, params_.predict_delay_s,
                         ActuatorModel{input.limits, input.angular})
          : seen;
  const State2D start{from.position_m, from.velocity_mps};
  // The hard model decides what is inside and what can be reused; new paths are planned
  // with the preferred clearance (ClearanceSpace).
  const ClearanceSpace free(input.obstacles, planningBox(input.field), params_.validity_margin_m);
  const double lookahead_s = params_.command_lookahead_cycles * input.cycle_dt_s;

  PlanningOutput out;
  out.planned_from = start;
  out.command_omega_radps = headingCommand(from.heading_rad, from.yaw_rate_radps,
                                           input.target_heading_rad, input.angular, lookahead_s);
  const Ends ends = endsOf(start, input, free);
  out.start_escaped = ends.start_inside && ends.escaping;
  out.goal_moved = ends.goal_inside;

  std::optional<Search> found;
  if (ends.anchor && ends.goal) found.emplace(search(start, ends, input, free));
  if (!found || !found->chosen) {
    brakeToStop(start, ends, input, out);
    out.status = planStatusOf(false, found && found->timed_out, out.start_escaped, out.goal_moved);
    return out;
  }
  if (found->fresh) {
    stored_.valid = true;
    // The replan threshold is measured from the target planned to, so a slow drift still
    // triggers a replan once it adds up.
    stored_.target_m = input.target_position_m;
  }
  stored_.waypoints_m = found->chosen_waypoints;
  out.status = planStatusOf(!found->chosen->collides, false, out.start_escaped, out.goal_moved);

  const TrajectoryPath& path = found->chosen->path;
  out.samples = sampleTrajectory(path, params_.sample_dt_s);
  // The robot's controller ramps toward the command, so the plan's velocity some cycles
  // ahead (docs/strategies.md, "Commands one cycle ahead"); at t = 0 it would never speed up.
  out.command_velocity_mps = path.velocity(lookahead_s);
  // The plan at t = 0, as for every strategy: the path is re-timed from the current state
  // each cycle, so this is that state.
  const TrajectoryPoint reference = path.at(0.0);
  out.reference_position_m = reference.position_m;
  out.reference_velocity_mps = reference.velocity_mps;
  out.estimated_time_to_goal_s = path.duration();
  return out;
}

}  // namespace navbench::planner
