// The field-number pins and round trips of the simulation and game-controller messages
// (see proto_test.cpp for the method).

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "ssl_gc_referee_message.pb.h"
#include "ssl_simulation_control.pb.h"
#include "ssl_simulation_robot_control.pb.h"
#include "ssl_simulation_robot_feedback.pb.h"
#include "wire_bytes.hpp"

namespace {

using namespace wire;
namespace sp = sslproto;

template <class Msg>
void pin(const Msg& msg, const std::string& expected) {
  ASSERT_TRUE(msg.IsInitialized()) << msg.InitializationErrorString();
  EXPECT_EQ(hex(msg.SerializeAsString()), hex(expected)) << Msg::descriptor()->name();
  Msg decoded;
  ASSERT_TRUE(decoded.ParseFromString(expected)) << Msg::descriptor()->name();
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(msg, decoded))
      << Msg::descriptor()->name() << ": " << decoded.DebugString();
}

sp::RobotCommand command(sp::RobotMoveCommand move) {
  sp::RobotCommand c;
  c.set_id(5);
  *c.mutable_move_command() = std::move(move);
  c.set_kick_speed(4.5F);
  c.set_kick_angle(30.0F);
  c.set_dribbler_speed(1000.0F);
  return c;
}
std::string commandBytes(const std::string& move) {
  return u(1, 5) + len(2, move) + f(3, 4.5F) + f(4, 30.0F) + f(5, 1000.0F);
}

TEST(ProtoWire, RobotControl) {
  sp::RobotMoveCommand wheels, local, global;
  auto* w = wheels.mutable_wheel_velocity();
  w->set_front_right(1.0F);
  w->set_back_right(2.0F);
  w->set_back_left(3.0F);
  w->set_front_left(4.0F);
  const std::string wheel_bytes = f(1, 1.0F) + f(2, 2.0F) + f(3, 3.0F) + f(4, 4.0F);
  pin(*w, wheel_bytes);
  pin(wheels, len(1, wheel_bytes));
  auto* l = local.mutable_local_velocity();
  l->set_forward(1.5F);
  l->set_left(-0.5F);
  l->set_angular(2.0F);
  const std::string local_bytes = f(1, 1.5F) + f(2, -0.5F) + f(3, 2.0F);
  pin(*l, local_bytes);
  pin(local, len(2, local_bytes));
  auto* g = global.mutable_global_velocity();
  g->set_x(-1.0F);
  g->set_y(0.25F);
  g->set_angular(-3.0F);
  const std::string global_bytes = f(1, -1.0F) + f(2, 0.25F) + f(3, -3.0F);
  pin(*g, global_bytes);
  pin(global, len(3, global_bytes));
  pin(command(local), commandBytes(len(2, local_bytes)));
  sp::RobotControl control;
  *control.add_robot_commands() = command(wheels);
  *control.add_robot_commands() = command(global);
  pin(control,
      len(1, commandBytes(len(1, wheel_bytes))) + len(1, commandBytes(len(3, global_bytes))));
}

TEST(ProtoWire, RobotControlResponse) {
  sp::SimulatorError error;
  error.set_code("TOO_FAST");
  error.set_message("too fast");
  const std::string error_bytes = len(1, "TOO_FAST") + len(2, "too fast");
  pin(error, error_bytes);
  sp::RobotFeedback feedback;
  feedback.set_id(7);
  feedback.set_dribbler_ball_contact(true);
  const std::string feedback_bytes = u(1, 7) + u(2, 1);
  pin(feedback, feedback_bytes);
  sp::RobotControlResponse response;
  *response.add_errors() = error;
  *response.add_feedback() = feedback;
  pin(response, len(1, error_bytes) + len(2, feedback_bytes));
}

