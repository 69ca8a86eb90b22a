#include "navbench/planner/clearance_space.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace navbench::planner {
namespace {

const Box kBox{Vec2(-4, -3), Vec2(4, 3)};

TEST(ClearanceSpace, RequiredClearanceShrinksNearTheEndpoints) {
  ObstacleSet obstacles(0.0);
  obstacles.add(StaticCircle{Vec2(0, 0), 0.5});
  const ClearanceSpace space(obstacles, kBox, 0.001, 0.03, {Vec2(0.51, 0.0)});
  EXPECT_DOUBLE_EQ(space.required(Vec2(2, 2)), 0.03);
  EXPECT_NEAR(space.required(Vec2(0.52, 0.0)), 0.01, 1e-12);  // 1 cm from the endpoint
  EXPECT_DOUBLE_EQ(space.required(Vec2(0.51, 0.0)), 0.001);   // never below the margin
  EXPECT_TRUE(space.valid(Vec2(0.51, 0.0)));                  // 1 cm clear: enough at the endpoint
  EXPECT_FALSE(space.valid(Vec2(0.0, 0.52)));   // 2 cm clear, 3 cm required away from it
  EXPECT_FALSE(space.valid(Vec2(3.999, 0.0)));  // the box counts as an obstacle
}

TEST(ClearanceSpace, SegmentsAreCheckedAllTheWayAndCountTheirQueries) {
  ObstacleSet obstacles(0.0);
  obstacles.add(StaticCircle{Vec2(0, 0), 0.5});
  const ClearanceSpace space(obstacles, kBox, 0.001);
  EXPECT_TRUE(space.segmentValid(Vec2(-2, 1), Vec2(2, 1)));
  const long before = space.work();
  EXPECT_FALSE(space.segmentValid(Vec2(-2, 0.4), Vec2(2, 0.4)));
  EXPECT_GT(space.work(), before);
  // Blocked at x = -0.3: the valid part ends short of where the chord enters the disc.
  const double fraction = space.validFraction(Vec2(-2, 0.4), Vec2(2, 0.4));
  EXPECT_GT(fraction, 0.0);
  EXPECT_LT(-2.0 + 4.0 * fraction, -0.3);
  // The minimum step for discs of 0.5 m capped at 0.1 m: 2 sqrt(2 * 0.1 * 0.001 + 1e-6).
  EXPECT_NEAR(space.minStep(), 2.0 * std::sqrt(2e-4 + 1e-6), 1e-15);
}

TEST(ClearanceSpace, AnAcceptedSegmentNeverEntersAnObstacle) {
  // Seeded: random discs and segments; every accepted segment, sampled every millimetre,
  // stays out of every disc (the stepping argument of the constructor).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), rad(0.09, 0.3);
  int accepted = 0;
  for (int i = 0; i < 300; ++i) {
    ObstacleSet obstacles(0.0);
    for (int k = 0; k < 5; ++k) obstacles.add(StaticCircle{Vec2(pos(rng), pos(rng)), rad(rng)});
    const ClearanceSpace space(obstacles, kBox, 0.001);
    const Vec2 a(pos(rng), pos(rng));
    const Vec2 b(pos(rng), pos(rng));
    if (!space.segmentValid(a, b)) continue;
    ++accepted;
    const double length = (b - a).norm();
    for (double s = 0.0; s <= length; s += 0.001) {
      ASSERT_GE(obstacles.distance(a + (b - a) * (s / length), 0.0), 0.0) << i;
    }
  }
  EXPECT_GT(accepted, 30);
}

TEST(RoundingRadius, IsTheSmallestDiscOfAnyObstacle) {
  ObstacleSet obstacles(0.09);
  EXPECT_EQ(roundingRadius(obstacles), std::numeric_limits<double>::infinity());
  obstacles.add(StaticRectangle{Vec2(0, 0), Vec2(1, 1)});  // rounded by the robot radius
  obstacles.add(StaticCircle{Vec2(3, 3), 0.2});
  EXPECT_DOUBLE_EQ(roundingRadius(obstacles), 0.09);
}

}  // namespace
}  // namespace navbench::planner
