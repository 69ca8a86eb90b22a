#include "navbench/planner/polygon_union.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace navbench::planner {
namespace {

TEST(PolygonUnion, InsideAnyIsStrictSoBoundariesAreFree) {
  const std::vector<ConvexPolygon> map{ConvexPolygon::rectangle(Vec2(-1, -1), Vec2(1, 1)),
                                       ConvexPolygon::rectangle(Vec2(2, -1), Vec2(3, 1))};
  EXPECT_TRUE(insideAny(Vec2(0, 0), map));
  EXPECT_TRUE(insideAny(Vec2(2.5, 0.5), map));
  EXPECT_FALSE(insideAny(Vec2(1, 0), map));  // on the boundary
  EXPECT_FALSE(insideAny(Vec2(1.5, 0), map));
  EXPECT_FALSE(insideAny(Vec2(0, 0), {}));
}

TEST(PolygonUnion, PointSegmentDistance) {
  EXPECT_DOUBLE_EQ(pointSegmentDistance(Vec2(0, 1), Vec2(-1, 0), Vec2(1, 0)), 1.0);
  EXPECT_DOUBLE_EQ(pointSegmentDistance(Vec2(3, 4), Vec2(-1, 0), Vec2(0, 0)), 5.0);
  EXPECT_DOUBLE_EQ(pointSegmentDistance(Vec2(3, 4), Vec2(0, 0), Vec2(0, 0)), 5.0);
}

TEST(PolygonUnion, NearestPointOutsideOneBoxIsOnItsNearestEdge) {
  const std::vector<ConvexPolygon> map{ConvexPolygon::rectangle(Vec2(-1, -0.2), Vec2(1, 0.2))};
  EXPECT_EQ(nearestPointOutside(Vec2(0, 0.5), map), Vec2(0, 0.5));  // free: itself
  const auto free = nearestPointOutside(Vec2(0.3, 0.1), map);
  ASSERT_TRUE(free);
  EXPECT_NEAR(free->x(), 0.3, 1e-12);
  EXPECT_NEAR(free->y(), 0.2, 1e-5);  // nudged 1 um out
  EXPECT_GT(free->y(), 0.2);
  EXPECT_FALSE(insideAny(*free, map));
}

TEST(PolygonUnion, NearestPointOutsideAvoidsTheOverlapOfTwoPolygons) {
  // Nearest edge of A is at y = 0.2, but a second box covers that edge above the start.
  const std::vector<ConvexPolygon> map{ConvexPolygon::rectangle(Vec2(-1, -0.5), Vec2(1, 0.2)),
                                       ConvexPolygon::rectangle(Vec2(-0.5, 0.0), Vec2(0.5, 1.0))};
  const auto free = nearestPointOutside(Vec2(0, 0.1), map);
  ASSERT_TRUE(free);
  // Candidates: x = +-0.5 at y = 0.2 (distance ~0.51) or y = -0.5 (0.6).
  EXPECT_NEAR(std::abs(free->x()), 0.5, 1e-5);
  EXPECT_NEAR(free->y(), 0.2, 1e-5) << free->transpose();
  for (const auto& p : map) EXPECT_FALSE(p.containsStrictly(*free));
}

}  // namespace
}  // namespace navbench::planner