TEST(ProtoWire, SimulatorCommand) {
  sp::TeleportBall ball;
  ball.set_x(1.0F);
  ball.set_y(-2.0F);
  ball.set_z(0.5F);
  ball.set_vx(0.25F);
  ball.set_vy(-0.25F);
  ball.set_vz(4.0F);
  ball.set_teleport_safely(true);
  ball.set_roll(true);
  ball.set_by_force(true);
  const std::string ball_bytes = f(1, 1.0F) + f(2, -2.0F) + f(3, 0.5F) + f(4, 0.25F) +
                                 f(5, -0.25F) + f(6, 4.0F) + u(7, 1) + u(8, 1) + u(9, 1);
  pin(ball, ball_bytes);
  sp::TeleportRobot robot;
  robot.mutable_id()->set_id(3);
  robot.mutable_id()->set_team(sp::YELLOW);
  robot.set_x(1.5F);
  robot.set_y(2.5F);
  robot.set_orientation(3.0F);
  robot.set_v_x(0.5F);
  robot.set_v_y(-0.5F);
  robot.set_v_angular(1.0F);
  robot.set_present(true);
  robot.set_by_force(false);
  const std::string robot_bytes = len(1, u(1, 3) + u(2, 1)) + f(2, 1.5F) + f(3, 2.5F) + f(4, 3.0F) +
                                  f(5, 0.5F) + f(6, -0.5F) + f(7, 1.0F) + u(8, 1) + u(9, 0);
  pin(robot, robot_bytes);
  sp::SimulatorControl control;
  *control.mutable_teleport_ball() = ball;
  *control.add_teleport_robot() = robot;
  control.set_simulation_speed(2.0F);
  const std::string control_bytes = len(1, ball_bytes) + len(2, robot_bytes) + f(3, 2.0F);
  pin(control, control_bytes);
  sp::SimulatorConfig config;
  config.add_robot_specs();
  config.mutable_realism_config();
  config.set_vision_port(10020);
  const std::string config_bytes = len(2, "") + len(3, "") + u(4, 10020);
  pin(config, config_bytes);
  sp::SimulatorCommand command;
  *command.mutable_control() = control;
  *command.mutable_config() = config;
  pin(command, len(1, control_bytes) + len(2, config_bytes));
  sp::SimulatorResponse response;
  response.add_errors()->set_code("A");
  response.add_errors()->set_message("b");
  pin(response, len(1, len(1, "A")) + len(1, len(2, "b")));
}

sp::Referee::TeamInfo team(const std::string& name) {
  sp::Referee::TeamInfo t;
  t.set_name(name);
  t.set_score(2);
  t.set_red_cards(1);
  t.add_yellow_card_times(120000000);
  t.add_yellow_card_times(5);
  t.set_yellow_cards(3);
  t.set_timeouts(4);
  t.set_timeout_time(300000000);
  t.set_goalkeeper(1);
  t.set_foul_counter(6);
  t.set_ball_placement_failures(0);
  t.set_can_place_ball(true);
  t.set_max_allowed_bots(6);
  t.set_bot_substitution_intent(false);
  t.set_ball_placement_failures_reached(false);
  t.set_bot_substitution_allowed(true);
  t.set_bot_substitutions_left(5);
  t.set_bot_substitution_time_left(9);
  return t;
}
std::string teamBytes(const std::string& name) {
  return len(1, name) + u(2, 2) + u(3, 1) + packed(4, {120000000, 5}) + u(5, 3) + u(6, 4) +
         u(7, 300000000) + u(8, 1) + u(9, 6) + u(10, 0) + u(12, 1) + u(13, 6) + u(14, 0) +
         u(15, 0) + u(16, 1) + u(17, 5) + u(18, 9);
}

std::string vector2Bytes(float x, float y) { return f(1, x) + f(2, y); }

