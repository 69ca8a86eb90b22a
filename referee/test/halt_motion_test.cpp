#include "navbench/referee/halt_motion.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace navbench::referee {
namespace {

using test::blue;
using test::facts;

constexpr GamePhase kHalt = GamePhase::kHalt;

struct Case {
  const char* name;
  double speed_mps;
  double time_s;  // HALT began at 0
  bool expected;
};

TEST(HaltMotion, BoundaryTable) {
  const std::vector<Case> cases = {
      {"0.11 m/s after the grace", 0.11, 3.0, true},
      {"0.09 m/s after the grace", 0.09, 3.0, false},
      {"1 m/s just before 2 s", 1.0, 1.99, false},
      {"1 m/s just after 2 s", 1.0, 2.01, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    HaltMotion rule;
    const auto events =
        rule.update(facts(c.time_s, {blue(3, Vec2(1, 1), Vec2(0, c.speed_mps))}, kHalt, 0.0));
    ASSERT_EQ(events.size(), c.expected ? 1u : 0u);
    if (!c.expected) continue;
    EXPECT_EQ(events[0].type, GameEventType::kHaltMotion);
    EXPECT_NEAR(events[0].speed_mps, c.speed_mps, 1e-12);
    EXPECT_EQ(events[0].violator->id, 3);
    EXPECT_TRUE(events[0].location.isApprox(Vec2(1, 1)));
  }
}

TEST(HaltMotion, ThresholdIsConfigurable) {
  HaltMotionConfig config;
  config.speed_threshold_mps = 0.5;
  HaltMotion rule(config);
  EXPECT_TRUE(rule.update(facts(3.0, {blue(1, Vec2(0, 0), Vec2(0.4, 0))}, kHalt, 0.0)).empty());
  EXPECT_EQ(rule.update(facts(3.1, {blue(1, Vec2(0, 0), Vec2(0.6, 0))}, kHalt, 0.0)).size(), 1u);
}

TEST(HaltMotion, OncePerRobotPerHalt) {
  HaltMotion rule;
  const auto moving = [](double) {
    return std::vector<RobotObservation>{blue(1, Vec2(0, 0), Vec2(1, 0))};
  };
  EXPECT_EQ(test::run(rule, 0.0, 5.0, 60.0, moving, kHalt, 0.0).size(), 1u);
  EXPECT_EQ(test::run(rule, 8.0, 12.0, 60.0, moving, kHalt, 8.0).size(), 1u);
}

TEST(HaltMotion, ActiveInHaltOnly) {
  HaltMotion rule;
  EXPECT_TRUE(rule.activeIn(GamePhase::kHalt));
  EXPECT_FALSE(rule.activeIn(GamePhase::kStop));
  EXPECT_FALSE(rule.activeIn(GamePhase::kRunning));
}

}  // namespace
}  // namespace navbench::referee
