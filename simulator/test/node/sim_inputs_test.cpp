// COMMANDS_* and SIM_CONTROL into library calls: what reaches the world, and each kind of
// refusal counted under the kind the lockstep tests look for.

#include "sim_inputs.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "navbench/node/lockstep.hpp"
#include "nbmsg/team_t.hpp"

namespace navbench::simnode {
namespace {

const RobotKey kBlue0{Team::kBlue, 0};

nbmsg::team_commands_t commands(std::int8_t team, std::int16_t id, double vx) {
  nbmsg::team_commands_t msg{};
  msg.team = team;
  nbmsg::robot_command_t command{};
  command.id = id;
  command.vx = vx;
  command.frame = nbmsg::robot_command_t::FRAME_FIELD;
  msg.commands.push_back(command);
  msg.num_commands = 1;
  return msg;
}

nbmsg::robot_placement_t placement(std::int8_t team, std::int16_t id, double x, double y) {
  nbmsg::robot_placement_t p{};
  p.team = team;
  p.id = id;
  p.present = true;
  p.x = x;
  p.y = y;
  return p;
}

struct Fixture {
  sim::World world{[] {
    sim::WorldConfig config;
    config.actuation_delay_s = 0.0;
    return config;
  }()};
  sim::VisionModel vision{sim::realismPreset("none"), 1};
  node::BadInputReport report{"test"};
  RealismFor presets = [](const std::string& name) { return sim::realismPreset(name); };
};

TEST(SubmitCommandsTest, AnAcceptedCommandMovesTheRobot) {
  Fixture f;
  ASSERT_EQ(f.world.placeRobot(kBlue0, Vec2(-2.0, 0.0), 0.0), sim::PlaceStatus::kPlaced);
  submitCommands(f.world, commands(nbmsg::team_t::BLUE, 0, 1.0), node::kChannelCommandsBlue,
                 f.report);
  f.world.stepFrame();
  EXPECT_GT(f.world.state().robots.at(0).velocity_mps.x(), 0.0);
  EXPECT_EQ(f.report.total(), 0);
}

TEST(SubmitCommandsTest, EachRefusalIsCountedByKind) {
  Fixture f;
  ASSERT_EQ(f.world.placeRobot(kBlue0, Vec2(-2.0, 0.0), 0.0), sim::PlaceStatus::kPlaced);
  const std::string blue = node::kChannelCommandsBlue;
  submitCommands(f.world, commands(nbmsg::team_t::BLUE, 0, std::nan("")), blue, f.report);
  submitCommands(f.world, commands(nbmsg::team_t::BLUE, 42, 1.0), blue, f.report);
  submitCommands(f.world, commands(nbmsg::team_t::BLUE, 10, 1.0), blue, f.report);
  submitCommands(f.world, commands(nbmsg::team_t::BLUE, 0, 1.0), node::kChannelCommandsYellow,
                 f.report);
  auto bad_frame = commands(nbmsg::team_t::BLUE, 0, 1.0);
  bad_frame.commands[0].frame = 7;
  submitCommands(f.world, bad_frame, blue, f.report);
  const auto& counts = f.report.counts();
  EXPECT_EQ(counts.at("not_finite"), 1);
  EXPECT_EQ(counts.at("unknown_robot"), 1);
  EXPECT_EQ(counts.at("robot_not_on_field"), 1);
  EXPECT_EQ(counts.at("team_mismatch"), 1);
  EXPECT_EQ(counts.at("bad_frame"), 1);
  EXPECT_EQ(f.report.total(), 5);
}

TEST(ApplyControlTest, ResetPlacementsAndBallInThatOrder) {
  Fixture f;
  ASSERT_EQ(f.world.placeRobot(RobotKey{Team::kYellow, 3}, Vec2(1.0, 1.0), 0.0),
            sim::PlaceStatus::kPlaced);
  nbmsg::sim_control_t msg{};
  msg.reset = true;  // removes yellow 3 before the placements
  msg.placements = {placement(nbmsg::team_t::BLUE, 0, -1.0, 0.5),
                    placement(nbmsg::team_t::YELLOW, 1, 2.0, -1.0)};
  msg.num_placements = 2;
  msg.place_ball = true;
  msg.ball_x = 0.5;
  msg.ball_y = 0.25;
  EXPECT_FALSE(applyControl(f.world, f.vision, msg, f.presets, f.report));
  const sim::WorldState state = f.world.state();
  ASSERT_EQ(state.robots.size(), 2u);
  EXPECT_EQ(state.robots[0].robot, kBlue0);
  EXPECT_EQ(state.robots[0].position_m, Vec2(-1.0, 0.5));
  EXPECT_EQ(state.robots[1].robot, (RobotKey{Team::kYellow, 1}));
  EXPECT_EQ(state.ball.position_m.x(), 0.5);
  EXPECT_EQ(state.ball.position_m.y(), 0.25);
  EXPECT_EQ(f.report.total(), 0);
}

TEST(ApplyControlTest, RemovalRealismAndStop) {
  Fixture f;
  ASSERT_EQ(f.world.placeRobot(kBlue0, Vec2(-1.0, 0.0), 0.0), sim::PlaceStatus::kPlaced);
  nbmsg::sim_control_t msg{};
  auto gone = placement(nbmsg::team_t::BLUE, 0, 0.0, 0.0);
  gone.present = false;
  msg.placements = {gone};
  msg.num_placements = 1;
  msg.realism = "realistic";
  msg.stop = true;
  EXPECT_TRUE(applyControl(f.world, f.vision, msg, f.presets, f.report));
  EXPECT_TRUE(f.world.state().robots.empty());
  EXPECT_EQ(f.vision.realism().name, "realistic");
}

TEST(ApplyControlTest, TheRealismComesFromTheGivenFunction) {
  Fixture f;
  nbmsg::sim_control_t msg{};
  msg.realism = "realistic";
  const RealismFor with_overrides = [](const std::string& name) {
    sim::RealismConfig realism = sim::realismPreset(name);
    realism.latency_s = 0.05;  // what the run's --set vision.latency_s would do
    return realism;
  };
  applyControl(f.world, f.vision, msg, with_overrides, f.report);
  EXPECT_EQ(f.vision.realism().latency_s, 0.05);
  EXPECT_EQ(f.vision.realism().robot_position_sigma_m, 0.0013);
}

TEST(ApplyControlTest, EachRefusalIsCountedByKind) {
  Fixture f;
  nbmsg::sim_control_t msg{};
  msg.realism = "perfect";
  msg.placements = {placement(5, 0, 0.0, 0.0), placement(nbmsg::team_t::BLUE, 0, 9.0, 0.0),
                    placement(nbmsg::team_t::BLUE, 1, std::nan(""), 0.0),
                    placement(nbmsg::team_t::BLUE, 99, 0.0, 0.0)};
  msg.num_placements = 4;
  msg.place_ball = true;
  msg.ball_x = 20.0;
  applyControl(f.world, f.vision, msg, f.presets, f.report);
  const auto& counts = f.report.counts();
  EXPECT_EQ(counts.at("bad_realism"), 1);
  EXPECT_EQ(counts.at("unknown_team"), 1);
  EXPECT_EQ(counts.at("place:outside_boundary"), 1);
  EXPECT_EQ(counts.at("place:not_finite"), 1);
  EXPECT_EQ(counts.at("place:unknown_robot"), 1);
  EXPECT_EQ(counts.at("place_ball:outside_boundary"), 1);
  EXPECT_EQ(f.vision.realism().name, "none");  // unchanged
  EXPECT_TRUE(f.world.state().robots.empty());
}

}  // namespace
}  // namespace navbench::simnode
