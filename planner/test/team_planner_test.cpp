// TeamPlanner: the per-robot navigation state machine, game-state limits and bad tasks,
// driven with a kinematic robot (the commanded velocity is applied exactly) and a world model
// fed with its exact positions.

#include "navbench/planner/team_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace navbench::planner {
namespace {

constexpr double kDt = 1.0 / 60.0;

struct Bench {
  explicit Bench(std::string strategy = "tbb", MonotonicClock clock = {}) {
    TeamPlannerParams params;
    params.strategy = std::move(strategy);
    planner = std::make_unique<TeamPlanner>(Team::kBlue, params, std::move(clock));
  }

  // One cycle: vision of every robot at its exact position, then the plan, then the
  // commands applied for one frame.
  std::vector<RobotCycle> step() {
    std::vector<RobotObservation> seen;
    for (const auto& [id, p] : positions) seen.push_back({RobotKey{Team::kBlue, id}, p, 0.0, 1.0});
    world.update(t_s, seen, {});
    auto cycles = planner->cycle(t_s, world);
    for (const auto& c : cycles) positions[c.robot_id] += kDt * c.command_velocity_mps;
    t_s += kDt;
    return cycles;
  }

  const RobotCycle& of(const std::vector<RobotCycle>& cycles, int id) {
    for (const auto& c : cycles) {
      if (c.robot_id == id) return c;
    }
    throw std::runtime_error("robot not in cycle");
  }

  NavTask task(std::int64_t id, int robot, Vec2 target) {
    NavTask t;
    t.task_id = id;
    t.robot_id = robot;
    t.target_m = target;
    return t;
  }

