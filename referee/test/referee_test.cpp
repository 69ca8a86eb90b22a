#include "navbench/referee/referee.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "test_util.hpp"

namespace navbench::referee {
namespace {

using test::blue;
using test::yellow;

constexpr double kRate_hz = 60.0;

RefereeFrame frameAt(double time_s, std::vector<RobotObservation> robots) {
  RefereeFrame frame;
  frame.time_s = time_s;
  frame.robots = std::move(robots);
  return frame;
}

// 6 v 6 on parallel lanes 0.5 m apart, driving back and forth at 1 m/s across the middle of
// the field: never touching, never near an area.
std::vector<RobotObservation> cleanTraffic(double t, double speed_mps) {
  std::vector<RobotObservation> robots;
  for (int i = 0; i < 12; ++i) {
    const Team team = i % 2 == 0 ? Team::kBlue : Team::kYellow;
    const double phase = std::sin(t * 0.5 + i);
    const double x = 1.5 * phase;
    const double vx = speed_mps * std::cos(t * 0.5 + i);
    robots.push_back(test::bot(team, i / 2, Vec2(x, -2.75 + 0.5 * i), Vec2(vx, 0)));
  }
  return robots;
}

TEST(Referee, CleanRunGivesNoEvents) {
  Referee referee;
  std::size_t events = 0;
  // 20 s running, then 10 s STOP at 1 m/s, then 10 s HALT standing still.
  for (int k = 0; k <= 40 * 60; ++k) {
    const double t = k / kRate_hz;
    if (k == 20 * 60) referee.command(Command::kStop, t);
    if (k == 30 * 60) referee.command(Command::kHalt, t);
    const double speed = k < 30 * 60 ? 1.0 : 0.0;
    auto robots = cleanTraffic(t, speed);
    if (speed == 0.0) {
      for (auto& r : robots) r.velocity_mps.setZero();
    }
    for (const GameEvent& e : referee.step(frameAt(t, robots))) {
      ADD_FAILURE() << describe(e);
      ++events;
    }
  }
  EXPECT_EQ(events, 0u);
  EXPECT_EQ(referee.state().phase, GamePhase::kHalt);
  EXPECT_EQ(referee.state().command_counter, 2);
  EXPECT_EQ(referee.rejectionCount(RejectReason::kNonFinitePosition), 0);
}

TEST(Referee, ParkedHalfInsideForFiveSeconds) {
  Referee referee;
  std::vector<GameEvent> events;
  for (int k = 0; k <= 300; ++k) {
    const auto found =
        referee.step(frameAt(k / kRate_hz, {blue(2, test::atBlueAreaE(0.0)), yellow(1, {0, 0})}));
    events.insert(events.end(), found.begin(), found.end());
  }
  ASSERT_EQ(events.size(), 3u);
  const double expected_s[] = {0.0, 2.0, 4.0};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(events[i].type, GameEventType::kDefenseAreaInvasion);
    EXPECT_NEAR(events[i].time_s, expected_s[i], 1e-9);
    EXPECT_NEAR(events[i].invasion_depth_m, 0.09, 1e-9);
  }
  EXPECT_EQ(referee.state().team(Team::kBlue).fouls, 0) << "invasions are a metric";
}

TEST(Referee, CrashesFeedTheFoulCounterAndCards) {
  Referee referee;
  // Three separate crashes by blue 1, each 3 s apart (longer than the cooldown).
  for (int k = 0; k <= 9 * 60; ++k) {
    const double t = k / kRate_hz;
    const bool crash_frame = k % (3 * 60) == 0;
    std::vector<RobotObservation> robots = {blue(1, {0, 0}, {crash_frame ? 2.5 : 0.0, 0}),
                                            yellow(1, {0.19, 0})};
    referee.step(frameAt(t, robots));
  }
  const TeamRecord& blue_record = referee.state().team(Team::kBlue);
  EXPECT_EQ(blue_record.fouls, 4);  // at 0, 3, 6 and 9 s
  EXPECT_EQ(blue_record.activeYellowCards(), 1);
  EXPECT_EQ(referee.state().team(Team::kYellow).fouls, 0);
}

// At 4 m/s closing speed the robots cross the 18 mm band between the contact distance
// (0.198 m) and touching (0.18 m) within one 60 Hz frame, so the first frame in contact
// already shows the bounce (restitution 0.2: 0.36 m/s each, apart). The crash is judged
// with the approach velocities of the frame before.
TEST(Referee, CrashSpeedUsesTheApproachVelocitiesOfThePreviousFrame) {
  const auto before = frameAt(1.0, {blue(0, Vec2(-0.125, 1.0), Vec2(2.0, 0.0)),
                                    yellow(0, Vec2(0.125, 1.0), Vec2(-2.0, 0.0))});
  const auto bounced = frameAt(
      1.0 + 1.0 / kRate_hz,
      {blue(0, Vec2(-0.095, 1.0), Vec2(-0.36, 0.0)), yellow(0, Vec2(0.095, 1.0), Vec2(0.36, 0.0))});
  Referee referee;
  EXPECT_TRUE(referee.step(before).empty());  // 0.25 m apart: no contact yet
  const auto events = referee.step(bounced);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].type, GameEventType::kBotCrashDrawn);
  EXPECT_DOUBLE_EQ(events[0].crash_speed_mps, 4.0);
  EXPECT_DOUBLE_EQ(events[0].speed_diff_mps, 0.0);
  EXPECT_DOUBLE_EQ(events[0].speed_mps, 2.0);
  EXPECT_NEAR(events[0].crash_angle_rad, test::kPi, 1e-12);

  // Without the approach frame only the bounce is seen: 0.72 m/s, no foul.
  Referee fresh;
  EXPECT_TRUE(fresh.step(bounced).empty());
  // A robot absent from the previous frame is judged with its current velocity.
  Referee partial;
  partial.step(frameAt(1.0, {blue(0, Vec2(-0.125, 1.0), Vec2(2.0, 0.0))}));
  const auto one_sided = partial.step(bounced);
  ASSERT_EQ(one_sided.size(), 1u);
  EXPECT_NEAR(one_sided[0].crash_speed_mps, 1.64, 1e-12);  // blue's 2.0 against yellow's +0.36
  EXPECT_EQ(one_sided[0].type, GameEventType::kBotCrashUnique);
  EXPECT_EQ(one_sided[0].violator->team, Team::kBlue);
}

