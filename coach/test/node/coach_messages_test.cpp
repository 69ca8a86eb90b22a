// The coach's message conversions, field by field.

#include "coach_messages.hpp"

#include <gtest/gtest.h>

#include "nbmsg/referee_state_t.hpp"
#include "nbmsg/team_t.hpp"

namespace navbench::coachnode {
namespace {

TEST(CoachMessagesTest, ObservationsSkipUnknownTeams) {
  nbmsg::sim_truth_t truth{};
  nbmsg::robot_state_t a{};
  a.team = nbmsg::team_t::YELLOW;
  a.id = 3;
  a.x = 1.0;
  a.y = -1.0;
  a.vx = 0.5;
  nbmsg::robot_state_t stranger{};
  stranger.team = 9;
  truth.robots = {a, stranger};
  truth.num_robots = 2;
  const auto robots = observationsFrom(truth);
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_EQ(robots[0].robot, (RobotKey{Team::kYellow, 3}));
  EXPECT_EQ(robots[0].position_m, Vec2(1.0, -1.0));
  EXPECT_EQ(robots[0].velocity_mps, Vec2(0.5, 0.0));
}

TEST(CoachMessagesTest, ReportAndGameState) {
  nbmsg::nav_telemetry_t msg{};
  msg.team = nbmsg::team_t::BLUE;
  msg.robot_id = 2;
  msg.task_id = 17;
  msg.state = nbmsg::nav_telemetry_t::STATE_FINISH;
  msg.goal_x = 0.5;
  msg.goal_y = 0.25;
  const coach::PlannerReport report = reportFrom(msg);
  EXPECT_EQ(report.robot, (RobotKey{Team::kBlue, 2}));
  EXPECT_EQ(report.task_id, 17);
  EXPECT_TRUE(report.finished);
  EXPECT_EQ(report.goal_m, Vec2(0.5, 0.25));
  EXPECT_EQ(gameStateFrom(nbmsg::referee_state_t::GAME_HALT), coach::GameState::kHalt);
  EXPECT_EQ(gameStateFrom(nbmsg::referee_state_t::GAME_STOP), coach::GameState::kStop);
  EXPECT_EQ(gameStateFrom(nbmsg::referee_state_t::GAME_RUNNING), coach::GameState::kRunning);
  EXPECT_FALSE(gameStateFrom(42).has_value());
}

TEST(CoachMessagesTest, SetupAndStop) {
  coach::SetupOrder setup;
  setup.realism = "none";
  coach::RobotPlacement placement;
  placement.robot = RobotKey{Team::kYellow, 4};
  placement.pose.position_m = Vec2(2.0, -1.0);
  placement.pose.theta_rad = 3.0;
  setup.placements = {placement};
  setup.ball_m = Vec2(0.5, 0.0);
  const nbmsg::sim_control_t control = setupMessage(setup, 1000, 1);
  EXPECT_EQ(control.utime, 1000);
  EXPECT_EQ(control.seq, 1);
  EXPECT_TRUE(control.reset);
  EXPECT_EQ(control.realism, "none");
  ASSERT_EQ(control.num_placements, 1);
  EXPECT_EQ(control.placements[0].team, nbmsg::team_t::YELLOW);
  EXPECT_EQ(control.placements[0].id, 4);
  EXPECT_TRUE(control.placements[0].present);
  EXPECT_EQ(control.placements[0].x, 2.0);
  EXPECT_EQ(control.placements[0].theta, 3.0);
  EXPECT_TRUE(control.place_ball);
  EXPECT_EQ(control.ball_x, 0.5);
  EXPECT_FALSE(control.stop);
  const nbmsg::sim_control_t stop = stopMessage(2000, 2);
  EXPECT_TRUE(stop.stop);
  EXPECT_FALSE(stop.reset);
  EXPECT_EQ(stop.num_placements, 0);
  EXPECT_EQ(stop.seq, 2);
}

TEST(CoachMessagesTest, RefereeTaskAndEvent) {
  EXPECT_EQ(refereeMessage(coach::RefereeCommand::kHalt, 5).command,
            nbmsg::referee_command_t::COMMAND_HALT);
  EXPECT_EQ(refereeMessage(coach::RefereeCommand::kStop, 5).command,
            nbmsg::referee_command_t::COMMAND_STOP);
  EXPECT_EQ(refereeMessage(coach::RefereeCommand::kStart, 5).command,
            nbmsg::referee_command_t::COMMAND_START);
  coach::NavOrder order;
  order.task_id = 9;
  order.robot = RobotKey{Team::kBlue, 1};
  order.cancel = true;
  order.target.position_m = Vec2(1.0, 2.0);
  order.max_speed_mps = 3.0;
  const nbmsg::nav_task_t task = navTaskMessage(order, 77);
  EXPECT_EQ(task.utime, 77);
  EXPECT_EQ(task.task_id, 9);
  EXPECT_EQ(task.action, nbmsg::nav_task_t::ACTION_CANCEL);
  EXPECT_EQ(task.team, nbmsg::team_t::BLUE);
  EXPECT_EQ(task.target_y, 2.0);
  EXPECT_EQ(task.max_speed, 3.0);
  coach::TaskEvent event;
  event.time_s = 1.5;
  event.task_id = 9;
  event.kind = coach::TaskEventKind::kTimeout;
  event.robot = RobotKey{Team::kYellow, 2};
  event.target_index = 3;
  event.detail = "no Finish";
  const nbmsg::task_event_t msg = taskEventMessage(event, "tiny");
  EXPECT_EQ(msg.utime, 1500000);
  EXPECT_EQ(msg.event, static_cast<int8_t>(coach::TaskEventKind::kTimeout));
  EXPECT_EQ(msg.team, nbmsg::team_t::YELLOW);
  EXPECT_EQ(msg.target_index, 3);
  EXPECT_EQ(msg.scenario, "tiny");
  EXPECT_EQ(msg.detail, "no Finish");
}

}  // namespace
}  // namespace navbench::coachnode