TEST(ProtoWire, GameEvents) {
  sp::GameEvent unique;
  unique.set_id("e1");
  unique.set_type(sp::GameEvent::BOT_CRASH_UNIQUE);
  unique.add_origin("navbench");
  unique.set_created_timestamp(1000);
  auto* u_event = unique.mutable_bot_crash_unique();
  u_event->set_by_team(sp::BLUE);
  u_event->set_violator(1);
  u_event->set_victim(2);
  u_event->mutable_location()->set_x(0.5F);
  u_event->mutable_location()->set_y(-0.5F);
  u_event->set_crash_speed(2.0F);
  u_event->set_speed_diff(1.0F);
  u_event->set_crash_angle(0.25F);
  pin(unique, len(22, u(1, 2) + u(2, 1) + u(3, 2) + len(4, vector2Bytes(0.5F, -0.5F)) + f(5, 2.0F) +
                          f(6, 1.0F) + f(7, 0.25F)) +
                  u(40, 22) + len(41, "navbench") + u(49, 1000) + len(50, "e1"));
  sp::GameEvent drawn;
  auto* d_event = drawn.mutable_bot_crash_drawn();
  d_event->set_bot_yellow(3);
  d_event->set_bot_blue(4);
  d_event->mutable_location()->set_x(1.0F);
  d_event->mutable_location()->set_y(1.0F);
  d_event->set_crash_speed(1.5F);
  d_event->set_speed_diff(0.25F);
  d_event->set_crash_angle(3.0F);
  pin(drawn, len(21, u(1, 3) + u(2, 4) + len(3, vector2Bytes(1.0F, 1.0F)) + f(4, 1.5F) +
                         f(5, 0.25F) + f(6, 3.0F)));
  sp::GameEvent stop;
  auto* s_event = stop.mutable_bot_too_fast_in_stop();
  s_event->set_by_team(sp::YELLOW);
  s_event->set_by_bot(5);
  s_event->mutable_location()->set_x(2.0F);
  s_event->mutable_location()->set_y(0.0F);
  s_event->set_speed(1.75F);
  pin(stop, len(28, u(1, 1) + u(2, 5) + len(3, vector2Bytes(2.0F, 0.0F)) + f(4, 1.75F)));
  sp::GameEvent close;
  auto* c_event = close.mutable_attacker_too_close_to_defense_area();
  c_event->set_by_team(sp::BLUE);
  c_event->set_by_bot(6);
  c_event->mutable_location()->set_x(3.0F);
  c_event->mutable_location()->set_y(0.5F);
  c_event->set_distance(0.125F);
  c_event->mutable_ball_location()->set_x(0.0F);
  c_event->mutable_ball_location()->set_y(0.0F);
  pin(close, len(19, u(1, 2) + u(2, 6) + len(3, vector2Bytes(3.0F, 0.5F)) + f(4, 0.125F) +
                         len(5, vector2Bytes(0.0F, 0.0F))));
}

TEST(ProtoWire, Referee) {
  sp::Referee r;
  r.set_packet_timestamp(1700000000000000ULL);
  r.set_stage(sp::Referee::NORMAL_SECOND_HALF);
  r.set_stage_time_left(-5000);
  r.set_command(sp::Referee::BALL_PLACEMENT_BLUE);
  r.set_command_counter(12);
  r.set_command_timestamp(1699999999000000ULL);
  *r.mutable_yellow() = team("Y");
  *r.mutable_blue() = team("B");
  r.mutable_designated_position()->set_x(-1000.0F);
  r.mutable_designated_position()->set_y(500.0F);
  r.set_blue_team_on_positive_half(true);
  r.set_next_command(sp::Referee::DIRECT_FREE_BLUE);
  r.set_current_action_time_remaining(-7);
  r.add_game_events()->set_type(sp::GameEvent::GOAL);
  r.set_source_identifier("gc");
  r.set_match_type(sp::FRIENDLY);
  r.set_status_message("hi");
  pin(r, u(1, 1700000000000000ULL) + u(2, 4) + s(3, -5000) + u(4, 17) + u(5, 12) +
             u(6, 1699999999000000ULL) + len(7, teamBytes("Y")) + len(8, teamBytes("B")) +
             len(9, f(1, -1000.0F) + f(2, 500.0F)) + u(10, 1) + u(12, 9) + i(15, -7) +
             len(16, u(40, 8)) + len(18, "gc") + u(19, 3) + len(20, "hi"));
  // The commands navbench maps explicitly, by number.
  EXPECT_EQ(sp::Referee::HALT, 0);
  EXPECT_EQ(sp::Referee::FORCE_START, 3);
  EXPECT_EQ(sp::Referee::TIMEOUT_BLUE, 13);
  EXPECT_EQ(sp::Referee::BALL_PLACEMENT_BLUE, 17);
}

}  // namespace