TEST(Referee, RulesRunOnlyInTheirPhases) {
  Referee referee;
  const auto fast = [](double t) { return frameAt(t, {blue(1, {0, 0}, {2.0, 0})}); };
  EXPECT_TRUE(referee.step(fast(0.0)).empty()) << "2 m/s is fine while running";
  referee.command(Command::kStop, 1.0);
  std::vector<GameEvent> events;
  for (int k = 0; k <= 4 * 60; ++k) {
    const auto found = referee.step(fast(1.0 + k / kRate_hz));
    events.insert(events.end(), found.begin(), found.end());
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].type, GameEventType::kBotTooFastInStop);
  EXPECT_GT(events[0].time_s, 1.0 + 2.0 + 0.3);
  referee.command(Command::kHalt, 6.0);
  events.clear();
  for (int k = 0; k <= 4 * 60; ++k) {
    const auto found = referee.step(fast(6.0 + k / kRate_hz));
    events.insert(events.end(), found.begin(), found.end());
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].type, GameEventType::kHaltMotion);
  EXPECT_GT(events[0].time_s, 8.0);
}

TEST(Referee, DisabledRulesStaySilent) {
  RefereeConfig config;
  setRuleEnabled(config.rules, "defense_area_invasion", false);
  Referee referee(config);
  const std::vector<std::string> names = referee.ruleNames();
  EXPECT_EQ(names.size(), makeEnabledRules(config.rules).size());
  EXPECT_EQ(std::count(names.begin(), names.end(), "defense_area_invasion"), 0);
  EXPECT_TRUE(referee.step(frameAt(0.0, {blue(1, test::atBlueAreaE(0.3))})).empty());
}

