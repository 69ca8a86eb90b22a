#include "navbench/planner/delay_margin.hpp"

#include <gtest/gtest.h>

namespace navbench::planner {
namespace {

const MotionLimits kLimits{3.0, 3.0, 3.0};

TEST(DelayMargin, StoppingExcessIsTheReactionDistancePlusTheBrakingShortfall) {
  // 2 m/s, 0.082 s late, then 0.4 of 3 m/s^2: 0.164 m + 4 / 2 * (2.5 - 1) / 3 = 1.164 m.
  EXPECT_NEAR(delayStoppingExcess(2.0, 0.082, 0.4, 3.0), 1.164, 1e-12);
  // Full braking leaves only the reaction distance; rest or moving away adds nothing.
  EXPECT_NEAR(delayStoppingExcess(2.0, 0.082, 1.0, 3.0), 0.164, 1e-12);
  EXPECT_EQ(delayStoppingExcess(0.0, 0.082, 0.4, 3.0), 0.0);
  EXPECT_EQ(delayStoppingExcess(-1.0, 0.082, 0.4, 3.0), 0.0);
}

TEST(DelayMargin, GrowsEachStaticRectangleByTheSpeedClosingOnIt) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticRectangle{Vec2(3.5, -1.0), Vec2(4.5, 1.0)});
  obstacles.add(StaticCircle{Vec2(0.0, 2.0), 0.2});
  const DelayMarginParams p;  // 0.082 s, 0.4
  const Vec2 at(2.0, 0.0);
  const auto distance = [&](const Vec2& v) {
    return withDelayMargin(obstacles, {at, v}, p, kLimits).rectangles().at(0).distance(at);
  };
  // Head-on at 2 m/s: 1.5 m to the box, less the robot radius and the 1.164 m excess.
  EXPECT_NEAR(distance(Vec2(2.0, 0.0)), 1.5 - 0.09 - 1.164, 1e-12);
  // Diagonal (1, 1): only the 1 m/s toward the box counts, 0.082 + 1.5 / 6 = 0.332 m.
  EXPECT_NEAR(distance(Vec2(1.0, 1.0)), 1.5 - 0.09 - 0.332, 1e-12);
  // Along the box's face or away from it: unchanged.
  EXPECT_NEAR(distance(Vec2(0.0, 2.0)), 1.5 - 0.09, 1e-12);
  EXPECT_NEAR(distance(Vec2(-2.0, 0.0)), 1.5 - 0.09, 1e-12);
  // Circles (robots, the ball) are not static walls: unchanged, whatever the speed.
  const ObstacleSet grown = withDelayMargin(obstacles, {at, Vec2(0.0, 3.0)}, p, kLimits);
  ASSERT_EQ(grown.circles().size(), 1u);
  EXPECT_NEAR(grown.distance(Vec2(0.0, 1.0), 0.0), 1.0 - 0.29, 1e-12);
  EXPECT_EQ(grown.robotRadius(), 0.09);
}

TEST(DelayMargin, MovingAndPlannedObstaclesAreKeptAsTheyAre) {
  ObstacleSet obstacles(0.09);
  obstacles.add(MovingCircle{Vec2(1, 0), Vec2(0, 1), 0.09, 0.8});
  obstacles.add(PlannedCircle{{{0.0, Vec2(2, 0), Vec2::Zero(), Vec2::Zero()}}, 0.09});
  const ObstacleSet grown =
      withDelayMargin(obstacles, {Vec2::Zero(), Vec2(3.0, 0.0)}, DelayMarginParams{}, kLimits);
  for (const double t_s : {0.0, 0.4, 2.0}) {
    for (const Vec2& p : {Vec2(0.5, 0.0), Vec2(1.5, 0.3), Vec2(2.0, 0.2)}) {
      EXPECT_DOUBLE_EQ(grown.distance(p, t_s), obstacles.distance(p, t_s));
    }
  }
}

}  // namespace
}  // namespace navbench::planner
