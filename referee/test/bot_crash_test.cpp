#include "navbench/referee/bot_crash.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"

namespace navbench::referee {
namespace {

using test::blue;
using test::facts;
using test::yellow;

struct CrashCase {
  const char* name;
  RobotObservation a;
  RobotObservation b;
  std::optional<GameEventType> expected;
  std::optional<RobotKey> violator;  // UNIQUE only
  double crash_speed_mps;            // checked when an event is expected
  double speed_diff_mps;
};

const RobotKey kBlue1{Team::kBlue, 1};
const RobotKey kYellow2{Team::kYellow, 2};

// Cases just inside and just outside each threshold.
std::vector<CrashCase> boundaryCases() {
  return {
      // Contact distance 0.198 m, head-on at 1 m/s each (crash speed 2, drawn).
      {"just inside contact", blue(1, {0, 0}, {1, 0}), yellow(2, {0.197, 0}, {-1, 0}),
       GameEventType::kBotCrashDrawn, std::nullopt, 2.0, 0.0},
      {"just outside contact", blue(1, {0, 0}, {1, 0}), yellow(2, {0.199, 0}, {-1, 0}),
       std::nullopt, std::nullopt, 0.0, 0.0},
      // Crash speed 1.5 m/s: one robot drives into a standing one.
      {"crash speed just above", blue(1, {0, 0}, {1.51, 0}), yellow(2, {0.19, 0}),
       GameEventType::kBotCrashUnique, kBlue1, 1.51, 1.51},
      {"crash speed just below", blue(1, {0, 0}, {1.49, 0}), yellow(2, {0.19, 0}), std::nullopt,
       std::nullopt, 0.0, 0.0},
      // Speed difference 0.3 m/s decides DRAWN against UNIQUE.
      {"speed diff just below: drawn", blue(1, {0, 0}, {1.0, 0}), yellow(2, {0.19, 0}, {-0.71, 0}),
       GameEventType::kBotCrashDrawn, std::nullopt, 1.71, 0.29},
      {"speed diff just above: unique, faster is violator", blue(1, {0, 0}, {1.0, 0}),
       yellow(2, {0.19, 0}, {-0.69, 0}), GameEventType::kBotCrashUnique, kBlue1, 1.69, 0.31},
      {"the faster robot is the violator, whoever is first", blue(1, {0, 0}, {0.2, 0}),
       yellow(2, {0.19, 0}, {-2.0, 0}), GameEventType::kBotCrashUnique, kYellow2, 2.2, 1.8},
      // Only the component along the line between the centres counts.
      {"graze at 2 m/s: no normal speed", blue(1, {0, 0}, {0, 2}), yellow(2, {0.19, 0}),
       std::nullopt, std::nullopt, 0.0, 0.0},
      {"graze at 1 m/s each, opposite ways", blue(1, {0, 0}, {0, 1}), yellow(2, {0.19, 0}, {0, -1}),
       std::nullopt, std::nullopt, 0.0, 0.0},
      {"oblique: 3 m/s at 60 deg to the line gives 1.5 -> no foul",
       blue(1, {0, 0}, {3 * 0.4999, 3 * std::sqrt(3.0) / 2}), yellow(2, {0.19, 0}), std::nullopt,
       std::nullopt, 0.0, 0.0},
      {"oblique: 3 m/s at 59 deg gives 1.545 -> foul",
       blue(1, {0, 0}, {3 * std::cos(59 * test::kPi / 180), 3 * std::sin(59 * test::kPi / 180)}),
       yellow(2, {0.19, 0}), GameEventType::kBotCrashUnique, kBlue1,
       3 * std::cos(59 * test::kPi / 180), 3.0},
      {"same direction, rear-end at 1.6 m/s closing", blue(1, {0, 0}, {2.0, 0}),
       yellow(2, {0.19, 0}, {0.4, 0}), GameEventType::kBotCrashUnique, kBlue1, 1.6, 1.6},
      {"separating at 2 m/s counts too: the rule takes |.| of the normal speed",
       blue(1, {0, 0}, {-1, 0}), yellow(2, {0.19, 0}, {1, 0}), GameEventType::kBotCrashDrawn,
       std::nullopt, 2.0, 0.0},
  };
}

TEST(BotCrash, BoundaryTable) {
  for (const CrashCase& c : boundaryCases()) {
    SCOPED_TRACE(c.name);
    BotCrash rule;
    const auto events = rule.update(facts(1.0, {c.a, c.b}));
    if (!c.expected) {
      EXPECT_TRUE(events.empty()) << describe(events.front());
      continue;
    }
    ASSERT_EQ(events.size(), 1u);
    const GameEvent& e = events.front();
    EXPECT_EQ(e.type, *c.expected);
    EXPECT_DOUBLE_EQ(e.time_s, 1.0);
    EXPECT_NEAR(e.crash_speed_mps, c.crash_speed_mps, 1e-9);
    EXPECT_NEAR(e.speed_diff_mps, c.speed_diff_mps, 1e-9);
    EXPECT_TRUE(e.location.isApprox((c.a.position_m + c.b.position_m) / 2.0));
    if (*c.expected == GameEventType::kBotCrashUnique) {
      ASSERT_TRUE(e.violator && e.by_team);
      EXPECT_EQ(*e.violator, *c.violator);
      EXPECT_EQ(*e.by_team, c.violator->team);
      ASSERT_TRUE(e.victim);
      EXPECT_FALSE(*e.victim == *c.violator);
    } else {
      EXPECT_FALSE(e.by_team.has_value()) << "a drawn crash charges no single team";
      ASSERT_TRUE(e.violator && e.victim);
      EXPECT_EQ(*e.violator, kBlue1);  // RobotKey order: blue before yellow
      EXPECT_EQ(*e.victim, kYellow2);
    }
  }
}

TEST(BotCrash, EventCarriesAngleAndSpeed) {
  BotCrash rule;
  // Head-on: velocities opposite, angle pi.
  auto events = rule.update(facts(0.0, {blue(1, {0, 0}, {2, 0}), yellow(2, {0.19, 0}, {-2, 0})}));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].crash_angle_rad, test::kPi, 1e-12);
  EXPECT_NEAR(events[0].crash_speed_mps, 4.0, 1e-12);
  EXPECT_NEAR(events[0].speed_mps, 2.0, 1e-12);
  EXPECT_TRUE(events[0].location.isApprox(Vec2(0.095, 0.0)));

