#include "navbench/planner/obstacles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "navbench/planner/visibility_graph.hpp"

namespace navbench::planner {
namespace {

TEST(StaticCircle, SignedDistance) {
  const StaticCircle c{Vec2(1, 1), 0.5};
  EXPECT_DOUBLE_EQ(c.distance(Vec2(3, 1)), 1.5);
  EXPECT_DOUBLE_EQ(c.distance(Vec2(1, 1)), -0.5);
  EXPECT_DOUBLE_EQ(c.inflated(0.1).distance(Vec2(3, 1)), 1.4);
}

TEST(StaticRectangle, SignedDistanceOutsideInsideAndCorner) {
  const StaticRectangle r{Vec2(-1, -0.5), Vec2(1, 0.5)};
  EXPECT_DOUBLE_EQ(r.distance(Vec2(2, 0)), 1.0);     // beside an edge
  EXPECT_DOUBLE_EQ(r.distance(Vec2(0, 0.2)), -0.3);  // inside, nearest edge on top
  EXPECT_DOUBLE_EQ(r.distance(Vec2(4, 4.5)), 5.0);   // off a corner: 3-4-5
  EXPECT_DOUBLE_EQ(r.distance(Vec2(1, 0.5)), 0.0);   // on the corner
}

TEST(StaticRectangle, InflationRoundsTheCorners) {
  const StaticRectangle r = StaticRectangle{Vec2(0, 0), Vec2(1, 1)}.inflated(0.2);
  EXPECT_NEAR(r.distance(Vec2(1.2, 0.5)), 0.0, 1e-12);
  // Diagonally off the corner the boundary is the arc, not the square corner.
  const Vec2 arc = Vec2(1, 1) + 0.2 * Vec2(1, 1).normalized();
  EXPECT_NEAR(r.distance(arc), 0.0, 1e-12);
  EXPECT_LT(r.distance(Vec2(1.13, 1.13)), 0.0);
  EXPECT_GT(r.distance(Vec2(1.16, 1.16)), 0.0);
}

TEST(MovingCircle, MovesUntilTheHorizonThenStays) {
  const MovingCircle m{Vec2(0, 0), Vec2(1, 0), 0.1, 0.8};
  EXPECT_TRUE(m.centerAt(0.5).isApprox(Vec2(0.5, 0)));
  EXPECT_TRUE(m.centerAt(2.0).isApprox(Vec2(0.8, 0)));
  EXPECT_TRUE(m.centerAt(-1.0).isApprox(Vec2(0, 0)));
  EXPECT_NEAR(m.distance(Vec2(0.5, 1), 0.5), 0.9, 1e-12);
}

TEST(ObstacleSet, InflatesByTheRobotRadiusOnce) {
  ObstacleSet set(0.09);
  set.add(StaticCircle{Vec2(0, 0), 0.09});
  set.add(StaticRectangle{Vec2(2, -1), Vec2(3, 1)});
  set.add(MovingCircle{Vec2(-2, 0), Vec2(0, 1), 0.09, 1.0});
  EXPECT_NEAR(set.circles()[0].radius_m, 0.18, 1e-15);
  EXPECT_NEAR(set.rectangles()[0].corner_radius_m, 0.09, 1e-15);
  EXPECT_NEAR(set.movingCircles()[0].radius_m, 0.18, 1e-15);
  EXPECT_NEAR(set.distance(Vec2(1, 0), 0.0), 0.82, 1e-12);    // circle: 1 - 0.18
  EXPECT_NEAR(set.distance(Vec2(1.5, 0), 0.0), 0.41, 1e-12);  // rectangle: 0.5 - 0.09
  // The moving robot is at (-2, 1) after 1 s.
  EXPECT_NEAR(set.distance(Vec2(-2, 1.5), 1.0), 0.32, 1e-12);
  EXPECT_TRUE(set.collides(Vec2(0.1, 0), 0.0));
  EXPECT_EQ(set.size(), 3U);
}

TEST(ObstacleSet, EmptyIsInfinitelyFar) {
  const ObstacleSet set(0.09);
  EXPECT_TRUE(std::isinf(set.distance(Vec2::Zero(), 0.0)));
  EXPECT_THROW(ObstacleSet(-0.1), std::invalid_argument);
}

TEST(PlannedCircle, InterpolatesBetweenSamplesAndHoldsTheEnds) {
  const PlannedCircle p{
      {{0.0, Vec2(0, 0)}, {1.0, Vec2(1, 0)}, {1.0, Vec2(1, 1)}, {3.0, Vec2(1, 3)}}, 0.1};
  EXPECT_TRUE(p.centerAt(-1.0).isApprox(Vec2(0, 0)));
  EXPECT_TRUE(p.centerAt(0.25).isApprox(Vec2(0.25, 0)));
  // Two samples at the same instant: from then on the later one holds.
  EXPECT_TRUE(p.centerAt(1.0).isApprox(Vec2(1, 1)));
  EXPECT_TRUE(p.centerAt(2.0).isApprox(Vec2(1, 2)));
  EXPECT_TRUE(p.centerAt(10.0).isApprox(Vec2(1, 3)));
  EXPECT_NEAR(p.distance(Vec2(0.25, 1.0), 0.25), 0.9, 1e-12);
  EXPECT_NEAR(p.inflated(0.09).distance(Vec2(1.0, 3.5), 7.0), 0.31, 1e-12);
}

TEST(ObstacleSet, PlannedCirclesAreInflatedOnceAndValidated) {
  ObstacleSet set(0.09);
  set.add(PlannedCircle{{{0.0, Vec2(0, 0)}, {2.0, Vec2(2, 0)}}, 0.09});
  ASSERT_EQ(set.plannedCircles().size(), 1U);
  EXPECT_EQ(set.size(), 1U);
  EXPECT_NEAR(set.plannedCircles()[0].radius_m, 0.18, 1e-15);
  EXPECT_NEAR(set.distance(Vec2(1.0, 0.5), 1.0), 0.32, 1e-12);  // centre (1, 0) at 1 s
  EXPECT_NEAR(set.distance(Vec2(1.0, 0.5), 0.0), std::hypot(1.0, 0.5) - 0.18, 1e-12);
  EXPECT_THROW(set.add(PlannedCircle{{}, 0.09}), std::invalid_argument);
  EXPECT_THROW(set.add(PlannedCircle{{{1.0, Vec2(0, 0)}, {0.5, Vec2(1, 0)}}, 0.09}),
               std::invalid_argument);
  EXPECT_THROW(set.add(PlannedCircle{{{0.0, Vec2(NAN, 0)}}, 0.09}), std::invalid_argument);
  EXPECT_EQ(set.size(), 1U);
}

TEST(ObstacleSet, PlannedCirclesBecomePolygonsAtTheQueryTime) {
  ObstacleSet set(0.09);
  set.add(PlannedCircle{{{0.0, Vec2(0, 0)}, {1.0, Vec2(2, 0)}}, 0.09});
  VisibilityGraphParams params;
  params.vertex_margin_m = 0.0;
  const auto at_half = obstaclePolygons(set, 0.5, params);
  ASSERT_EQ(at_half.size(), 1U);
  EXPECT_TRUE(at_half[0].boundingCenter().isApprox(Vec2(1, 0), 1e-12));
  EXPECT_TRUE(at_half[0].containsStrictly(Vec2(1.17, 0)));
  EXPECT_FALSE(at_half[0].containsStrictly(Vec2(0, 0)));
}

}  // namespace
}  // namespace navbench::planner