  std::unique_ptr<TeamPlanner> planner;
  WorldModel world;
  std::map<int, Vec2> positions{{0, Vec2(-2.0, 0.0)}, {1, Vec2(2.0, 2.0)}};
  double t_s = 0.0;
};

TEST(TeamPlanner, StartThenPathExecutionThenOneFinish) {
  Bench b;
  ASSERT_FALSE(b.planner->submit(b.task(7, 0, Vec2(0.0, 1.0))));
  std::vector<NavState> states;
  for (int i = 0; i < 600 && (states.empty() || states.back() != NavState::kFinish); ++i) {
    states.push_back(b.of(b.step(), 0).state);
  }
  ASSERT_GE(states.size(), 3u);
  EXPECT_EQ(states.front(), NavState::kStart);
  EXPECT_EQ(states[1], NavState::kPathExecution);
  EXPECT_EQ(states.back(), NavState::kFinish);
  EXPECT_LT((b.positions[0] - Vec2(0.0, 1.0)).norm(), 0.03);
  // after Finish the robot is idle: a zero command and no telemetry
  const RobotCycle after = b.of(b.step(), 0);
  EXPECT_EQ(after.state, NavState::kIdle);
  EXPECT_FALSE(after.has_telemetry);
  EXPECT_EQ(after.command_velocity_mps, Vec2::Zero());
}

TEST(TeamPlanner, RobotsWithoutATaskGetAZeroCommandAndNoTelemetry) {
  Bench b;
  const auto cycles = b.step();
  ASSERT_EQ(cycles.size(), 2u);
  for (const auto& c : cycles) {
    EXPECT_FALSE(c.has_telemetry);
    EXPECT_EQ(c.command_velocity_mps, Vec2::Zero());
  }
}

TEST(TeamPlanner, SameTaskIdWithANewTargetIsOneChangeTargetCycle) {
  Bench b;
  ASSERT_FALSE(b.planner->submit(b.task(7, 0, Vec2(0.0, 1.0))));
  for (int i = 0; i < 20; ++i) b.step();
  ASSERT_FALSE(b.planner->submit(b.task(7, 0, Vec2(-1.0, -2.0))));
  const RobotCycle change = b.of(b.step(), 0);
  EXPECT_EQ(change.state, NavState::kChangeTarget);
  EXPECT_EQ(change.goal_m, Vec2(-1.0, -2.0));
  // the distances are measured from the robot's filtered position at the change
  const Vec2 p = change.filtered.position_m;
  EXPECT_NEAR(change.old_goal_distance_m, (Vec2(0.0, 1.0) - p).norm(), 1e-9);
  EXPECT_NEAR(change.new_goal_distance_m, (Vec2(-1.0, -2.0) - p).norm(), 1e-9);
  EXPECT_EQ(b.of(b.step(), 0).state, NavState::kPathExecution);
}

TEST(TeamPlanner, HaltBrakesEveryTaskAndResumesWithStart) {
  Bench b;
  ASSERT_FALSE(b.planner->submit(b.task(7, 0, Vec2(2.0, -2.0))));
  for (int i = 0; i < 30; ++i) b.step();
  b.planner->setGamePhase(GamePhase::kHalt);
  const RobotCycle halted = b.of(b.step(), 0);
  EXPECT_EQ(halted.state, NavState::kHalt);
  EXPECT_EQ(halted.command_velocity_mps, Vec2::Zero());
  EXPECT_EQ(halted.task_id, 7);
  b.planner->setGamePhase(GamePhase::kRunning);
  EXPECT_EQ(b.of(b.step(), 0).state, NavState::kStart);
}

TEST(TeamPlanner, StopCapsTheCommandAt1p5) {
  Bench b;
  b.planner->setGamePhase(GamePhase::kStop);
  ASSERT_FALSE(b.planner->submit(b.task(7, 0, Vec2(3.0, -2.0))));
  double fastest = 0.0;
  for (int i = 0; i < 200; ++i)
    fastest = std::max(fastest, b.of(b.step(), 0).command_velocity_mps.norm());
  EXPECT_GT(fastest, 1.0);
  EXPECT_LE(fastest, 1.5 + 1e-9);
}

TEST(TeamPlanner, TaskMaxSpeedCapsTheLimits) {
  Bench b;
  NavTask task = b.task(7, 0, Vec2(3.0, -2.0));
  task.max_speed_mps = 0.8;
  ASSERT_FALSE(b.planner->submit(task));
  double fastest = 0.0;
  for (int i = 0; i < 200; ++i)
    fastest = std::max(fastest, b.of(b.step(), 0).command_velocity_mps.norm());
  EXPECT_GT(fastest, 0.5);
  EXPECT_LE(fastest, 0.8 + 0.02);
}

TEST(TeamPlanner, BadTasksAreRejectedWithAReasonAndTheRobotHolds) {
  Bench b;
  const auto unknown = b.planner->submit(b.task(1, 42, Vec2::Zero()));
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->kind, "unknown_robot");
  EXPECT_NE(unknown->message.find("unknown robot id"), std::string::npos) << unknown->message;
  ASSERT_FALSE(b.planner->submit(b.task(2, 0, Vec2(1.0, 1.0))));
  for (int i = 0; i < 10; ++i) b.step();
  const auto outside = b.planner->submit(b.task(3, 0, Vec2(20.0, 0.0)));
  ASSERT_TRUE(outside);
  EXPECT_EQ(outside->kind, "outside_field");
  EXPECT_NE(outside->message.find("outside the field"), std::string::npos) << outside->message;
  // the rejected task replaced the running one: the robot holds
  const RobotCycle held = b.of(b.step(), 0);
  EXPECT_EQ(held.state, NavState::kIdle);
  EXPECT_EQ(held.command_velocity_mps, Vec2::Zero());
  const auto nan = b.planner->submit(b.task(4, 0, Vec2(std::nan(""), 0.0)));
  ASSERT_TRUE(nan);
  EXPECT_EQ(nan->kind, "not_finite");
  EXPECT_NE(nan->message.find("NaN"), std::string::npos) << nan->message;
  EXPECT_TRUE(b.planner->cancel(99));
}

TEST(TeamPlanner, UnknownStrategyFailsAtConstruction) {
  TeamPlannerParams params;
  params.strategy = "warp-drive";
  EXPECT_THROW(TeamPlanner(Team::kBlue, params), std::invalid_argument);
}

