#include "navbench/referee/bot_too_fast_in_stop.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace navbench::referee {
namespace {

using test::blue;
using test::yellow;

constexpr GamePhase kStop = GamePhase::kStop;
constexpr double kRate_hz = 100.0;

// One blue robot driving at `speed_mps` while from_s <= t <= to_s, at 0.5 m/s otherwise.
std::function<std::vector<RobotObservation>(double)> fastBetween(double speed_mps, double from_s,
                                                                 double to_s) {
  return [=](double t) {
    const double v = (t >= from_s - 1e-9 && t <= to_s + 1e-9) ? speed_mps : 0.5;
    return std::vector<RobotObservation>{blue(1, Vec2(0, 0), Vec2(0, v))};
  };
}

struct Case {
  const char* name;
  double speed_mps;
  double fast_from_s;  // STOP began at 0
  double fast_to_s;
  bool expected;
};

TEST(BotTooFastInStop, BoundaryTable) {
  const std::vector<Case> cases = {
      {"1.51 m/s for 1 s after the grace", 1.51, 3.0, 4.0, true},
      {"1.49 m/s for 1 s after the grace", 1.49, 3.0, 4.0, false},
      {"fast only inside the grace", 3.0, 0.0, 1.99, false},
      {"fast through the end of the grace: counted from 2 s", 3.0, 0.0, 2.35, true},
      {"fast through the end of the grace, but stops at 2.28", 3.0, 0.0, 2.28, false},
      {"lasting 0.29 s", 2.0, 3.0, 3.29, false},
      {"lasting 0.31 s", 2.0, 3.0, 3.31, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    BotTooFastInStop rule;
    const auto events = test::run(rule, 0.0, 6.0, kRate_hz,
                                  fastBetween(c.speed_mps, c.fast_from_s, c.fast_to_s), kStop, 0.0);
    ASSERT_EQ(events.size(), c.expected ? 1u : 0u);
    if (!c.expected) continue;
    EXPECT_EQ(events[0].type, GameEventType::kBotTooFastInStop);
    EXPECT_NEAR(events[0].speed_mps, c.speed_mps, 1e-12);
    EXPECT_EQ(*events[0].by_team, Team::kBlue);
  }
}

TEST(BotTooFastInStop, EventComesWhenThePersistenceIsExceeded) {
  BotTooFastInStop rule;
  const auto events = test::run(rule, 0.0, 6.0, kRate_hz, fastBetween(2.0, 3.0, 5.0), kStop, 0.0);
  ASSERT_EQ(events.size(), 1u);
  // The first frame more than 0.3 s after the first fast one (3.00) at 100 Hz.
  EXPECT_GT(events[0].time_s, 3.30 - 1e-9);
  EXPECT_LT(events[0].time_s, 3.31 + 1e-9);
}

TEST(BotTooFastInStop, OncePerRobotPerStoppage) {
  BotTooFastInStop rule;
  const auto twice = [](double t) {
    const bool fast = (t > 3.0 && t < 4.0) || (t > 5.0 && t < 6.0);
    const double v = fast ? 2.0 : 0.0;
    return std::vector<RobotObservation>{blue(1, Vec2(0, 0), Vec2(v, 0)),
                                         yellow(1, Vec2(1, 0), Vec2(0, v))};
  };
  auto events = test::run(rule, 0.0, 7.0, kRate_hz, twice, kStop, 0.0);
  ASSERT_EQ(events.size(), 2u) << "one per robot, not one per burst";
  EXPECT_EQ(events[0].violator->team, Team::kBlue);
  EXPECT_EQ(events[1].violator->team, Team::kYellow);
  // The next stoppage starts at 20 s (times shifted by 20).
  events = test::run(
      rule, 20.0, 27.0, kRate_hz, [&](double t) { return twice(t - 20.0); }, kStop, 20.0);
  EXPECT_EQ(events.size(), 2u);
}

TEST(BotTooFastInStop, ActiveInStopOnly) {
  BotTooFastInStop rule;
  EXPECT_TRUE(rule.activeIn(GamePhase::kStop));
  EXPECT_FALSE(rule.activeIn(GamePhase::kRunning));
  EXPECT_FALSE(rule.activeIn(GamePhase::kHalt));
}

}  // namespace
}  // namespace navbench::referee
