// Every Referee command mapped to navbench's three game states (the table in
// referee.hpp), the follower, and navbench's state as a Referee message.

#include "navbench/ssl/referee.hpp"

#include <gtest/gtest.h>

namespace {

using namespace navbench;
using namespace navbench::ssl;
using R = sslproto::Referee;

TEST(Referee, EveryCommandHasItsState) {
  const std::pair<R::Command, GameCommand> table[] = {
      {R::HALT, GameCommand::kHalt},
      {R::STOP, GameCommand::kStop},
      {R::NORMAL_START, GameCommand::kStart},
      {R::FORCE_START, GameCommand::kStart},
      {R::PREPARE_KICKOFF_YELLOW, GameCommand::kStop},
      {R::PREPARE_KICKOFF_BLUE, GameCommand::kStop},
      {R::PREPARE_PENALTY_YELLOW, GameCommand::kStop},
      {R::PREPARE_PENALTY_BLUE, GameCommand::kStop},
      {R::DIRECT_FREE_YELLOW, GameCommand::kStart},
      {R::DIRECT_FREE_BLUE, GameCommand::kStart},
      {R::INDIRECT_FREE_YELLOW, GameCommand::kStart},
      {R::INDIRECT_FREE_BLUE, GameCommand::kStart},
      {R::TIMEOUT_YELLOW, GameCommand::kHalt},
      {R::TIMEOUT_BLUE, GameCommand::kHalt},
      {R::GOAL_YELLOW, GameCommand::kStop},
      {R::GOAL_BLUE, GameCommand::kStop},
      {R::BALL_PLACEMENT_YELLOW, GameCommand::kStop},
      {R::BALL_PLACEMENT_BLUE, GameCommand::kStop},
  };
  // The table covers the whole enum, so a command added to the protocol fails here.
  EXPECT_EQ(std::size(table), static_cast<std::size_t>(R::Command_MAX + 1));
  for (const auto& [command, state] : table) {
    EXPECT_EQ(gameCommandFor(command), state) << R::Command_Name(command);
  }
}

R packet(R::Command command) {
  R r;
  r.set_command(command);
  return r;
}

TEST(Referee, FollowerSendsOnlyChanges) {
  RefereeFollower follower;
  EXPECT_EQ(follower.update(packet(R::HALT)), GameCommand::kHalt);  // the first packet
  EXPECT_EQ(follower.update(packet(R::HALT)), std::nullopt);
  EXPECT_EQ(follower.update(packet(R::STOP)), GameCommand::kStop);
  EXPECT_EQ(follower.update(packet(R::PREPARE_KICKOFF_BLUE)), std::nullopt);  // still STOP
  EXPECT_EQ(follower.update(packet(R::NORMAL_START)), GameCommand::kStart);
  EXPECT_EQ(follower.update(packet(R::DIRECT_FREE_BLUE)), std::nullopt);
  EXPECT_EQ(follower.update(packet(R::TIMEOUT_YELLOW)), GameCommand::kHalt);
}

TEST(Referee, NavbenchStateAsAMessage) {
  RefereeSnapshot s;
  s.utime = 5000000;
  s.state = GameCommand::kStart;
  s.since_utime = 4000000;
  s.command_counter = 3;
  s.blue = {4, 1, 0};
  s.yellow = {7, 2, 1};
  RefereeMessageSettings settings;
  settings.epoch_s = 100.0;
  const R r = refereeMessage(s, {}, settings);
  ASSERT_TRUE(r.IsInitialized()) << r.InitializationErrorString();
  EXPECT_EQ(r.command(), R::FORCE_START);
  EXPECT_EQ(r.packet_timestamp(), 105000000U);  // (5 s + 100 s) in us
  EXPECT_EQ(r.command_timestamp(), 104000000U);
  EXPECT_EQ(r.command_counter(), 3U);
  EXPECT_EQ(r.blue().foul_counter(), 4U);
  EXPECT_EQ(r.blue().yellow_cards(), 1U);
  EXPECT_EQ(r.yellow().red_cards(), 1U);
  EXPECT_EQ(r.yellow().name(), "navbench yellow");
  EXPECT_FALSE(r.blue_team_on_positive_half());
  s.state = GameCommand::kHalt;
  EXPECT_EQ(refereeMessage(s, {}, settings).command(), R::HALT);
  s.state = GameCommand::kStop;
  EXPECT_EQ(refereeMessage(s, {}, settings).command(), R::STOP);
}

TEST(Referee, FoulsAsGameEvents) {
  Foul crash;
  crash.kind = Foul::Kind::kBotCrashUnique;
  crash.utime = 2000000;
  crash.by_team = Team::kYellow;
  crash.violator = RobotKey{Team::kYellow, 3};
  crash.victim = RobotKey{Team::kBlue, 1};
  crash.location_m = Vec2(1.0, -0.5);
  crash.crash_speed_mps = 2.5;
  auto event = gameEventFor(crash, 0.0);
  ASSERT_TRUE(event);
  EXPECT_EQ(event->type(), sslproto::GameEvent::BOT_CRASH_UNIQUE);
  EXPECT_EQ(event->created_timestamp(), 2000000U);
  EXPECT_EQ(event->bot_crash_unique().by_team(), sslproto::YELLOW);
  EXPECT_EQ(event->bot_crash_unique().violator(), 3U);
  EXPECT_EQ(event->bot_crash_unique().victim(), 1U);
  EXPECT_FLOAT_EQ(event->bot_crash_unique().location().y(), -0.5F);  // metres, as the GC's
  crash.kind = Foul::Kind::kBotCrashDrawn;
  event = gameEventFor(crash, 0.0);
  ASSERT_TRUE(event);
  EXPECT_EQ(event->bot_crash_drawn().bot_yellow(), 3U);
  EXPECT_EQ(event->bot_crash_drawn().bot_blue(), 1U);
  crash.kind = Foul::Kind::kBotTooFastInStop;
  crash.speed_mps = 2.0;
  EXPECT_FLOAT_EQ(gameEventFor(crash, 0.0)->bot_too_fast_in_stop().speed(), 2.0F);
  crash.kind = Foul::Kind::kAttackerTooCloseToDefenseArea;
  EXPECT_EQ(gameEventFor(crash, 0.0)->attacker_too_close_to_defense_area().by_bot(), 3U);
  crash.kind = Foul::Kind::kDefenseAreaInvasion;
  EXPECT_FALSE(gameEventFor(crash, 0.0));
  crash.kind = Foul::Kind::kHaltMotion;
  EXPECT_FALSE(gameEventFor(crash, 0.0));
}

}  // namespace
