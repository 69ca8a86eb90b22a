#include "navbench/referee/frame.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_util.hpp"

namespace navbench::referee {
namespace {

using test::blue;
using test::yellow;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Frame, SanitizeDropsWhatCannotBeJudged) {
  RefereeFrame frame;
  frame.time_s = 1.0;
  frame.robots = {blue(1, {0, 0}),  blue(2, {kNaN, 0}), yellow(3, {0, 0}, {0, kInf}),
                  blue(-1, {1, 1}), blue(1, {2, 2}),  // duplicate of the first
                  yellow(4, {1, 0})};
  frame.ball_position_m = Vec2(kInf, 0);
  const SanitizedFrame clean = sanitize(frame);
  ASSERT_EQ(clean.frame.robots.size(), 2u);
  EXPECT_EQ(clean.frame.robots[0].key.id, 1);
  EXPECT_TRUE(clean.frame.robots[0].position_m.isZero()) << "the first of a duplicate is kept";
  EXPECT_EQ(clean.frame.robots[1].key.id, 4);
  EXPECT_FALSE(clean.frame.ball_position_m.has_value());
  ASSERT_EQ(clean.rejections.size(), 5u);
  EXPECT_EQ(clean.rejections[0].reason, RejectReason::kNonFinitePosition);
  EXPECT_EQ(clean.rejections[0].robot->id, 2);
  EXPECT_EQ(clean.rejections[1].reason, RejectReason::kNonFiniteVelocity);
  EXPECT_EQ(clean.rejections[2].reason, RejectReason::kNegativeRobotId);
  EXPECT_EQ(clean.rejections[3].reason, RejectReason::kDuplicateRobot);
  EXPECT_EQ(clean.rejections[4].reason, RejectReason::kNonFiniteBall);
  EXPECT_FALSE(clean.rejections[4].robot.has_value());
}

TEST(Frame, FactsHoldSpeedsAreaDistancesAndContacts) {
  RefereeFrame frame;
  frame.time_s = 5.0;
  // Given out of order: facts are sorted by key.
  frame.robots = {yellow(0, {0.198, 0}, {0, -1}), blue(2, {-3.5, 0.5}, {3, 4}), blue(1, {0, 0}),
                  yellow(1, {0.3, 0})};
  GameControllerState game;
  game.phase = GamePhase::kStop;
  game.phase_since_s = 4.0;
  const FrameFacts f = computeFacts(frame, game, FieldGeometry{});
  EXPECT_DOUBLE_EQ(f.time_s, 5.0);
  EXPECT_EQ(f.phase, GamePhase::kStop);
  EXPECT_DOUBLE_EQ(f.timeInPhase_s(), 1.0);
  ASSERT_EQ(f.robots.size(), 4u);
  EXPECT_EQ(f.robots[0].key, (RobotKey{Team::kBlue, 1}));
  EXPECT_EQ(f.robots[1].key, (RobotKey{Team::kBlue, 2}));
  EXPECT_EQ(f.robots[2].key, (RobotKey{Team::kYellow, 0}));
  EXPECT_EQ(f.robots[3].key, (RobotKey{Team::kYellow, 1}));
  EXPECT_DOUBLE_EQ(f.robots[1].speed_mps, 5.0);
  EXPECT_NEAR(f.robots[1].ownAreaE(), 0.0, 1e-12) << "on the blue area's front line";
  EXPECT_NEAR(f.robots[1].opponentAreaE(), -(3.5 + 3.5), 1e-12);
  EXPECT_NEAR(f.robots[3].ownAreaE(), -(3.5 - 0.3), 1e-12);
  // Contacts within 0.198 m: blue 1 - yellow 0 (exactly 0.198) and yellow 0 - yellow 1.
  ASSERT_EQ(f.contacts.size(), 2u);
  EXPECT_EQ(f.contacts[0].a, 0u);
  EXPECT_EQ(f.contacts[0].b, 2u);
  EXPECT_NEAR(f.contacts[0].distance_m, 0.198, 1e-12);
  EXPECT_EQ(f.contacts[1].a, 2u);
  EXPECT_EQ(f.contacts[1].b, 3u);
}

TEST(Frame, RejectReasonsHaveNames) {
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    EXPECT_STRNE(rejectReasonName(static_cast<RejectReason>(i)), "unknown");
  }
}

}  // namespace
}  // namespace navbench::referee
