#include "navbench/referee/game_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace navbench::referee {
namespace {

GameEvent foulBy(Team team, double time_s) {
  GameEvent event;
  event.type = GameEventType::kBotCrashUnique;
  event.time_s = time_s;
  event.by_team = team;
  event.violator = RobotKey{team, 1};
  return event;
}

GameControllerState foul(GameControllerState s, Team team, double time_s) {
  return reduce(std::move(s), foulBy(team, time_s), time_s);
}

TEST(GameState, StartsRunningWithNothingCounted) {
  const GameControllerState s;
  EXPECT_EQ(s.phase, GamePhase::kRunning);
  for (Team t : {Team::kBlue, Team::kYellow}) {
    EXPECT_EQ(s.team(t).fouls, 0);
    EXPECT_EQ(s.team(t).activeYellowCards(), 0);
    EXPECT_EQ(s.team(t).red_cards, 0);
  }
}

TEST(GameState, CommandsChangeThePhase) {
  GameControllerState s;
  s = reduce(s, Command::kHalt, 1.0);
  EXPECT_EQ(s.phase, GamePhase::kHalt);
  EXPECT_DOUBLE_EQ(s.phase_since_s, 1.0);
  s = reduce(s, Command::kStop, 2.0);
  EXPECT_EQ(s.phase, GamePhase::kStop);
  EXPECT_DOUBLE_EQ(s.phase_since_s, 2.0);
  s = reduce(s, Command::kStop, 3.0);
  EXPECT_DOUBLE_EQ(s.phase_since_s, 2.0) << "a repeated STOP continues the stoppage";
  s = reduce(s, Command::kStart, 4.0);
  EXPECT_EQ(s.phase, GamePhase::kRunning);
  EXPECT_DOUBLE_EQ(s.phase_since_s, 4.0);
  EXPECT_EQ(s.command_counter, 4);
  EXPECT_DOUBLE_EQ(s.time_s, 4.0);
}

TEST(GameState, ReducerIsPure) {
  const GameControllerState before;
  const GameControllerState after = foul(before, Team::kBlue, 1.0);
  EXPECT_EQ(before.team(Team::kBlue).fouls, 0);
  EXPECT_EQ(after.team(Team::kBlue).fouls, 1);
}

TEST(GameState, YellowCardsAtTheThirdAndSixthFoul) {
  GameControllerState s;
  const int expected_yellow_after[] = {0, 0, 1, 1, 1, 2};
  for (int i = 0; i < 6; ++i) {
    s = foul(s, Team::kBlue, 1.0 + i);
    SCOPED_TRACE(i + 1);
    EXPECT_EQ(s.team(Team::kBlue).fouls, i + 1);
    EXPECT_EQ(s.team(Team::kBlue).activeYellowCards(), expected_yellow_after[i]);
    EXPECT_EQ(s.team(Team::kBlue).yellow_cards_total, expected_yellow_after[i]);
    EXPECT_EQ(s.team(Team::kBlue).red_cards, 0);
  }
  EXPECT_EQ(s.team(Team::kYellow).fouls, 0) << "the other team is untouched";
  EXPECT_EQ(s.team(Team::kYellow).activeYellowCards(), 0);
}

TEST(GameState, YellowCardExpiresAfter120SecondsOfRunningTime) {
  GameControllerState s;
  for (int i = 0; i < 3; ++i) s = foul(s, Team::kYellow, 10.0);
  ASSERT_EQ(s.team(Team::kYellow).activeYellowCards(), 1);
  EXPECT_EQ(advanceTo(s, 129.9).team(Team::kYellow).activeYellowCards(), 1);
  EXPECT_EQ(advanceTo(s, 130.1).team(Team::kYellow).activeYellowCards(), 0);
  EXPECT_EQ(advanceTo(s, 130.1).team(Team::kYellow).yellow_cards_total, 1);
}

TEST(GameState, YellowCardDoesNotCountDownInStopOrHalt) {
  GameControllerState s;
  for (int i = 0; i < 3; ++i) s = foul(s, Team::kBlue, 0.0);
  // 20 s running, 50 s STOP, 30 s HALT, then running again from 100 s.
  s = reduce(s, Command::kStop, 20.0);
  s = reduce(s, Command::kHalt, 70.0);
  s = reduce(s, Command::kStart, 100.0);
  ASSERT_EQ(s.team(Team::kBlue).activeYellowCards(), 1);
  EXPECT_NEAR(s.team(Team::kBlue).yellow_cards_remaining_s[0], 100.0, 1e-9);
  EXPECT_EQ(advanceTo(s, 199.9).team(Team::kBlue).activeYellowCards(), 1)
      << "119.9 s of running time";
  EXPECT_EQ(advanceTo(s, 200.1).team(Team::kBlue).activeYellowCards(), 0);
  // Advancing in small steps gives the same answer as one big step.
  GameControllerState stepped = s;
  for (int k = 1; k <= 6010; ++k) stepped = advanceTo(stepped, 100.0 + k / 60.0);
  EXPECT_EQ(stepped.team(Team::kBlue).activeYellowCards(), 0);
}

TEST(GameState, RedCardInPlaceOfAThirdActiveYellow) {
  GameControllerState s;
  for (int i = 1; i <= 9; ++i) s = foul(s, Team::kBlue, i);
  const TeamRecord& blue = s.team(Team::kBlue);
  EXPECT_EQ(blue.fouls, 9);
  EXPECT_EQ(blue.activeYellowCards(), 2) << "the third yellow became red";
  EXPECT_EQ(blue.yellow_cards_total, 2);
  EXPECT_EQ(blue.red_cards, 1);
}

TEST(GameState, ThirdYellowAfterOneExpiredIsYellow) {
  GameControllerState s;
  for (int i = 0; i < 3; ++i) s = foul(s, Team::kBlue, 0.0);    // yellow 1 at 0 s
  for (int i = 0; i < 3; ++i) s = foul(s, Team::kBlue, 60.0);   // yellow 2 at 60 s
  for (int i = 0; i < 3; ++i) s = foul(s, Team::kBlue, 150.0);  // yellow 1 expired at 120 s
  EXPECT_EQ(s.team(Team::kBlue).activeYellowCards(), 2);
  EXPECT_EQ(s.team(Team::kBlue).yellow_cards_total, 3);
  EXPECT_EQ(s.team(Team::kBlue).red_cards, 0);
}

TEST(GameState, DrawnCrashChargesBothTeams) {
  GameEvent drawn;
  drawn.type = GameEventType::kBotCrashDrawn;
  drawn.violator = RobotKey{Team::kBlue, 1};
  drawn.victim = RobotKey{Team::kYellow, 2};
  const GameControllerState s = reduce(GameControllerState{}, drawn, 0.0);
  EXPECT_EQ(s.team(Team::kBlue).fouls, 1);
  EXPECT_EQ(s.team(Team::kYellow).fouls, 1);

  drawn.victim = RobotKey{Team::kBlue, 2};  // two robots of one team
  const GameControllerState same = reduce(GameControllerState{}, drawn, 0.0);
  EXPECT_EQ(same.team(Team::kBlue).fouls, 1);
  EXPECT_EQ(same.team(Team::kYellow).fouls, 0);
}

TEST(GameState, WhichEventsAreFouls) {
  GameEvent invasion = foulBy(Team::kBlue, 0.0);
  invasion.type = GameEventType::kDefenseAreaInvasion;
  EXPECT_EQ(reduce(GameControllerState{}, invasion, 0.0).team(Team::kBlue).fouls, 0);
  ReducerConfig config;
  config.invasion_is_foul = true;
  EXPECT_EQ(reduce(GameControllerState{}, invasion, 0.0, config).team(Team::kBlue).fouls, 1);

  GameEvent halt = foulBy(Team::kBlue, 0.0);
  halt.type = GameEventType::kHaltMotion;
  EXPECT_EQ(reduce(GameControllerState{}, halt, 0.0).team(Team::kBlue).fouls, 0);

  for (GameEventType type : {GameEventType::kAttackerTooCloseToDefenseArea,
                             GameEventType::kBotTooFastInStop, GameEventType::kBotCrashUnique}) {
    GameEvent event = foulBy(Team::kYellow, 0.0);
    event.type = type;
    EXPECT_EQ(reduce(GameControllerState{}, event, 0.0).team(Team::kYellow).fouls, 1)
        << gameEventTypeName(type);
  }
}

TEST(GameState, ClockNeverRunsBackwards) {
  GameControllerState s;
  for (int i = 0; i < 3; ++i) s = foul(s, Team::kBlue, 50.0);
  const GameControllerState back = advanceTo(s, 10.0);
  EXPECT_DOUBLE_EQ(back.time_s, 50.0);
  EXPECT_NEAR(back.team(Team::kBlue).yellow_cards_remaining_s[0], 120.0, 1e-12);
  EXPECT_DOUBLE_EQ(advanceTo(s, std::nan("")).time_s, 50.0);
  // A late command takes effect now, not in the past.
  EXPECT_DOUBLE_EQ(reduce(s, Command::kStop, 40.0).phase_since_s, 50.0);
}

TEST(GameState, ConfigIsCheckedAgainstItsDeclaration) {
  ReducerConfig bad;
  bad.fouls_per_yellow_card = 0;
  EXPECT_THROW(params::check(bad, "reducer"), params::Error);
  bad = ReducerConfig{};
  bad.yellow_card_duration_s = -1.0;
  EXPECT_THROW(params::check(bad, "reducer"), params::Error);
  EXPECT_NO_THROW(params::check(ReducerConfig{}, "reducer"));
}

TEST(GameState, Names) {
  EXPECT_STREQ(gamePhaseName(GamePhase::kStop), "STOP");
  EXPECT_STREQ(commandName(Command::kStart), "START");
  EXPECT_STREQ(gameEventTypeName(GameEventType::kBotCrashDrawn), "BOT_CRASH_DRAWN");
}

}  // namespace
}  // namespace navbench::referee