TEST(TeamPlanner, TelemetryReferenceIsLastCyclesPlanAtThisInstant) {
  Bench b;
  ASSERT_FALSE(b.planner->submit(b.task(7, 0, Vec2(1.0, 0.0))));
  const RobotCycle first = b.of(b.step(), 0);
  const RobotCycle second = b.of(b.step(), 0);
  const TrajectoryPoint expected = interpolate(first.samples, kDt);
  EXPECT_NEAR((second.reference_position_m - expected.position_m).norm(), 0.0, 1e-12);
  EXPECT_NEAR(second.position_error_m,
              (second.filtered.position_m - second.reference_position_m).norm(), 1e-12);
  EXPECT_NEAR(second.accumulated_position_error_m, first.position_error_m + second.position_error_m,
              1e-12);
}

TEST(TeamPlanner, InterpolateIsLinearAndClamped) {
  std::vector<TrajectoryPoint> plan(2);
  plan[0].t_s = 0.0;
  plan[0].position_m = Vec2(0.0, 0.0);
  plan[1].t_s = 1.0;
  plan[1].position_m = Vec2(2.0, -4.0);
  EXPECT_EQ(interpolate(plan, 0.25).position_m, Vec2(0.5, -1.0));
  EXPECT_EQ(interpolate(plan, -1.0).position_m, Vec2(0.0, 0.0));
  EXPECT_EQ(interpolate(plan, 3.0).position_m, Vec2(2.0, -4.0));
  EXPECT_EQ(interpolate({}, 1.0).position_m, Vec2::Zero());
}

TEST(TeamPlanner, PlanningTimeComesFromTheInjectedClock) {
  // A fake clock that advances 250 us per reading: obstacles + plan take one step of it.
  double now_s = 0.0;
  Bench b("tbb", [&now_s] { return now_s += 250e-6; });
  ASSERT_FALSE(b.planner->submit(b.task(1, 0, Vec2(0.0, 1.0))));
  EXPECT_EQ(b.of(b.step(), 0).planning_time_us, 250);
  // Without a clock there is no measurement.
  Bench none;
  ASSERT_FALSE(none.planner->submit(none.task(1, 0, Vec2(0.0, 1.0))));
  EXPECT_EQ(none.of(none.step(), 0).planning_time_us, 0);
}

TEST(TeamPlanner, TheStrategysPlanStatusReachesTheCycle) {
  Bench b("vg");
  ASSERT_FALSE(b.planner->submit(b.task(1, 0, Vec2(0.0, 1.0))));
  EXPECT_EQ(b.of(b.step(), 0).plan_status, PlanStatus::kOk);
  // Robot 1 parks on robot 0's target: the goal is inside it (inflated), so it moves.
  b.positions[1] = Vec2(0.0, 1.05);
  EXPECT_EQ(b.of(b.step(), 0).plan_status, PlanStatus::kGoalMoved);
}

TEST(TeamPlanner, TheCycleCarriesTheObstaclesTheStrategyPlannedWith) {
  Bench b("vg");
  ASSERT_FALSE(b.planner->submit(b.task(1, 0, Vec2(0.0, 1.0))));
  const RobotCycle c = b.of(b.step(), 0);
  const ObstacleSet expected =
      buildObstacles(b.world, RobotKey{Team::kBlue, 0}, b.planner->params().field,
                     b.planner->params().obstacles, {}, 0.0);
  // Robot 1 has no task, so no plan: a moving circle at its place, inflated twice by the
  // robot radius (its body plus the planning robot's).
  ASSERT_EQ(c.obstacles.movingCircles().size(), 1u);
  EXPECT_LT((c.obstacles.movingCircles()[0].center_m - Vec2(2.0, 2.0)).norm(), 1e-6);
  EXPECT_DOUBLE_EQ(c.obstacles.movingCircles()[0].radius_m,
                   2.0 * b.planner->params().field.robot_radius_m);
  EXPECT_EQ(c.obstacles.rectangles().size(), expected.rectangles().size());
  EXPECT_EQ(c.obstacles.size(), expected.size());
  // Idle robots plan nothing and carry no obstacles.
  EXPECT_TRUE(b.of(b.step(), 1).obstacles.empty());
}

}  // namespace
}  // namespace navbench::planner