  // Perpendicular velocities: angle pi/2. Victim standing still: angle 0 by definition.
  BotCrash other;
  events = other.update(facts(0.0, {blue(1, {0, 0}, {2, 0}), yellow(2, {0.19, 0}, {0, 0.5})}));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].crash_angle_rad, test::kPi / 2, 1e-12);
  BotCrash mirrored;  // the angle is unsigned: turning the other way gives the same
  events = mirrored.update(facts(0.0, {blue(1, {0, 0}, {2, 0}), yellow(2, {0.19, 0}, {0, -0.5})}));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].crash_angle_rad, test::kPi / 2, 1e-12);
  BotCrash third;
  events = third.update(facts(0.0, {blue(1, {0, 0}, {2, 0}), yellow(2, {0.19, 0})}));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_DOUBLE_EQ(events[0].crash_angle_rad, 0.0);
}

TEST(BotCrash, InvolvedRobotsAreSkippedForTwoSeconds) {
  BotCrash rule;
  const std::vector<RobotObservation> crash = {blue(1, {0, 0}, {2, 0}),
                                               yellow(2, {0.19, 0}, {-2, 0})};
  EXPECT_EQ(rule.update(facts(10.0, crash)).size(), 1u);
  EXPECT_TRUE(rule.update(facts(10.0 + 1.0 / 60, crash)).empty()) << "same crash, next frame";
  EXPECT_TRUE(rule.update(facts(11.9, crash)).empty()) << "just inside the cooldown";
  // Another robot hitting a cooling one is skipped too; two fresh robots are judged.
  const std::vector<RobotObservation> others = {
      blue(1, {0, 0}), blue(3, {0, 0.19}, {0, -2}),             // 3 hits the cooling blue 1
      blue(4, {2, 2}, {2, 0}), yellow(5, {2.19, 2}, {-2, 0})};  // fresh pair
  const auto events = rule.update(facts(11.0, others));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].violator->id, 4);
  EXPECT_EQ(rule.update(facts(12.1, crash)).size(), 1u) << "just after the cooldown";
}

TEST(BotCrash, ARobotInTwoContactsIsChargedForTheHarderCrash) {
  BotCrash rule;
  const auto events = rule.update(facts(
      0.0, {blue(1, {0, 0}), yellow(2, {0.19, 0}, {-1.6, 0}), yellow(3, {-0.19, 0}, {3.0, 0})}));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(*events[0].violator, (RobotKey{Team::kYellow, 3}));
}

TEST(BotCrash, SameTeamCrashesAreConfigurable) {
  const std::vector<RobotObservation> crash = {blue(1, {0, 0}, {2, 0}),
                                               blue(2, {0.19, 0}, {-2, 0})};
  BotCrash judged;
  EXPECT_EQ(judged.update(facts(0.0, crash)).size(), 1u);
  BotCrashConfig config;
  config.include_same_team = false;
  BotCrash opponents_only(config);
  EXPECT_TRUE(opponents_only.update(facts(0.0, crash)).empty());
}

TEST(BotCrash, ResetForgetsTheCooldown) {
  BotCrash rule;
  const std::vector<RobotObservation> crash = {blue(1, {0, 0}, {2, 0}),
                                               yellow(2, {0.19, 0}, {-2, 0})};
  EXPECT_EQ(rule.update(facts(0.0, crash)).size(), 1u);
  rule.reset();
  EXPECT_EQ(rule.update(facts(0.5, crash)).size(), 1u);
}

TEST(BotCrash, ActiveInRunningAndStop) {
  BotCrash rule;
  EXPECT_TRUE(rule.activeIn(GamePhase::kRunning));
  EXPECT_TRUE(rule.activeIn(GamePhase::kStop));
  EXPECT_FALSE(rule.activeIn(GamePhase::kHalt));
}

}  // namespace
}  // namespace navbench::referee
