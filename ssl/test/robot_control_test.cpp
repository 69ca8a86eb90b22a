// RobotControl -> navbench commands (all three move kinds, hand-computed rotations and wheel
// speeds), the answers, and every hostile-input kind rejected and counted.

#include "navbench/ssl/robot_control.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ssl_simulation_control.pb.h"

namespace {

using namespace navbench;
using namespace navbench::ssl;
namespace sp = sslproto;

constexpr double kPi = 3.14159265358979323846;

Scene sceneWithRobot() {
  Scene scene(1.0);
  VisionFrame frame;
  frame.sent_utime = frame.capture_utime = 1000000;
  // Blue 1 faces +y (theta = pi/2); the ball touches its front: 0.11 m ahead < 0.1215 m reach.
  frame.robots.push_back({Team::kBlue, 1, Vec2(0.0, 0.0), kPi / 2, 1.0});
  frame.robots.push_back({Team::kBlue, 2, Vec2(1.0, 0.0), 0.0, 1.0});
  frame.balls.push_back({Vec2(0.0, 0.11), 0.0, 1.0});
  scene.update(frame);
  return scene;
}

sp::RobotCommand* add(sp::RobotControl& control, std::uint32_t id) {
  sp::RobotCommand* c = control.add_robot_commands();
  c->set_id(id);
  return c;
}

void local(sp::RobotCommand* c, float forward, float left, float angular) {
  auto* l = c->mutable_move_command()->mutable_local_velocity();
  l->set_forward(forward);
  l->set_left(left);
  l->set_angular(angular);
}

ControlResult run(const sp::RobotControl& control, ServeConfig config = ServeConfig{}) {
  const RobotControlTranslator translator(config, FieldGeometry::divisionB());
  return translator.translate(Team::kBlue, control, sceneWithRobot());
}

TEST(RobotControl, GlobalVelocityIsAFieldFrameCommand) {
  sp::RobotControl control;
  auto* g = add(control, 1)->mutable_move_command()->mutable_global_velocity();
  g->set_x(1.5F);
  g->set_y(-0.5F);
  g->set_angular(2.0F);
  const ControlResult r = run(control);
  ASSERT_EQ(r.commands.commands.size(), 1U);
  const VelocityCommand& c = r.commands.commands[0];
  EXPECT_EQ(c.frame, VelocityFrame::kField);
  EXPECT_DOUBLE_EQ(c.velocity_mps.x(), 1.5);
  EXPECT_DOUBLE_EQ(c.velocity_mps.y(), -0.5);
  EXPECT_DOUBLE_EQ(c.omega_radps, 2.0);
  EXPECT_TRUE(r.problems.empty());
  EXPECT_EQ(r.response.errors_size(), 0);
}

TEST(RobotControl, LocalVelocityGoesInTheRobotFrameOrTurnedByTheSeenHeading) {
  sp::RobotControl control;
  local(add(control, 1), 1.0F, 0.5F, 0.25F);
  ControlResult r = run(control);
  ASSERT_EQ(r.commands.commands.size(), 1U);
  EXPECT_EQ(r.commands.commands[0].frame, VelocityFrame::kRobot);
  EXPECT_DOUBLE_EQ(r.commands.commands[0].velocity_mps.x(), 1.0);
  EXPECT_DOUBLE_EQ(r.commands.commands[0].velocity_mps.y(), 0.5);
  // Field frame: heading pi/2 turns (forward 1, left 0.5) into (-0.5, 1).
  ServeConfig field;
  field.local_velocity_frame = LocalFrame::kField;
  r = run(control, field);
  EXPECT_EQ(r.commands.commands[0].frame, VelocityFrame::kField);
  EXPECT_NEAR(r.commands.commands[0].velocity_mps.x(), -0.5, 1e-12);
  EXPECT_NEAR(r.commands.commands[0].velocity_mps.y(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.commands.commands[0].omega_radps, 0.25);
}

TEST(RobotControl, WheelVelocitiesThroughTheInverseKinematics) {
  sp::RobotControl control;
  auto* w = add(control, 2)->mutable_move_command()->mutable_wheel_velocity();
  // Forward at 1 m/s (wheels_test.cpp): fr +sin 60, br +sin 45, bl -sin 45, fl -sin 60.
  w->set_front_right(0.8660254F);
  w->set_back_right(0.70710677F);
  w->set_back_left(-0.70710677F);
  w->set_front_left(-0.8660254F);
  const ControlResult r = run(control);
  ASSERT_EQ(r.commands.commands.size(), 1U);
  EXPECT_EQ(r.commands.commands[0].frame, VelocityFrame::kRobot);
  EXPECT_NEAR(r.commands.commands[0].velocity_mps.x(), 1.0, 1e-6);
  EXPECT_NEAR(r.commands.commands[0].velocity_mps.y(), 0.0, 1e-6);
  EXPECT_NEAR(r.commands.commands[0].omega_radps, 0.0, 1e-5);
}

TEST(RobotControl, KickDribblerAndFeedback) {
  sp::RobotControl control;
  sp::RobotCommand* c = add(control, 1);  // no move command: stand still
  c->set_kick_speed(4.0F);
  c->set_kick_angle(45.0F);
  c->set_dribbler_speed(500.0F);
  add(control, 2)->set_dribbler_speed(0.0F);
  const ControlResult r = run(control);
  ASSERT_EQ(r.commands.commands.size(), 2U);
  const VelocityCommand& kick = r.commands.commands[0];
  EXPECT_DOUBLE_EQ(kick.velocity_mps.norm(), 0.0);
  EXPECT_DOUBLE_EQ(kick.kick_speed_mps, 4.0);
  EXPECT_TRUE(kick.dribble);
  EXPECT_FALSE(r.commands.commands[1].dribble);
  // The chip is answered as unsupported and kicked flat.
  ASSERT_EQ(r.response.errors_size(), 1);
  EXPECT_EQ(r.response.errors(0).code(), "CHIP_KICK_UNSUPPORTED");
  ASSERT_EQ(r.response.feedback_size(), 2);
  EXPECT_EQ(r.response.feedback(0).id(), 1U);
  EXPECT_TRUE(r.response.feedback(0).dribbler_ball_contact());
  EXPECT_FALSE(r.response.feedback(1).dribbler_ball_contact());  // 1 m away
}

TEST(RobotControl, HostileCommandsAreRejectedAloneAndCounted) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  sp::RobotControl control;
  local(add(control, 1), nan, 0.0F, 0.0F);    // not finite
  local(add(control, 2), 1e9F, 0.0F, 0.0F);   // too fast
  local(add(control, 7), 1.0F, 0.0F, 0.0F);   // not on the field
  local(add(control, 99), 1.0F, 0.0F, 0.0F);  // no SSL id
  add(control, 2)->set_kick_speed(-1.0F);     // duplicate of 2 (checked first)
  sp::RobotControl more;
  add(more, 2)->set_kick_speed(1e9F);     // bad kick
  add(more, 1)->set_dribbler_speed(nan);  // not finite
  Rejections counts;
  for (const auto& c : {control, more}) {
    const ControlResult r = run(c);
    EXPECT_TRUE(r.commands.commands.empty());
    EXPECT_EQ(r.response.errors_size(), static_cast<int>(r.problems.size()));
    EXPECT_EQ(r.response.feedback_size(), 0);
    counts.add(r.problems);
  }
  EXPECT_EQ(counts.count("robot_control:not_finite"), 2);
  EXPECT_EQ(counts.count("robot_control:too_fast"), 1);
  EXPECT_EQ(counts.count("robot_control:unknown_robot"), 2);
  EXPECT_EQ(counts.count("robot_control:duplicate_robot"), 1);
  EXPECT_EQ(counts.count("robot_control:bad_kick"), 1);
  EXPECT_EQ(counts.total(), 7);
}

TEST(RobotControl, OneBadRobotDoesNotStopTheOthers) {
  sp::RobotControl control;
  local(add(control, 1), 1.0F, 0.0F, 0.0F);
  local(add(control, 2), 0.0F, 0.0F, 1e9F);
  const ControlResult r = run(control);
  ASSERT_EQ(r.commands.commands.size(), 1U);
  EXPECT_EQ(r.commands.commands[0].id, 1);
  ASSERT_EQ(r.response.errors_size(), 1);
  EXPECT_EQ(r.response.errors(0).code(), "TOO_FAST");
  EXPECT_NE(r.response.errors(0).message().find("blue robot 2"), std::string::npos);
}

TEST(RobotControl, BadBytesAreAnsweredAndCounted) {
  const RobotControlTranslator translator(ServeConfig{}, FieldGeometry::divisionB());
  const Scene scene = sceneWithRobot();
  Rejections counts;
  const std::string garbage = "\xff\xff\xff\xff\x0f";
  sp::SimulatorCommand wrong;
  wrong.mutable_control()->set_simulation_speed(1.0F);
  sp::RobotControl valid;
  local(add(valid, 1), 1.0F, 0.0F, 0.0F);
  const std::string truncated = valid.SerializeAsString().substr(0, 6);
  for (const std::string& bytes : {garbage, wrong.SerializeAsString(), truncated}) {
    const ControlResult r = translator.translate(Team::kBlue, bytes.data(), bytes.size(), scene);
    EXPECT_TRUE(r.commands.commands.empty());
    ASSERT_EQ(r.response.errors_size(), 1);
    counts.add(r.problems);
  }
  EXPECT_EQ(counts.count("robot_control:undecodable"), 2);
  EXPECT_EQ(
      counts.count("robot_control:wrong_type") + counts.count("robot_control:missing_required"), 1);
}

TEST(RobotControl, ClientCommandsBecomeGlobalOrLocalVelocity) {
  TeamCommands commands;
  commands.team = Team::kYellow;
  commands.commands.push_back({3, VelocityFrame::kField, Vec2(1.0, -1.0), 0.5, 0.0, false});
  commands.commands.push_back({4, VelocityFrame::kRobot, Vec2(0.25, 0.0), 0.0, 3.0, true});
  const sp::RobotControl control = robotControlFor(commands, 1000.0);
  ASSERT_EQ(control.robot_commands_size(), 2);
  const auto& a = control.robot_commands(0);
  EXPECT_EQ(a.id(), 3U);
  ASSERT_TRUE(a.move_command().has_global_velocity());
  EXPECT_FLOAT_EQ(a.move_command().global_velocity().y(), -1.0F);
  EXPECT_FLOAT_EQ(a.kick_speed(), 0.0F);
  EXPECT_FLOAT_EQ(a.dribbler_speed(), 0.0F);
  const auto& b = control.robot_commands(1);
  ASSERT_TRUE(b.move_command().has_local_velocity());
  EXPECT_FLOAT_EQ(b.move_command().local_velocity().forward(), 0.25F);
  EXPECT_FLOAT_EQ(b.kick_speed(), 3.0F);
  EXPECT_FLOAT_EQ(b.dribbler_speed(), 1000.0F);
}

TEST(RobotControl, SimulatorAnswersAreCountedByCode) {
  sp::RobotControlResponse response;
  response.add_errors()->set_code("Unsupported Move!");
  response.add_errors();
  const std::string bytes = response.SerializeAsString();
  const auto problems = readRobotControlResponse(bytes.data(), bytes.size());
  ASSERT_EQ(problems.size(), 2U);
  EXPECT_EQ(problems[0].kind, "simulator:unsupported_move_");
  EXPECT_EQ(problems[1].kind, "simulator:error");
  EXPECT_EQ(readRobotControlResponse("\xff", 1).at(0).kind, "robot_control_response:undecodable");
}

}  // namespace
