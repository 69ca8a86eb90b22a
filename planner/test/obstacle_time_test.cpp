#include "navbench/planner/obstacle_time.hpp"

#include <gtest/gtest.h>

namespace navbench::planner {
namespace {

TEST(AdvancedBy, ObstaclesSeenFromLaterWithTheirOwnClock) {
  ObstacleSet set(0.1);
  set.add(StaticCircle{Vec2(5, 5), 0.1});
  set.add(MovingCircle{Vec2(0, 0), Vec2(1, 0), 0.1, 0.8});
  set.add(PlannedCircle{{{0.0, Vec2(0, 2), Vec2::Zero(), Vec2::Zero()},
                         {1.0, Vec2(1, 2), Vec2::Zero(), Vec2::Zero()}},
                        0.1});
  const ObstacleSet later = advancedBy(set, 0.5);
  EXPECT_EQ(later.size(), set.size());
  // At its t = 0, the moving robot is where it was at 0.5 s, and stops 0.3 s later.
  EXPECT_TRUE(later.movingCircles()[0].centerAt(0.0).isApprox(Vec2(0.5, 0)));
  EXPECT_TRUE(later.movingCircles()[0].centerAt(1.0).isApprox(Vec2(0.8, 0)));
  EXPECT_TRUE(later.plannedCircles()[0].centerAt(0.0).isApprox(Vec2(0.5, 2)));
  // Nothing inflates twice.
  for (const Vec2& p : {Vec2(5, 5.3), Vec2(0.8, 0.25), Vec2(1.0, 2.1)}) {
    EXPECT_DOUBLE_EQ(later.distance(p, 0.3), set.distance(p, 0.8));
  }
}

TEST(TrajectoryTail, IsThePathAfterT0) {
  const auto path = TrajectoryPath::through({Vec2::Zero(), Vec2::Zero()}, {},
                                            {Vec2(2, 0), Vec2::Zero()}, {3.0, 3.0, 3.0});
  const TrajectoryTail tail{&path, 0.5};
  EXPECT_DOUBLE_EQ(tail.duration(), path.duration() - 0.5);
  EXPECT_EQ(tail.position(0.25), path.position(0.75));
  EXPECT_EQ((TrajectoryTail{&path, 99.0}).duration(), 0.0);
}

TEST(SweptObstacles, MovingRobotsBecomeStaticCopiesAlongTheirPrediction) {
  ObstacleSet set(0.0);
  set.add(StaticRectangle{Vec2(3, 3), Vec2(4, 4)});
  set.add(MovingCircle{Vec2(0, 0), Vec2(1, 0), 0.1, 0.25});  // stops at x = 0.25
  const ObstacleSet swept = sweptObstacles(set, 0.8, 0.1);
  EXPECT_TRUE(swept.movingCircles().empty());
  EXPECT_EQ(swept.rectangles().size(), 1u);
  // Copies at 0, 0.1, 0.2 and the end of its own horizon, 0.25.
  ASSERT_EQ(swept.circles().size(), 4u);
  EXPECT_TRUE(swept.circles().back().center_m.isApprox(Vec2(0.25, 0)));
  EXPECT_LT(swept.distance(Vec2(0.15, 0.0), 0.0), 0.0);
}

}  // namespace
}  // namespace navbench::planner
