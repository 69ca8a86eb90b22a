// Hostile bytes decode as values: random bytes, every truncation of a valid message and
// valid messages of the wrong type are each one Problem of a known kind, never a crash.

#include "navbench/ssl/decode.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "ssl_gc_referee_message.pb.h"
#include "ssl_simulation_control.pb.h"
#include "ssl_simulation_robot_control.pb.h"
#include "ssl_vision_wrapper.pb.h"
#include "wire_bytes.hpp"

namespace {

using navbench::ssl::decodeInto;
using navbench::ssl::Problem;
using navbench::ssl::Strictness;
namespace sp = sslproto;

std::string kindSuffix(const Problem& p) { return p.kind.substr(p.kind.find(':') + 1); }

sp::RobotControl validControl() {
  sp::RobotControl control;
  auto* c = control.add_robot_commands();
  c->set_id(1);
  auto* l = c->mutable_move_command()->mutable_local_velocity();
  l->set_forward(1.0F);
  l->set_left(0.5F);
  l->set_angular(0.25F);
  c->set_kick_speed(2.0F);
  return control;
}

TEST(Decode, ValidMessageDecodes) {
  const std::string bytes = validControl().SerializeAsString();
  sp::RobotControl out;
  EXPECT_FALSE(decodeInto(out, bytes.data(), bytes.size(), "rc", Strictness::kStrict));
  EXPECT_EQ(out.robot_commands(0).id(), 1U);
}

TEST(Decode, RandomBytesAreRejectedNotCrashed) {
  std::mt19937 rng(15);
  const std::set<std::string> kinds = {"undecodable", "missing_required", "wrong_type"};
  int rejected = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    std::string bytes(rng() % 200, '\0');
    for (char& c : bytes) c = static_cast<char>(rng());
    sp::RobotControl control;
    sp::SimulatorCommand command;
    sp::SSL_WrapperPacket packet;
    sp::Referee referee;
    for (auto problem :
         {decodeInto(control, bytes.data(), bytes.size(), "a", Strictness::kStrict),
          decodeInto(command, bytes.data(), bytes.size(), "b", Strictness::kStrict),
          decodeInto(packet, bytes.data(), bytes.size(), "c", Strictness::kLenient),
          decodeInto(referee, bytes.data(), bytes.size(), "d", Strictness::kLenient)}) {
      if (problem) {
        ++rejected;
        EXPECT_TRUE(kinds.count(kindSuffix(*problem))) << problem->kind;
      }
    }
  }
  EXPECT_GT(rejected, 15000);  // almost every random string is no valid message of these types
}

TEST(Decode, EveryTruncationIsAValueNeverACrash) {
  const std::string bytes = validControl().SerializeAsString();
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    sp::RobotControl out;
    const auto problem = decodeInto(out, bytes.data(), n, "rc", Strictness::kStrict);
    // Cut at a field boundary it may parse (as fewer fields): it must then be initialised.
    if (!problem) {
      EXPECT_TRUE(out.IsInitialized());
    }
  }
  sp::RobotControl out;
  const auto cut = decodeInto(out, bytes.data(), bytes.size() - 3, "rc", Strictness::kStrict);
  ASSERT_TRUE(cut);
  EXPECT_EQ(cut->kind, "rc:undecodable");
}

TEST(Decode, WrongMessageTypesAreCaught) {
  // A Referee on a robot control port: its field 1 is a varint where RobotControl has a
  // message, so it parses only as unknown fields.
  sp::Referee referee;
  referee.set_packet_timestamp(1);
  referee.set_stage(sp::Referee::NORMAL_FIRST_HALF);
  referee.set_command(sp::Referee::STOP);
  referee.set_command_counter(1);
  referee.set_command_timestamp(1);
  referee.mutable_yellow()->set_name("y");
  const std::string bytes = referee.SerializePartialAsString();
  sp::RobotControl control;
  const auto strict = decodeInto(control, bytes.data(), bytes.size(), "rc", Strictness::kStrict);
  ASSERT_TRUE(strict);
  EXPECT_EQ(strict->kind, "rc:wrong_type");
  EXPECT_FALSE(decodeInto(control, bytes.data(), bytes.size(), "rc", Strictness::kLenient));
  // A SimulatorCommand whose teleport lacks the required robot id on the referee port.
  sp::SSL_WrapperPacket packet;
  packet.mutable_detection()->set_frame_number(1);
  const std::string partial = packet.SerializePartialAsString();
  sp::SSL_WrapperPacket out;
  const auto missing =
      decodeInto(out, partial.data(), partial.size(), "vision", Strictness::kLenient);
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->kind, "vision:missing_required");
}

TEST(Decode, UnknownFieldsDeepInsideAreFound) {
  // RobotControl{robot_commands{id 1, #9: 5}}: an unknown field one level down.
  const std::string bytes = wire::len(1, wire::u(1, 1) + wire::u(9, 5));
  sp::RobotControl control;
  const auto problem = decodeInto(control, bytes.data(), bytes.size(), "rc", Strictness::kStrict);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->kind, "rc:wrong_type");
  EXPECT_NE(problem->detail.find("robot_commands[0].#9"), std::string::npos) << problem->detail;
}

TEST(Decode, SimulatorConfigContentsAreNotInspected) {
  // SimulatorCommand{config{robot_specs{#1: 3}}}: the config is answered as unsupported
  // whatever it holds, so its unknown contents are no wrong type.
  const std::string bytes = wire::len(2, wire::len(2, wire::u(1, 3)));
  sp::SimulatorCommand command;
  EXPECT_FALSE(decodeInto(command, bytes.data(), bytes.size(), "sc", Strictness::kStrict));
  const std::string control = wire::len(1, wire::u(7, 1));  // control{#7}
  EXPECT_TRUE(decodeInto(command, control.data(), control.size(), "sc", Strictness::kStrict));
}

}  // namespace