TEST(Referee, BadObservationsAreRejectedAndCounted) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Referee referee;
  // The NaN robot sits between two that are crashing; the crash is still judged.
  auto events = referee.step(frameAt(1.0, {blue(1, {0, 0}, {2, 0}), yellow(1, {0.19, 0}, {-2, 0}),
                                           blue(2, {kNaN, 0}), yellow(2, {1, 1}, {kNaN, 0})}));
  EXPECT_EQ(events.size(), 1u);
  ASSERT_EQ(referee.lastRejections().size(), 2u);
  EXPECT_EQ(referee.lastRejections()[0].robot->id, 2);
  EXPECT_EQ(referee.rejectionCount(RejectReason::kNonFinitePosition), 1);
  EXPECT_EQ(referee.rejectionCount(RejectReason::kNonFiniteVelocity), 1);

  events = referee.step(frameAt(kNaN, {blue(1, {0, 0})}));
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(referee.rejectionCount(RejectReason::kNonFiniteTime), 1);
  events = referee.step(frameAt(0.5, {blue(1, {0, 0})}));
  EXPECT_EQ(referee.rejectionCount(RejectReason::kTimeWentBackwards), 1);
  EXPECT_FALSE(referee.command(Command::kStop, std::numeric_limits<double>::infinity()));
  EXPECT_EQ(referee.rejectionCount(RejectReason::kNonFiniteTime), 2);
  EXPECT_EQ(referee.state().phase, GamePhase::kRunning);
  EXPECT_TRUE(referee.step(frameAt(1.5, {})).empty());
  EXPECT_TRUE(referee.lastRejections().empty()) << "rejections are per step";
}

TEST(Referee, ResultDoesNotDependOnObservationOrder) {
  std::mt19937 rng(42);
  Referee ordered;
  Referee shuffled;
  for (int k = 0; k <= 10 * 60; ++k) {
    const double t = k / kRate_hz;
    std::vector<RobotObservation> robots = {
        blue(1, {std::fmod(t, 2.0) - 1.0, 0}, {1.6, 0}), yellow(1, {0.0, 0}, {-0.2, 0}),
        blue(2, test::atBlueAreaE(0.05)), yellow(3, test::atBlueAreaE(-0.05) + Vec2(0, 0.5))};
    const auto a = ordered.step(frameAt(t, robots));
    std::shuffle(robots.begin(), robots.end(), rng);
    const auto b = shuffled.step(frameAt(t, robots));
    ASSERT_EQ(a.size(), b.size()) << "t=" << t;
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(describe(a[i]), describe(b[i]));
  }
}

TEST(Referee, ResetStartsOver) {
  Referee referee;
  referee.command(Command::kHalt, 0.0);
  EXPECT_EQ(referee.step(frameAt(0.0, {blue(1, test::atBlueAreaE(0.0))})).size(), 0u);
  referee.reset();
  EXPECT_EQ(referee.state().phase, GamePhase::kRunning);
  EXPECT_EQ(referee.step(frameAt(0.0, {blue(1, test::atBlueAreaE(0.0))})).size(), 1u);
}

TEST(Referee, BadConfigThrows) {
  RefereeConfig config;
  config.contact_distance_m = 0.0;
  EXPECT_THROW(Referee{config}, std::invalid_argument);
  config = RefereeConfig{};
  config.reducer.fouls_per_yellow_card = -3;
  EXPECT_THROW(Referee{config}, std::invalid_argument);
}

}  // namespace
}  // namespace navbench::referee
