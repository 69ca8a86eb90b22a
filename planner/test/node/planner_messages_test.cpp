// The planner node's NAV_TELEMETRY batch: which robots it holds, the samples (thinned past
// kMaxSamples, start and end kept) and every obstacle kind as the wire has it.

// lcm-gen's decode of the batch, inlined into a test below, reads its hash through a length
// check GCC 12 cannot follow: -Wmaybe-uninitialized on generated code, which CI's -Werror
// refuses (an -isystem include does not silence a warning raised after inlining).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "planner_messages.hpp"
#pragma GCC diagnostic pop

#include <gtest/gtest.h>

#include <vector>

#include "nbmsg/team_t.hpp"

namespace navbench::planner_node {
namespace {

using O = nbmsg::nav_obstacle_t;

planner::RobotCycle cycleWithTelemetry(int robot_id) {
  planner::RobotCycle c;
  c.robot_id = robot_id;
  c.task_id = 40 + robot_id;
  c.has_telemetry = true;
  c.state = planner::NavState::kPathExecution;
  c.plan_status = planner::PlanStatus::kGoalMoved;
  c.goal_m = Vec2(1.5, -0.5);
  c.planning_time_us = 123;
  return c;
}

TEST(PlannerMessages, TheBatchHoldsTheRobotsWithATaskInCycleOrder) {
  planner::RobotCycle idle;
  idle.robot_id = 2;  // no task: a command only
  const std::vector<planner::RobotCycle> cycles = {cycleWithTelemetry(3), idle,
                                                   cycleWithTelemetry(1)};
  const CycleStamp stamp{5'000'000, 300, Team::kYellow, "tbbes"};
  const nbmsg::nav_telemetry_batch_t batch = telemetryBatch(cycles, stamp);
  EXPECT_EQ(batch.utime, 5'000'000);
  EXPECT_EQ(batch.vision_frame, 300);
  EXPECT_EQ(batch.team, nbmsg::team_t::YELLOW);
  ASSERT_EQ(batch.num_robots, 2);
  ASSERT_EQ(batch.robots.size(), 2u);
  EXPECT_EQ(batch.robots[0].robot_id, 3);
  EXPECT_EQ(batch.robots[1].robot_id, 1);
  const nbmsg::nav_telemetry_t& t = batch.robots[0];
  EXPECT_EQ(t.utime, 5'000'000);
  EXPECT_EQ(t.team, nbmsg::team_t::YELLOW);
  EXPECT_EQ(t.task_id, 43);
  EXPECT_EQ(t.strategy, "tbbes");
  EXPECT_EQ(t.state, nbmsg::nav_telemetry_t::STATE_PATH_EXECUTION);
  EXPECT_EQ(t.plan_status, nbmsg::nav_telemetry_t::PLAN_GOAL_MOVED);
  EXPECT_EQ(t.goal_x, 1.5);
  EXPECT_EQ(t.planning_time_us, 123);
  // and the whole batch survives its own encoding
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(batch.getEncodedSize()));
  ASSERT_GT(batch.encode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
  nbmsg::nav_telemetry_batch_t back;
  ASSERT_GT(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
  EXPECT_EQ(back.robots[1].task_id, 41);
}

TEST(PlannerMessages, NoRobotWithATaskGivesAnEmptyBatch) {
  const std::vector<planner::RobotCycle> idle(3);
  EXPECT_EQ(telemetryBatch(idle, CycleStamp{}).num_robots, 0);
}

TEST(PlannerMessages, ALongPlanIsThinnedKeepingItsStartAndEnd) {
  planner::RobotCycle c = cycleWithTelemetry(0);
  for (int i = 0; i < 1001; ++i) {
    planner::TrajectoryPoint p;
    p.t_s = 0.01 * i;
    p.position_m = Vec2(0.001 * i, 0.0);
    c.samples.push_back(p);
  }
  const nbmsg::nav_telemetry_t t = telemetryMessage(c, CycleStamp{});
  // step = ceil(1001 / 400) = 3: samples 0, 3, ..., 999, then the last (1000)
  ASSERT_EQ(t.num_samples, 335);
  EXPECT_DOUBLE_EQ(t.samples.front().t, 0.0);
  EXPECT_DOUBLE_EQ(t.samples[1].t, 0.03);
  EXPECT_DOUBLE_EQ(t.samples.back().t, 10.0);
  EXPECT_DOUBLE_EQ(t.samples.back().x, 1.0);
}

TEST(PlannerMessages, EveryObstacleKindReachesTheWireInflated) {
  planner::ObstacleSet set(0.1);
  set.add(planner::StaticCircle{Vec2(1.0, 2.0), 0.5});
  set.add(planner::StaticRectangle{Vec2(-1.0, -2.0), Vec2(0.5, 0.25), 0.0});
  set.add(planner::MovingCircle{Vec2(3.0, 0.0), Vec2(-1.0, 0.5), 0.09, 0.8});
  planner::TrajectoryPoint a;
  a.t_s = 0.0;
  a.position_m = Vec2(-3.0, 1.0);
  planner::TrajectoryPoint b = a;
  b.t_s = 1.0;
  b.position_m = Vec2(-2.0, 1.0);
  set.add(planner::PlannedCircle{{a, b}, 0.09});
  const std::vector<O> wire = wireObstacles(set);
  ASSERT_EQ(wire.size(), 4u);
  EXPECT_EQ(wire[0].kind, O::KIND_CIRCLE);
  EXPECT_EQ(wire[0].x, 1.0);
  EXPECT_EQ(wire[0].max_y, 2.0);
  EXPECT_DOUBLE_EQ(wire[0].radius, 0.6);
  EXPECT_EQ(wire[0].vx, 0.0);
  EXPECT_EQ(wire[1].kind, O::KIND_RECTANGLE);
  EXPECT_EQ(wire[1].x, -1.0);
  EXPECT_EQ(wire[1].y, -2.0);
  EXPECT_EQ(wire[1].max_x, 0.5);
  EXPECT_EQ(wire[1].max_y, 0.25);
  EXPECT_DOUBLE_EQ(wire[1].radius, 0.1);  // the inflation is the corner radius
  EXPECT_EQ(wire[2].kind, O::KIND_MOVING);
  EXPECT_EQ(wire[2].x, 3.0);
  EXPECT_EQ(wire[2].vx, -1.0);
  EXPECT_EQ(wire[2].vy, 0.5);
  EXPECT_DOUBLE_EQ(wire[2].radius, 0.19);
  EXPECT_EQ(wire[3].kind, O::KIND_PLANNED);
  EXPECT_EQ(wire[3].x, -3.0);  // its centre at t = 0
  EXPECT_EQ(wire[3].vx, 0.0);
  EXPECT_DOUBLE_EQ(wire[3].radius, 0.19);
}

}  // namespace
}  // namespace navbench::planner_node
