// SimulatorCommand teleports -> placements, the unsupported parts answered with errors,
// hostile teleports rejected and counted; and SIM_CONTROL -> SimulatorCommand (client).

#include "navbench/ssl/sim_control.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace {

using namespace navbench;
using namespace navbench::ssl;
namespace sp = sslproto;

Scene scene() {
  Scene s(1.0);
  VisionFrame frame;
  frame.robots.push_back({Team::kYellow, 4, Vec2(-1.0, 2.0), 0.75, 1.0});
  frame.balls.push_back({Vec2(0.5, -0.5), 0.0, 1.0});
  s.update(frame);
  return s;
}

sp::TeleportRobot* teleport(sp::SimulatorCommand& command, sp::Team team, std::uint32_t id) {
  sp::TeleportRobot* t = command.mutable_control()->add_teleport_robot();
  t->mutable_id()->set_id(id);
  t->mutable_id()->set_team(team);
  return t;
}

SimCommandResult run(const sp::SimulatorCommand& command) {
  const SimulatorCommandTranslator translator(ServeConfig{}, FieldGeometry::divisionB());
  return translator.translate(command, scene());
}

std::vector<std::string> codes(const SimCommandResult& r) {
  std::vector<std::string> out;
  for (const auto& e : r.response.errors()) out.push_back(e.code());
  return out;
}

TEST(SimulatorCommand, TeleportsBecomePlacements) {
  sp::SimulatorCommand command;
  sp::TeleportRobot* t = teleport(command, sp::BLUE, 2);
  t->set_x(1.0F);
  t->set_y(-1.0F);
  t->set_orientation(0.5F);
  t->set_v_x(0.5F);
  teleport(command, sp::YELLOW, 4)->set_x(3.0F);  // y and orientation kept from vision
  teleport(command, sp::YELLOW, 5)->set_present(false);
  auto* ball = command.mutable_control()->mutable_teleport_ball();
  ball->set_x(0.25F);
  ball->set_y(0.75F);
  ball->set_vx(1.0F);
  const SimCommandResult r = run(command);
  EXPECT_TRUE(r.problems.empty()) << r.problems.at(0).detail;
  ASSERT_EQ(r.control.robots.size(), 3U);
  const RobotPlacement& a = r.control.robots[0];
  EXPECT_EQ(a.robot.team, Team::kBlue);
  EXPECT_EQ(a.robot.id, 2);
  EXPECT_TRUE(a.present);
  EXPECT_DOUBLE_EQ(a.position_m.x(), 1.0);
  EXPECT_DOUBLE_EQ(a.position_m.y(), -1.0);
  EXPECT_DOUBLE_EQ(a.theta_rad, 0.5);
  EXPECT_DOUBLE_EQ(a.velocity_mps.x(), 0.5);
  const RobotPlacement& b = r.control.robots[1];
  EXPECT_DOUBLE_EQ(b.position_m.x(), 3.0);
  EXPECT_DOUBLE_EQ(b.position_m.y(), 2.0);
  EXPECT_DOUBLE_EQ(b.theta_rad, 0.75);
  EXPECT_FALSE(r.control.robots[2].present);
  ASSERT_TRUE(r.control.ball);
  EXPECT_DOUBLE_EQ(r.control.ball->position_m.y(), 0.75);
  EXPECT_DOUBLE_EQ(r.control.ball->velocity_mps.x(), 1.0);
}

TEST(SimulatorCommand, UnsupportedPartsAreAnsweredPrecisely) {
  sp::SimulatorCommand command;
  sp::TeleportRobot* t = teleport(command, sp::BLUE, 1);
  t->set_x(0.0F);
  t->set_y(0.0F);
  t->set_v_angular(3.0F);
  t->set_by_force(true);
  auto* ball = command.mutable_control()->mutable_teleport_ball();
  ball->set_x(0.0F);
  ball->set_y(0.0F);
  ball->set_z(0.1F);
  ball->set_vx(1.0F);
  ball->set_teleport_safely(true);
  ball->set_roll(true);
  command.mutable_control()->set_simulation_speed(2.0F);
  command.mutable_config()->set_vision_port(10006);
  const SimCommandResult r = run(command);
  EXPECT_EQ(r.control.robots.size(), 1U);  // still done, as far as it can be
  EXPECT_TRUE(r.control.ball);
  EXPECT_EQ(codes(r),
            (std::vector<std::string>{"ANGULAR_VELOCITY_UNSUPPORTED", "BY_FORCE_UNSUPPORTED",
                                      "BALL_HEIGHT_UNSUPPORTED", "TELEPORT_SAFELY_UNSUPPORTED",
                                      "ROLL_UNSUPPORTED", "SIMULATION_SPEED_UNSUPPORTED",
                                      "CONFIG_UNSUPPORTED"}));
  sp::SimulatorCommand real_time;
  real_time.mutable_control()->set_simulation_speed(1.0F);
  EXPECT_TRUE(run(real_time).problems.empty());
}

