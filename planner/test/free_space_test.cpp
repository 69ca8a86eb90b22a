#include "navbench/planner/free_space.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace navbench::planner {
namespace {

TEST(Box, InsideDistanceAndClamp) {
  const Box box{Vec2(-2, -1), Vec2(2, 1)};
  EXPECT_DOUBLE_EQ(box.insideDistance(Vec2(0, 0)), 1.0);
  EXPECT_DOUBLE_EQ(box.insideDistance(Vec2(1.5, 0.2)), 0.5);
  EXPECT_DOUBLE_EQ(box.insideDistance(Vec2(3, 0)), -1.0);
  EXPECT_TRUE(box.contains(Vec2(2, 1)));
  EXPECT_FALSE(box.contains(Vec2(2.001, 0)));
  EXPECT_EQ(box.clamp(Vec2(5, -5), 0.1), Vec2(1.9, -0.9));
  // Division B: 9 x 6 m plus 0.3 m of run-off on every side.
  const Box field = planningBox(FieldGeometry::divisionB());
  EXPECT_NEAR(field.hi_m.x(), 4.8, 1e-12);
  EXPECT_NEAR(field.lo_m.y(), -3.3, 1e-12);
}

TEST(FreeSpace, ClearanceIsTheNearestObstacleOrSideOfTheBounds) {
  ObstacleSet obstacles(0.0);
  obstacles.add(StaticCircle{Vec2(0, 0), 0.5});
  const FreeSpace open(obstacles, 0.0, 0.1);
  EXPECT_DOUBLE_EQ(open.clearance(Vec2(2, 0)), 1.5);
  EXPECT_TRUE(open.isFree(Vec2(0.61, 0)));
  EXPECT_FALSE(open.isFree(Vec2(0.59, 0)));  // free needs the 0.1 m margin
  const FreeSpace boxed(obstacles, 0.0, 0.1, Box{Vec2(-3, -3), Vec2(2.2, 3)});
  EXPECT_NEAR(boxed.clearance(Vec2(2, 0)), 0.2, 1e-12);  // the side, not the circle
  EXPECT_EQ(boxed.intoBounds(Vec2(5, 0), 0.2), Vec2(2.0, 0));
  EXPECT_EQ(open.intoBounds(Vec2(5, 0), 0.2), Vec2(5, 0));
}

TEST(NearestFree, AFreePointIsItself) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticCircle{Vec2(0, 0), 0.2});
  EXPECT_EQ(nearestFree(FreeSpace(obstacles, 0.0, 0.02), Vec2(1, 1), {}), Vec2(1, 1));
}

TEST(NearestFree, RingsFindTheClearestPointJustOutside) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticCircle{Vec2(0, 0), 0.2});  // inflated 0.29
  const FreeSpace space(obstacles, 0.0, 0.02);
  const auto free = nearestFree(space, Vec2(0.1, 0.0), {});
  ASSERT_TRUE(free);
  // Straight out along +x to 0.29 + 0.02, on the 1 cm ring grid.
  EXPECT_NEAR(free->x(), 0.31, 0.011);
  EXPECT_NEAR(free->y(), 0.0, 0.02);
  EXPECT_GE(obstacles.distance(*free, 0.0), 0.02);
  NearestFreeSearch short_reach;
  short_reach.rings.max_radius_m = 0.1;
  EXPECT_FALSE(nearestFree(space, Vec2(0.0, 0.0), short_reach));
}

TEST(NearestFree, FirstPickTakesTheFirstFreeDirectionCounterClockwiseFromX) {
  // From (0.02, 0.025) inside a disc of radius 5 cm, with four directions per ring, the first
  // ring with a free point is r = 3 cm: +x at (0.05, 0.025) clears the disc by 5.9 mm, +y at
  // (0.02, 0.055) by 8.5 mm; -x and -y are still inside.
  ObstacleSet obstacles(0.0);
  obstacles.add(StaticCircle{Vec2(0, 0), 0.05});
  const FreeSpace space(obstacles, 0.0, 0.005);
  NearestFreeSearch search;
  search.rings.min_points = search.rings.max_points = 4;
  search.rings.pick = RingSearch::Pick::kFirst;
  const auto first = nearestFree(space, Vec2(0.02, 0.025), search);
  ASSERT_TRUE(first);
  EXPECT_TRUE(first->isApprox(Vec2(0.05, 0.025), 1e-9)) << first->transpose();
  search.rings.pick = RingSearch::Pick::kClearest;
  const auto clearest = nearestFree(space, Vec2(0.02, 0.025), search);
  ASSERT_TRUE(clearest);
  EXPECT_NEAR(clearest->x(), 0.02, 1e-9);
  EXPECT_NEAR(clearest->y(), 0.055, 1e-9);
}

TEST(NearestFree, PolygonsFirstGiveTheExactBoundaryPoint) {
  ObstacleSet obstacles(0.0);
  obstacles.add(StaticRectangle{Vec2(-1, -0.2), Vec2(1, 0.2)});
  const FreeSpace space(obstacles, 0.0, 0.001);
  NearestFreeSearch search;
  search.polygons = VisibilityGraphParams{8, 0.01};  // the box grown by 1 cm
  search.rings.max_radius_m = 0.0;
  const auto free = nearestFree(space, Vec2(0.0, 0.15), search);
  ASSERT_TRUE(free);
  EXPECT_NEAR(free->x(), 0.0, 1e-9);
  EXPECT_NEAR(free->y(), 0.21, 1e-5);
  // Without the polygon stage and the rings there is nothing to find.
  search.polygons.reset();
  EXPECT_FALSE(nearestFree(space, Vec2(0.0, 0.15), search));
}

TEST(NearestFree, ABoundedSpaceMovesThePointInsideFirst) {
  const ObstacleSet none(0.0);
  const FreeSpace space(none, 0.0, 0.001, Box{Vec2(-1, -1), Vec2(1, 1)});
  NearestFreeSearch search;
  search.bounds_inset_m = 0.002;
  const auto free = nearestFree(space, Vec2(3, 0.5), search);
  ASSERT_TRUE(free);
  EXPECT_EQ(*free, Vec2(0.998, 0.5));
}

TEST(NearestFree, RingsArePlacedWithTheirSpacingAndCount) {
  // A disc of radius 1 around the point: the first free ring is the first beyond 1 + margin.
  // Near rings are 1 cm apart up to 0.5 m, then 5 cm: 0.5, 0.55, ..., 1.0, 1.05.
  ObstacleSet obstacles(0.0);
  obstacles.add(StaticCircle{Vec2(0, 0), 1.0});
  const auto free = nearestFree(FreeSpace(obstacles, 0.0, 0.01), Vec2(0, 0), {});
  ASSERT_TRUE(free);
  EXPECT_NEAR(free->norm(), 1.05, 1e-9);
}

}  // namespace
}  // namespace navbench::planner
