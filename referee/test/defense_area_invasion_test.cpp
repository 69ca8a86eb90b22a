#include "navbench/referee/defense_area_invasion.hpp"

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

struct DepthCase {
  const char* name;
  double e_m;
  bool invades;
  double depth_m;  // max(0, e + R), computed by hand
  bool fully_inside;
};

TEST(DefenseAreaInvasion, PartialTotalAndDepthTable) {
  const std::vector<DepthCase> cases = {
      {"body 1 mm outside", -kR - 0.001, false, 0.0, false},
      {"body 1 mm inside", -kR + 0.001, true, 0.001, false},
      {"centre on the line: half inside", 0.0, true, 0.09, false},
      {"centre 50 mm in", 0.05, true, 0.14, false},
      {"1 mm short of entirely inside", kR - 0.001, true, 0.179, false},
      {"1 mm past entirely inside", kR + 0.001, true, 0.181, true},
      {"deep inside", 0.4, true, 0.49, true},
  };
  for (const DepthCase& c : cases) {
    SCOPED_TRACE(c.name);
    // Both teams, both areas: a blue robot in its own area and one in the opponent's.
    for (const RobotObservation& robot :
         {blue(1, atBlueAreaE(c.e_m)), blue(1, atYellowAreaE(c.e_m)),
          yellow(1, atYellowAreaE(c.e_m)), yellow(1, atBlueAreaE(c.e_m))}) {
      DefenseAreaInvasion rule;
      const auto events = rule.update(facts(3.0, {robot}));
      if (!c.invades) {
        EXPECT_TRUE(events.empty());
        continue;
      }
      ASSERT_EQ(events.size(), 1u);
      const GameEvent& e = events[0];
      EXPECT_EQ(e.type, GameEventType::kDefenseAreaInvasion);
      EXPECT_DOUBLE_EQ(e.time_s, 3.0);
      EXPECT_NEAR(e.invasion_depth_m, c.depth_m, 1e-9);
      EXPECT_EQ(e.fully_inside, c.fully_inside);
      ASSERT_TRUE(e.violator && e.by_team);
      EXPECT_EQ(*e.violator, robot.key);
      EXPECT_EQ(*e.by_team, robot.key.team);
      EXPECT_FALSE(e.victim.has_value());
      EXPECT_TRUE(e.location.isApprox(robot.position_m));
    }
  }
}

TEST(DefenseAreaInvasion, SideOfTheAreaCountsToo) {
  // 30 mm beside the side line y = 1 of the blue area, 0.5 m deep along x.
  DefenseAreaInvasion rule;
  const auto events = rule.update(facts(0.0, {blue(1, Vec2(-4.0, 1.0 + 0.03))}));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].invasion_depth_m, 0.06, 1e-9);
}

TEST(DefenseAreaInvasion, ToleranceShiftsThePartialThreshold) {
  DefenseAreaInvasionConfig config;
  config.tolerance_m = 0.02;  // TIGERs
  DefenseAreaInvasion rule(config);
  EXPECT_TRUE(rule.update(facts(0.0, {blue(1, atBlueAreaE(-kR + 0.019))})).empty());
  EXPECT_EQ(rule.update(facts(0.1, {blue(1, atBlueAreaE(-kR + 0.021))})).size(), 1u);
}

TEST(DefenseAreaInvasion, ParkedHalfInsideForFiveSecondsCountsAtZeroTwoFour) {
  DefenseAreaInvasion rule;
  const auto events = test::run(rule, 0.0, 5.0, 60.0, [](double) {
    return std::vector<RobotObservation>{blue(1, atBlueAreaE(0.0))};
  });
  ASSERT_EQ(events.size(), 3u);
  EXPECT_NEAR(events[0].time_s, 0.0, 1e-9);
  EXPECT_NEAR(events[1].time_s, 2.0, 1e-9);
  EXPECT_NEAR(events[2].time_s, 4.0, 1e-9);
  for (const GameEvent& e : events) EXPECT_NEAR(e.invasion_depth_m, kR, 1e-9);
}

TEST(DefenseAreaInvasion, RecountWorksWithUtimeRoundedClocks) {
  // Frame times as they come off the bus: integer microseconds, 16667 us apart.
  DefenseAreaInvasion rule;
  std::vector<GameEvent> events;
  for (int k = 0; k <= 300; ++k) {
    const double t = utimeToSeconds(k * 16667);
    const auto found = rule.update(facts(t, {blue(1, atBlueAreaE(0.0))}));
    events.insert(events.end(), found.begin(), found.end());
  }
  ASSERT_EQ(events.size(), 3u);
  EXPECT_NEAR(events[1].time_s, 2.0, 0.02);
  EXPECT_NEAR(events[2].time_s, 4.0, 0.02);
}

TEST(DefenseAreaInvasion, LeavingAndComingBackIsANewInvasion) {
  DefenseAreaInvasion rule;
  EXPECT_EQ(rule.update(facts(0.0, {blue(1, atBlueAreaE(0.0))})).size(), 1u);
  EXPECT_TRUE(rule.update(facts(0.5, {blue(1, atBlueAreaE(0.0))})).empty());
  EXPECT_TRUE(rule.update(facts(0.6, {blue(1, atBlueAreaE(-0.5))})).empty()) << "left";
  EXPECT_EQ(rule.update(facts(0.7, {blue(1, atBlueAreaE(0.0))})).size(), 1u) << "back in";
  EXPECT_TRUE(rule.update(facts(2.6, {blue(1, atBlueAreaE(0.0))})).empty())
      << "the 2 s run from the new entry";
  EXPECT_EQ(rule.update(facts(2.7, {blue(1, atBlueAreaE(0.0))})).size(), 1u);
}