TEST(SimulatorCommand, HostileTeleportsAreRejectedAndCounted) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  sp::SimulatorCommand command;
  teleport(command, sp::UNKNOWN, 1);             // unknown team
  teleport(command, sp::BLUE, 11)->set_x(0.0F);  // division B: 0..10
  auto* far = teleport(command, sp::BLUE, 1);    // outside the walls
  far->set_x(4.75F);                             // limit 4.5 + 0.3 - 0.09
  far->set_y(0.0F);
  auto* fast = teleport(command, sp::BLUE, 2);
  fast->set_x(0.0F);
  fast->set_y(0.0F);
  fast->set_v_x(1e9F);
  auto* bad = teleport(command, sp::BLUE, 3);
  bad->set_x(nan);
  bad->set_y(0.0F);
  teleport(command, sp::BLUE, 6)->set_x(1.0F);  // no y, not seen
  auto* ok = teleport(command, sp::BLUE, 7);
  ok->set_x(4.7F);
  ok->set_y(-3.2F);
  auto* ball = command.mutable_control()->mutable_teleport_ball();
  ball->set_x(0.0F);
  ball->set_y(3.31F);  // 3.0 + 0.3 - 0.0215
  const SimCommandResult r = run(command);
  ASSERT_EQ(r.control.robots.size(), 1U);
  EXPECT_EQ(r.control.robots[0].robot.id, 7);
  EXPECT_FALSE(r.control.ball);
  Rejections counts;
  counts.add(r.problems);
  EXPECT_EQ(counts.count("simulator_command:unknown_team"), 1);
  EXPECT_EQ(counts.count("simulator_command:unknown_robot"), 1);
  EXPECT_EQ(counts.count("simulator_command:outside_field"), 2);
  EXPECT_EQ(counts.count("simulator_command:too_fast"), 1);
  EXPECT_EQ(counts.count("simulator_command:not_finite"), 1);
  EXPECT_EQ(counts.count("simulator_command:no_position"), 1);
  EXPECT_EQ(counts.total(), 7);
  EXPECT_EQ(r.response.errors_size(), 7);
}

TEST(SimulatorCommand, BadBytesAreAnswered) {
  const SimulatorCommandTranslator translator(ServeConfig{}, FieldGeometry::divisionB());
  const std::string bytes = "\x0a\x05\x12\x03\x0a\x01";  // cut short inside a teleport
  const SimCommandResult r = translator.translate(bytes.data(), bytes.size(), scene());
  EXPECT_TRUE(r.empty());
  ASSERT_EQ(r.response.errors_size(), 1);
  EXPECT_EQ(r.response.errors(0).code(), "UNDECODABLE");
}

TEST(SimulatorCommand, ClientSimControlBecomesTeleports) {
  SimControl control;
  control.reset = true;
  control.robots.push_back({RobotKey{Team::kBlue, 1}, true, Vec2(1.0, 2.0), 0.5, Vec2(0.1, 0.0)});
  control.ball = BallPlacement{Vec2(-1.0, 0.0), Vec2(0.0, 2.0)};
  const sp::SimulatorCommand command = simulatorCommandFor(control, scene());
  ASSERT_TRUE(command.IsInitialized());
  const auto& c = command.control();
  ASSERT_EQ(c.teleport_robot_size(), 2);
  // The reset takes yellow 4 (on the field) off first.
  EXPECT_EQ(c.teleport_robot(0).id().team(), sp::YELLOW);
  EXPECT_EQ(c.teleport_robot(0).id().id(), 4U);
  EXPECT_FALSE(c.teleport_robot(0).present());
  const auto& t = c.teleport_robot(1);
  EXPECT_EQ(t.id().team(), sp::BLUE);
  EXPECT_TRUE(t.present());
  EXPECT_FLOAT_EQ(t.x(), 1.0F);
  EXPECT_FLOAT_EQ(t.y(), 2.0F);
  EXPECT_FLOAT_EQ(t.orientation(), 0.5F);
  EXPECT_FLOAT_EQ(t.v_x(), 0.1F);
  // The ball placement replaces the reset's ball at the centre.
  EXPECT_FLOAT_EQ(c.teleport_ball().x(), -1.0F);
  EXPECT_FLOAT_EQ(c.teleport_ball().vy(), 2.0F);
  EXPECT_FLOAT_EQ(c.teleport_ball().z(), 0.0F);
}

}  // namespace
