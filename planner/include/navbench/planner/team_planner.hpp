#pragma once
// One team's planning cycle: the per-robot navigation state machine (thesis: Start, Path
// Execution, Change Target, Finish, Halt), the game-state limits (HALT brakes, STOP caps the
// speed and keeps off the ball), obstacle building and one strategy instance per robot.
// No LCM: navbench-planner converts its messages to and from these values.

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/common/param_tree.hpp"
#include "navbench/planner/clock.hpp"
#include "navbench/planner/obstacle_builder.hpp"
#include "navbench/planner/strategy.hpp"
#include "navbench/planner/world_model.hpp"

namespace navbench::planner {

enum class NavState : std::int8_t {
  kIdle = 0,
  kStart = 1,
  kPathExecution = 2,
  kChangeTarget = 3,
  kFinish = 4,
  kHalt = 5,
};
const char* navStateName(NavState state);

enum class GamePhase : std::int8_t { kHalt, kStop, kRunning };

/// A navigation task as the coach gives it.
struct NavTask {
  std::int64_t task_id = -1;
  int robot_id = 0;
  Vec2 target_m = Vec2::Zero();
  double target_heading_rad = 0.0;
  Vec2 target_velocity_mps = Vec2::Zero();
  bool avoid_defense_areas = true;
  double max_speed_mps = 0.0;  ///< <= 0: the robot's own limit
};

/// Why a task was not accepted; `kind` is a stable key for the bad-input counters.
struct TaskRejection {
  std::string kind;     ///< "unknown_robot", "not_finite", "outside_field" or "no_such_task"
  std::string message;  ///< one line: which task, which robot, what is wrong
};

struct TeamPlannerParams {
  std::string strategy = "tbbes";
  params::Node strategy_params;  ///< the strategy's own parameters; null: its defaults
  std::uint64_t seed = 1;
  FieldGeometry field;
  MotionLimits limits;
  AngularLimits angular;
  /// Finish needs the position within this distance of the target, m...
  double finish_tolerance_m = 0.03;
  /// ...and the (filtered) speed below this, m/s.
  double finish_speed_mps = 0.2;
  /// Game STOP: speed cap (SSL rules: 1.5 m/s) and the distance to keep from the ball, m.
  double stop_speed_mps = 1.5;
  double stop_ball_distance_m = 0.5;
  /// How much command history the Smith predictor gets, s (> its delay window).
  double command_history_s = 0.3;
  /// Robots per team the node accepts tasks for (ids 0 .. max_robots - 1).
  int max_robots = 11;
  ObstacleOptions obstacles;  ///< avoid_defense_areas and the ball are set per task/phase
};

/// One robot's outcome of one cycle: the command and everything NAV_TELEMETRY carries.
struct RobotCycle {
  int robot_id = 0;
  std::int64_t task_id = -1;
  NavState state = NavState::kIdle;
  bool has_telemetry = false;  ///< false for robots without a task (command only)
  Vec2 goal_m = Vec2::Zero();
  double distance_to_goal_m = 0.0;
  double estimated_time_to_goal_s = 0.0;
  double elapsed_time_s = 0.0;
  RobotState vision;
  RobotState filtered;
  State2D predicted;
  Vec2 reference_position_m = Vec2::Zero();
  Vec2 reference_velocity_mps = Vec2::Zero();
  Vec2 expected_position_m = Vec2::Zero();
  double position_error_m = 0.0;
  double accumulated_position_error_m = 0.0;
  double time_error_s = 0.0;
  double old_goal_distance_m = 0.0;
  double new_goal_distance_m = 0.0;
  Vec2 command_velocity_mps = Vec2::Zero();
  double command_omega_radps = 0.0;
  /// The strategy's outcome of this cycle (kOk for HALT cycles, which do not plan).
  PlanStatus plan_status = PlanStatus::kOk;
  /// Wall-clock time of obstacle building + planning, us (0 without a clock).
  std::int64_t planning_time_us = 0;
  std::vector<TrajectoryPoint> samples;
  /// The obstacles this cycle's strategy planned with (inflated by the robot's radius;
  /// t = 0 is now); empty for HALT cycles, which do not plan.
  ObstacleSet obstacles;
};

class TeamPlanner {
 public:
  /// Throws std::invalid_argument for an unknown strategy or bad strategy parameters.
  /// `clock` measures the planning time and caps the strategies that need a cap (empty:
  /// planning_time_us stays 0 and nothing is capped).
  TeamPlanner(Team team, TeamPlannerParams params, MonotonicClock clock = {});

  /// Accepts a GO: a new task, or a Change Target when the task id is the robot's current
  /// one. Returns the reason when the task is rejected (unknown robot id, non-finite field,
  /// target outside the field); the robot then holds where it is.
  std::optional<TaskRejection> submit(const NavTask& task);
  /// Ends a task (CANCEL). Returns the reason when no robot runs that task.
  std::optional<TaskRejection> cancel(std::int64_t task_id);

  void setGamePhase(GamePhase phase);
  GamePhase gamePhase() const { return phase_; }

  /// Plans every robot of the team seen in `world`: robots with a task get a strategy plan
  /// and telemetry, the others a zero command. `now_s` is the sim time of the vision frame.
  std::vector<RobotCycle> cycle(double now_s, const WorldModel& world);

  Team team() const { return team_; }
  const TeamPlannerParams& params() const { return params_; }

 private:
  struct Robot {
    std::optional<NavTask> task;
    NavState state = NavState::kIdle;
    bool target_changed = false;
    Vec2 old_goal_m = Vec2::Zero();
    double task_start_s = 0.0;
    std::unique_ptr<NavigationStrategy> strategy;
    std::deque<SentCommand> commands;
    std::vector<TrajectoryPoint> last_plan;  ///< t = 0 at last_plan_time_s
    double last_plan_time_s = 0.0;
    std::vector<TrajectoryPoint> segment_plan;  ///< first plan after Start / Change Target
    double segment_start_s = 0.0;
    double segment_estimate_s = 0.0;
    double accumulated_error_m = 0.0;
  };

  Robot& robot(int id);
  RobotCycle planRobot(int id, Robot& r, double now_s, const WorldModel& world,
                       const TrackedRobot& tracked,
                       const std::map<RobotKey, std::vector<TrajectoryPoint>>& plans);
  void halt(Robot& r, double now_s, const TrackedRobot& tracked, RobotCycle& c);
  PlanningInput planningInput(int id, const Robot& r, double now_s, const TrackedRobot& tracked,
                              ObstacleOptions& options, const WorldModel& world) const;
  PlanningOutput timedPlan(Robot& r, PlanningInput& input, const WorldModel& world,
                           const ObstacleOptions& options,
                           const std::map<RobotKey, std::vector<TrajectoryPoint>>& plans,
                           RobotCycle& c) const;
  void record(Robot& r, const PlanningOutput& plan, double now_s, const TrackedRobot& tracked,
              bool change_cycle, RobotCycle& c);
  void finishOrGoOn(Robot& r, const PlanningOutput& plan, double now_s, const TrackedRobot& tracked,
                    RobotCycle& c);
  void remember(Robot& r, double now_s, const Vec2& velocity_mps, double omega_radps);

  Team team_;
  TeamPlannerParams params_;
  MonotonicClock clock_;
  GamePhase phase_ = GamePhase::kRunning;
  std::map<int, Robot> robots_;
};

/// The state of `plan` (t = 0 at the plan's start) at time t_s: linear interpolation between
/// samples, the first sample before it starts and the last one after it ends.
TrajectoryPoint interpolate(const std::vector<TrajectoryPoint>& plan, double t_s);

}  // namespace navbench::planner
