#include "navbench/planner/heading.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace navbench::planner {
namespace {

const AngularLimits kLimits{10.0, 20.0};

TEST(HeadingProfile, RestToRestQuarterTurnIsATriangle) {
  // d = pi/2, alpha = 20: peak sqrt(20 * pi/2) = 5.60 < 10, T = 2 sqrt(d / alpha) = 0.56050 s.
  const HeadingProfile p(0.0, 0.0, M_PI / 2, kLimits);
  EXPECT_NEAR(p.duration(), 2.0 * std::sqrt(M_PI / 2 / 20.0), 1e-12);
  EXPECT_NEAR(p.duration(), 0.560499, 1e-6);
  EXPECT_NEAR(p.headingAt(p.duration()), M_PI / 2, 1e-12);
  EXPECT_NEAR(p.yawRateAt(p.duration() / 2), std::sqrt(20.0 * M_PI / 2), 1e-9);
  EXPECT_DOUBLE_EQ(p.yawRateAt(p.duration() + 1.0), 0.0);
}

TEST(HeadingProfile, TurnsTheShortWayAcrossPi) {
  // 3.0 -> -3.0 is +0.28319 rad through pi, not -6 rad.
  const HeadingProfile p(3.0, 0.0, -3.0, kLimits);
  EXPECT_NEAR(p.turn(), 2.0 * M_PI - 6.0, 1e-12);
  EXPECT_NEAR(p.headingAt(p.duration()), -3.0, 1e-12);
  for (double t = 0.0; t <= p.duration(); t += 0.01) {
    EXPECT_GT(p.headingAt(t), -M_PI);
    EXPECT_LE(p.headingAt(t), M_PI);
  }
}

TEST(HeadingProfile, SpinningFastTheLongWayRoundIsQuicker) {
  // At +10 rad/s toward a target 0.5 rad behind:
  //  long way, +2pi - 0.5 = 5.7832 rad: cruise then brake 0.5 s (2.5 rad) -> 0.3283 + 0.5 s;
  //  short way: brake 0.5 s (+2.5 rad), then 3.0 rad back rest to rest, 2 sqrt(3/20) s.
  const HeadingProfile p(0.0, 10.0, -0.5, kLimits);
  EXPECT_NEAR(p.turn(), 2.0 * M_PI - 0.5, 1e-12);
  EXPECT_NEAR(p.duration(), (2.0 * M_PI - 0.5 - 2.5) / 10.0 + 0.5, 1e-9);
  EXPECT_LT(p.duration(), 0.5 + 2.0 * std::sqrt(3.0 / 20.0));
}

TEST(HeadingProfile, CommandIsTheRateOneCycleAhead) {
  // From rest the profile accelerates at alpha: 20 rad/s^2 * (1/60) s.
  EXPECT_NEAR(headingCommand(0.0, 0.0, 1.0, kLimits, 1.0 / 60.0), 20.0 / 60.0, 1e-12);
  EXPECT_NEAR(headingCommand(0.0, 0.0, -1.0, kLimits, 1.0 / 60.0), -20.0 / 60.0, 1e-12);
  EXPECT_DOUBLE_EQ(headingCommand(0.7, 0.0, 0.7, kLimits, 1.0 / 60.0), 0.0);
  // Equivalent targets differing by 2 pi give the same command.
  EXPECT_NEAR(headingCommand(0.2, 1.0, 1.0 + 2.0 * M_PI, kLimits, 0.02),
              headingCommand(0.2, 1.0, 1.0, kLimits, 0.02), 1e-12);
}

TEST(HeadingProfile, RandomProfilesRespectLimitsAndArrive) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-10.0, 10.0), rate(-10.0, 10.0);
  for (int i = 0; i < 2000; ++i) {
    const double h0 = angle(rng), w0 = rate(rng), h1 = angle(rng);
    const HeadingProfile p(h0, w0, h1, kLimits);
    EXPECT_NEAR(wrapAngle(p.headingAt(p.duration()) - h1), 0.0, 1e-9);
    EXPECT_NEAR(p.yawRateAt(p.duration()), 0.0, 1e-9);
    EXPECT_LE(std::abs(p.turn()), 3.0 * M_PI);
    for (double t = 0.0; t < p.duration(); t += 0.013) {
      EXPECT_LE(std::abs(p.yawRateAt(t)), 10.0 + 1e-9);
    }
  }
}

TEST(HeadingProfile, RejectsBadInput) {
  EXPECT_THROW(HeadingProfile(0.0, 0.0, 1.0, AngularLimits{0.0, 20.0}), std::invalid_argument);
  EXPECT_THROW(HeadingProfile(0.0, 0.0, 1.0, AngularLimits{10.0, -1.0}), std::invalid_argument);
  EXPECT_THROW(HeadingProfile(std::nan(""), 0.0, 1.0, kLimits), std::invalid_argument);
}

}  // namespace
}  // namespace navbench::planner
