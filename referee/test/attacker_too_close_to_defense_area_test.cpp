#include "navbench/referee/attacker_too_close_to_defense_area.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace navbench::referee {
namespace {

using test::atBlueAreaE;
using test::atYellowAreaE;
using test::blue;
using test::facts;
using test::kR;
using test::yellow;

constexpr GamePhase kStop = GamePhase::kStop;

// e of a centre whose body is `gap_m` from the area.
double eForGap(double gap_m) { return -(kR + gap_m); }

struct Case {
  const char* name;
  RobotObservation robot;
  double time_s;  // STOP began at 0
  bool expected;
};

TEST(AttackerTooCloseToDefenseArea, BoundaryTable) {
  const std::vector<Case> cases = {
      {"body 0.201 m from the opponent area", blue(1, atYellowAreaE(eForGap(0.201))), 3.0, false},
      {"body 0.199 m from the opponent area", blue(1, atYellowAreaE(eForGap(0.199))), 3.0, true},
      {"yellow, 0.199 m from the blue area", yellow(1, atBlueAreaE(eForGap(0.199))), 3.0, true},
      {"yellow, 0.201 m from the blue area", yellow(1, atBlueAreaE(eForGap(0.201))), 3.0, false},
      {"inside the opponent area", blue(1, atYellowAreaE(0.3)), 3.0, true},
      {"close to its own area is fine", blue(1, atBlueAreaE(eForGap(0.1))), 3.0, false},
      {"grace: just before 2 s", blue(1, atYellowAreaE(eForGap(0.1))), 1.99, false},
      {"grace: just after 2 s", blue(1, atYellowAreaE(eForGap(0.1))), 2.01, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    AttackerTooCloseToDefenseArea rule;
    const auto events = rule.update(facts(c.time_s, {c.robot}, kStop, 0.0));
    ASSERT_EQ(events.size(), c.expected ? 1u : 0u);
    if (!c.expected) continue;
    const GameEvent& e = events[0];
    EXPECT_EQ(e.type, GameEventType::kAttackerTooCloseToDefenseArea);
    EXPECT_EQ(*e.violator, c.robot.key);
    EXPECT_EQ(*e.by_team, c.robot.key.team);
    EXPECT_TRUE(e.location.isApprox(c.robot.position_m));
  }
}

TEST(AttackerTooCloseToDefenseArea, DepthIsThePenetrationIntoTheArea) {
  AttackerTooCloseToDefenseArea rule;
  auto events = rule.update(facts(3.0, {blue(1, atYellowAreaE(0.0))}, kStop, 0.0));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].invasion_depth_m, kR, 1e-9);
  EXPECT_FALSE(events[0].fully_inside);
}

TEST(AttackerTooCloseToDefenseArea, OncePerRobotPerStoppage) {
  AttackerTooCloseToDefenseArea rule;
  const auto close = [](double) {
    return std::vector<RobotObservation>{blue(1, atYellowAreaE(eForGap(0.1))),
                                         blue(2, atYellowAreaE(eForGap(0.1)) + Vec2(0, 0.5))};
  };
  auto events = test::run(rule, 0.0, 6.0, 60.0, close, kStop, 0.0);
  ASSERT_EQ(events.size(), 2u) << "one per robot";
  EXPECT_GT(events[0].time_s, 2.0);
  EXPECT_LT(events[0].time_s, 2.0 + 1.5 / 60);
  // A new stoppage (STOP entered again at 10 s) judges again.
  events = test::run(rule, 10.0, 13.0, 60.0, close, kStop, 10.0);
  EXPECT_EQ(events.size(), 2u);
}

TEST(AttackerTooCloseToDefenseArea, ActiveInStopOnly) {
  AttackerTooCloseToDefenseArea rule;
  EXPECT_TRUE(rule.activeIn(GamePhase::kStop));
  EXPECT_FALSE(rule.activeIn(GamePhase::kRunning));
  EXPECT_FALSE(rule.activeIn(GamePhase::kHalt));
}

}  // namespace
}  // namespace navbench::referee
