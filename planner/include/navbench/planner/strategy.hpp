#pragma once
// The one interface every navigation strategy implements, and the values it plans from and
// returns. A strategy sees no LCM and no clock: the node fills PlanningInput from the bus and
// turns PlanningOutput into a command and telemetry.

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/common/types.hpp"
#include "navbench/planner/bang_bang_2d.hpp"
#include "navbench/planner/motion_limits.hpp"
#include "navbench/planner/obstacles.hpp"
#include "navbench/planner/plan_status.hpp"

namespace navbench::planner {

/// Rotational limits for the heading profile.
struct AngularLimits {
  double omega_max_radps = 10.0;   ///< yaw-rate limit, rad/s
  double alpha_max_radps2 = 20.0;  ///< yaw acceleration limit, rad/s^2
};

/// A robot's planar state with heading.
struct RobotState {
  Vec2 position_m = Vec2::Zero();
  Vec2 velocity_mps = Vec2::Zero();
  double heading_rad = 0.0;
  double yaw_rate_radps = 0.0;
};

/// One command the node actually sent to this robot (after HALT/STOP clamping), field frame.
struct SentCommand {
  double t_s = 0.0;  ///< sim time of the vision frame it answered, s
  Vec2 velocity_mps = Vec2::Zero();
  double omega_radps = 0.0;
};

/// Everything one planning cycle of one robot needs.
struct PlanningInput {
  double now_s = 0.0;              ///< sim time of the vision frame being answered, s
  double cycle_dt_s = 1.0 / 60.0;  ///< planner period, s
  RobotKey robot;
  /// Latest vision detection as received: position and heading are raw, velocity is a
  /// finite difference of the last two detections. The thesis's TBB plans from this.
  RobotState vision;
  /// The tracking filter's estimate at now_s.
  RobotState filtered;
  /// Commands sent to this robot, oldest first, covering at least the actuation-delay window
  /// (the Smith predictor replays them on `filtered`).
  std::deque<SentCommand> recent_commands;

  Vec2 target_position_m = Vec2::Zero();
  Vec2 target_velocity_mps = Vec2::Zero();
  double target_heading_rad = 0.0;

  MotionLimits limits;  ///< already capped by the task's max speed and the game state
  AngularLimits angular;
  /// Obstacles for this robot, inflated by its radius (static and dynamic; t = 0 is now_s).
  ObstacleSet obstacles;
  FieldGeometry field;
};

/// What one planning cycle decided.
struct PlanningOutput {
  /// What the planning came to (planStatusOf: a failure, else a blocked start, else a moved
  /// goal, else ok). With kNoPath or kTimedOut the rest is the strategy's best effort.
  PlanStatus status = PlanStatus::kOk;
  /// Command to send now, field frame.
  Vec2 command_velocity_mps = Vec2::Zero();
  double command_omega_radps = 0.0;
  /// The state planning started from (vision, filtered or predicted, per strategy).
  State2D planned_from;
  /// The planned trajectory from planned_from to the (possibly moved) goal, t = 0 at now_s.
  std::vector<TrajectoryPoint> samples;
  /// The plan's reference at now_s (what the robot should be doing right now).
  Vec2 reference_position_m = Vec2::Zero();
  Vec2 reference_velocity_mps = Vec2::Zero();
  /// Strategy's estimate of the remaining time to the goal, s.
  double estimated_time_to_goal_s = 0.0;
  /// The goal was unreachable (inside an obstacle) and the plan ends at the nearest free
  /// point instead.
  bool goal_moved = false;
  /// The start was inside an obstacle and the plan escapes first.
  bool start_escaped = false;
};

/// A navigation strategy: plans one robot for one cycle. One instance per robot, so a
/// strategy may keep state between cycles (last best candidate, a reused path).
class NavigationStrategy {
 public:
  virtual ~NavigationStrategy() = default;
  /// Plans one cycle. Throws std::invalid_argument on a non-finite input (misuse; the node
  /// validates first).
  virtual PlanningOutput plan(const PlanningInput& input) = 0;
  /// Forgets everything carried between cycles (new task, HALT).
  virtual void reset() = 0;
  /// The registry name, e.g. "tbbes".
  virtual std::string name() const = 0;
};

/// Throws std::invalid_argument naming the first non-finite field of `input` or invalid limit
/// (the NavigationStrategy::plan contract); `strategy` prefixes the message.
void validatePlanningInput(const PlanningInput& input, const std::string& strategy);

}  // namespace navbench::planner
