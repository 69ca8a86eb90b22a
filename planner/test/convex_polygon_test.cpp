#include "navbench/planner/convex_polygon.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace navbench::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(ConvexPolygon, BoundaryIsNotInside) {
  const auto box = ConvexPolygon::rectangle(Vec2(0, 0), Vec2(2, 1));
  EXPECT_TRUE(box.containsStrictly(Vec2(1, 0.5)));
  EXPECT_FALSE(box.containsStrictly(Vec2(2, 0.5)));
  EXPECT_FALSE(box.containsStrictly(Vec2(0, 0)));
  EXPECT_FALSE(box.containsStrictly(Vec2(3, 0.5)));
}

TEST(ConvexPolygon, CircumscribingContainsTheCircle) {
  const auto poly = ConvexPolygon::circumscribing(Vec2(1, -1), 0.5, 8);
  ASSERT_EQ(poly.size(), 8U);
  for (int i = 0; i < 360; ++i) {
    const double a = i * kPi / 180.0;
    EXPECT_TRUE(poly.containsStrictly(Vec2(1, -1) + 0.499 * Vec2(std::cos(a), std::sin(a))));
  }
  // The edges are tangent: the edge midpoints lie on the circle.
  const Vec2 mid = 0.5 * (poly.vertex(0) + poly.vertex(1));
  EXPECT_NEAR((mid - Vec2(1, -1)).norm(), 0.5, 1e-12);
}

TEST(ConvexPolygon, SegmentInteriorTests) {
  const auto box = ConvexPolygon::rectangle(Vec2(0, 0), Vec2(1, 1));
  double lo = 0, hi = 0;
  ASSERT_TRUE(box.interiorInterval(Vec2(-1, 0.5), Vec2(2, 0.5), lo, hi));
  EXPECT_NEAR(lo, 1.0 / 3.0, 1e-6);
  EXPECT_NEAR(hi, 2.0 / 3.0, 1e-6);
  EXPECT_FALSE(box.segmentCrossesInterior(Vec2(-1, 1), Vec2(2, 1)));        // along an edge
  EXPECT_FALSE(box.segmentCrossesInterior(Vec2(0, 0), Vec2(1, 0)));         // an edge itself
  EXPECT_FALSE(box.segmentCrossesInterior(Vec2(-1, 1), Vec2(1, -1)));       // touches a corner
  EXPECT_TRUE(box.segmentCrossesInterior(Vec2(0, 0), Vec2(1, 1)));          // the diagonal
  EXPECT_FALSE(box.segmentCrossesInterior(Vec2(-1, 2), Vec2(-0.5, 3)));     // far away
  EXPECT_TRUE(box.segmentCrossesInterior(Vec2(0.5, 0.5), Vec2(0.6, 0.5)));  // fully inside
}

TEST(ConvexPolygon, RejectsNonConvexOrClockwise) {
  EXPECT_THROW(ConvexPolygon::fromVertices({Vec2(0, 0), Vec2(0, 1), Vec2(1, 1), Vec2(1, 0)}),
               std::invalid_argument);
  EXPECT_THROW(ConvexPolygon::fromVertices({Vec2(0, 0), Vec2(1, 0)}), std::invalid_argument);
  EXPECT_THROW(ConvexPolygon::circumscribing(Vec2::Zero(), 1.0, 2), std::invalid_argument);
}

}  // namespace
}  // namespace navbench::planner
