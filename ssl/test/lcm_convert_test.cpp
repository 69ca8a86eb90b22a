// The bus boundary: navbench's LCM messages <-> the ssl library's values.

#include "lcm_convert.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "nbmsg/team_t.hpp"

namespace {

using namespace navbench;
using namespace navbench::ssl;

TEST(LcmConvert, VisionBothWays) {
  VisionFrame frame;
  frame.frame_number = 9;
  frame.sent_utime = 2000000;
  frame.capture_utime = 1965000;
  frame.robots.push_back({Team::kYellow, 5, Vec2(1.0, -2.0), 0.5, 0.75});
  frame.balls.push_back({Vec2(0.25, 0.5), 0.01, 0.5});
  const nbmsg::vision_frame_t msg = lcm_convert::visionMessage(frame);
  EXPECT_EQ(msg.utime, 2000000);
  EXPECT_EQ(msg.capture_utime, 1965000);
  EXPECT_EQ(msg.sim_frame, 9);
  ASSERT_EQ(msg.num_robots, 1);
  EXPECT_EQ(msg.robots[0].team, nbmsg::team_t::YELLOW);
  const VisionFrame back = lcm_convert::visionFrame(msg);
  EXPECT_EQ(back.robots[0].team, Team::kYellow);
  EXPECT_EQ(back.robots[0].id, 5);
  EXPECT_DOUBLE_EQ(back.robots[0].position_m.y(), -2.0);
  EXPECT_DOUBLE_EQ(back.balls[0].z_m, 0.01);
}

TEST(LcmConvert, CommandsBothWays) {
  TeamCommands commands;
  commands.team = Team::kBlue;
  commands.commands.push_back({2, VelocityFrame::kRobot, Vec2(1.0, 0.5), 0.25, 3.0, true});
  const auto msg = lcm_convert::commandsMessage(commands, 1000, 7);
  EXPECT_EQ(msg.team, nbmsg::team_t::BLUE);
  EXPECT_EQ(msg.vision_frame, 7);
  ASSERT_EQ(msg.num_commands, 1);
  EXPECT_EQ(msg.commands[0].frame, nbmsg::robot_command_t::FRAME_ROBOT);
  EXPECT_EQ(msg.commands[0].dribble, 1);
  std::vector<Problem> problems;
  auto back = lcm_convert::teamCommands(msg, Team::kBlue, problems);
  ASSERT_TRUE(back);
  EXPECT_TRUE(problems.empty());
  EXPECT_DOUBLE_EQ(back->commands[0].kick_speed_mps, 3.0);
  EXPECT_FALSE(lcm_convert::teamCommands(msg, Team::kYellow, problems));  // wrong channel
  EXPECT_EQ(problems.back().kind, "commands:team_mismatch");
  auto bad = msg;
  bad.commands[0].vx = std::numeric_limits<double>::quiet_NaN();
  back = lcm_convert::teamCommands(bad, Team::kBlue, problems);
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->commands.empty());
  EXPECT_EQ(problems.back().kind, "commands:bad_command");
}

TEST(LcmConvert, SimControlBothWays) {
  SimControl control;
  control.robots.push_back({RobotKey{Team::kYellow, 3}, false, Vec2(1.0, 1.0), 0.0, Vec2::Zero()});
  control.ball = BallPlacement{Vec2(0.5, 0.0), Vec2(1.0, 0.0)};
  auto msg = lcm_convert::simControlMessage(control, 500, 2);
  EXPECT_EQ(msg.seq, 2);
  EXPECT_EQ(msg.num_placements, 1);
  EXPECT_EQ(msg.placements[0].present, 0);
  EXPECT_EQ(msg.place_ball, 1);
  EXPECT_EQ(msg.stop, 0);
  msg.realism = "realistic";
  msg.stop = true;
  std::vector<Problem> problems;
  const SimControl back = lcm_convert::simControl(msg, problems);
  ASSERT_EQ(back.robots.size(), 1U);
  EXPECT_FALSE(back.robots[0].present);
  ASSERT_TRUE(back.ball);
  ASSERT_EQ(problems.size(), 1U);  // stop ends --client's run; it is no problem
  EXPECT_EQ(problems[0].kind, "sim_control:realism_unsupported");
}

TEST(LcmConvert, RefereeAndFouls) {
  EXPECT_EQ(lcm_convert::refereeCommandMessage(GameCommand::kStop, 9).command,
            nbmsg::referee_command_t::COMMAND_STOP);
  nbmsg::referee_state_t state{};
  state.utime = 100;
  state.game_state = nbmsg::referee_state_t::GAME_RUNNING;
  state.fouls_yellow = 2;
  const auto snapshot = lcm_convert::refereeSnapshot(state);
  ASSERT_TRUE(snapshot);
  EXPECT_EQ(snapshot->state, GameCommand::kStart);
  EXPECT_EQ(snapshot->yellow.fouls, 2);
  state.game_state = 9;
  EXPECT_FALSE(lcm_convert::refereeSnapshot(state));
  nbmsg::game_event_t event{};
  event.type = nbmsg::game_event_t::BOT_CRASH_UNIQUE;
  event.by_team = nbmsg::team_t::BLUE;
  event.violator_team = nbmsg::team_t::BLUE;
  event.violator_id = 4;
  event.victim_team = nbmsg::team_t::YELLOW;
  event.victim_id = -1;
  const auto foul = lcm_convert::foul(event);
  ASSERT_TRUE(foul);
  EXPECT_EQ(foul->kind, Foul::Kind::kBotCrashUnique);
  EXPECT_EQ(foul->violator->id, 4);
  EXPECT_FALSE(foul->victim);
}

}  // namespace