// Exit hysteresis 5 mm: a robot that entered must get 5 mm past the entry threshold before
// it has left; entering still happens at the strict threshold.
TEST(DefenseAreaInvasion, ExitHysteresisIgnoresFlickerOnTheLine) {
  DefenseAreaInvasionConfig config;
  config.exit_hysteresis_m = 0.005;
  DefenseAreaInvasion rule(config);
  const double entry_e_m = -kR;
  EXPECT_TRUE(rule.update(facts(0.0, {blue(1, atBlueAreaE(entry_e_m - 0.001))})).empty());
  EXPECT_EQ(rule.update(facts(0.1, {blue(1, atBlueAreaE(entry_e_m + 0.001))})).size(), 1u);
  EXPECT_TRUE(rule.update(facts(0.2, {blue(1, atBlueAreaE(entry_e_m - 0.004))})).empty())
      << "4 mm out: still inside";
  EXPECT_TRUE(rule.update(facts(0.3, {blue(1, atBlueAreaE(entry_e_m + 0.001))})).empty())
      << "no new entry";
  EXPECT_TRUE(rule.update(facts(0.4, {blue(1, atBlueAreaE(entry_e_m - 0.006))})).empty())
      << "6 mm out: left";
  EXPECT_EQ(rule.update(facts(0.5, {blue(1, atBlueAreaE(entry_e_m + 0.001))})).size(), 1u)
      << "a real re-entry";
  // without hysteresis the same path counts three entries
  DefenseAreaInvasion strict;
  int count = 0;
  for (const auto& [t, e] : std::vector<std::pair<double, double>>{
           {0.0, -0.001}, {0.1, 0.001}, {0.2, -0.004}, {0.3, 0.001}, {0.4, -0.006}, {0.5, 0.001}}) {
    const auto found = strict.update(facts(t, {blue(1, atBlueAreaE(entry_e_m + e))}));
    count += static_cast<int>(found.size());
  }
  EXPECT_EQ(count, 3);
}

TEST(DefenseAreaInvasion, AMissingFrameIsNotANewEntry) {
  DefenseAreaInvasion rule;
  EXPECT_EQ(rule.update(facts(0.0, {blue(1, atBlueAreaE(0.0))})).size(), 1u);
  EXPECT_TRUE(rule.update(facts(0.1, {})).empty());
  EXPECT_TRUE(rule.update(facts(0.2, {blue(1, atBlueAreaE(0.0))})).empty());
}

TEST(DefenseAreaInvasion, KeeperIsExemptInItsOwnAreaOnly) {
  DefenseAreaInvasionConfig config;
  config.keeper_id_blue = 0;
  config.keeper_id_yellow = 5;
  DefenseAreaInvasion rule(config);
  EXPECT_TRUE(rule.update(facts(0.0, {blue(0, atBlueAreaE(0.3))})).empty());
  EXPECT_TRUE(rule.update(facts(0.1, {yellow(5, atYellowAreaE(0.3))})).empty());
  EXPECT_EQ(rule.update(facts(0.2, {blue(1, atBlueAreaE(0.3))})).size(), 1u) << "a field player";
  EXPECT_EQ(rule.update(facts(0.3, {yellow(0, atYellowAreaE(0.3))})).size(), 1u)
      << "blue's keeper id is not yellow's";
  EXPECT_EQ(rule.update(facts(0.4, {blue(0, atYellowAreaE(0.3))})).size(), 1u)
      << "a keeper in the opponent's area";
}

TEST(DefenseAreaInvasion, AreasAreConfigurable) {
  const std::vector<RobotObservation> robots = {blue(1, atBlueAreaE(0.0)),
                                                blue(2, atYellowAreaE(0.0))};
  struct Case {
    InvasionAreas areas;
    std::vector<int> ids;
  };
  for (const Case& c : {Case{InvasionAreas::kBoth, {1, 2}}, Case{InvasionAreas::kOwn, {1}},
                        Case{InvasionAreas::kOpponent, {2}}}) {
    SCOPED_TRACE(static_cast<int>(c.areas));
    DefenseAreaInvasionConfig config;
    config.areas = c.areas;
    DefenseAreaInvasion rule(config);
    const auto events = rule.update(facts(0.0, robots));
    ASSERT_EQ(events.size(), c.ids.size());
    for (std::size_t i = 0; i < c.ids.size(); ++i) EXPECT_EQ(events[i].violator->id, c.ids[i]);
  }
}

TEST(DefenseAreaInvasion, ActiveInRunningAndStop) {
  DefenseAreaInvasion rule;
  EXPECT_TRUE(rule.activeIn(GamePhase::kRunning));
  EXPECT_TRUE(rule.activeIn(GamePhase::kStop));
  EXPECT_FALSE(rule.activeIn(GamePhase::kHalt));
}

}  // namespace
}  // namespace navbench::referee
