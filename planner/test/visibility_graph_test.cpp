#include "navbench/planner/visibility_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace navbench::planner {
namespace {

double pathLength(const std::vector<Vec2>& points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

TEST(VisibilityGraph, EmptyMapIsTheStraightLine) {
  const auto path = planVisibilityPath(Vec2(-3, -1), Vec2(2, 2), {});
  ASSERT_EQ(path.status, PathStatus::kFound);
  ASSERT_EQ(path.waypoints_m.size(), 2U);
  EXPECT_NEAR(path.length_m, std::hypot(5.0, 3.0), 1e-12);
}

TEST(VisibilityGraph, AroundOneSquare) {
  const std::vector<ConvexPolygon> map{ConvexPolygon::rectangle(Vec2(-0.5, -0.5), Vec2(0.5, 0.5))};
  const auto path = planVisibilityPath(Vec2(-2, 0), Vec2(2, 0), map);
  ASSERT_EQ(path.status, PathStatus::kFound);
  // Over two corners: 2 sqrt(1.5^2 + 0.5^2) + 1.
  EXPECT_NEAR(path.length_m, 2.0 * std::hypot(1.5, 0.5) + 1.0, 1e-9);
  ASSERT_EQ(path.waypoints_m.size(), 4U);
  EXPECT_NEAR(std::abs(path.waypoints_m[1].y()), 0.5, 1e-12);
  EXPECT_NEAR(path.length_m, pathLength(path.waypoints_m), 1e-12);
}

TEST(VisibilityGraph, OverlappingRectanglesActAsTheirUnion) {
  // A tall wall from two overlapping boxes; B's lower corners lie inside A and are dropped.
  const std::vector<ConvexPolygon> map{ConvexPolygon::rectangle(Vec2(-0.5, -1.0), Vec2(0.5, 1.0)),
                                       ConvexPolygon::rectangle(Vec2(-0.3, 0.5), Vec2(0.7, 2.5))};
  const auto path = planVisibilityPath(Vec2(-2, 0), Vec2(2, 0), map);
  ASSERT_EQ(path.status, PathStatus::kFound);
  // Below the wall: 2 sqrt(1.5^2 + 1^2) + 1.
  EXPECT_NEAR(path.length_m, 2.0 * std::hypot(1.5, 1.0) + 1.0, 1e-9);
  EXPECT_NEAR(path.waypoints_m[1].y(), -1.0, 1e-12);
}

TEST(VisibilityGraph, ThroughAGapBetweenTwoBoxes) {
  // A wall at x in [-0.2, 0.2] with a gap at y in [-0.1, 0.3]. Start and goal lie above
  // the gap, so the optimum dips to the gap's top edge and follows it.
  const std::vector<ConvexPolygon> map{ConvexPolygon::rectangle(Vec2(-0.2, -3.0), Vec2(0.2, -0.1)),
                                       ConvexPolygon::rectangle(Vec2(-0.2, 0.3), Vec2(0.2, 3.0))};
  const Vec2 start(-2, 1);
  const Vec2 goal(2, 1);
  const auto path = planVisibilityPath(start, goal, map);
  ASSERT_EQ(path.status, PathStatus::kFound);
  // Both corners of the gap's top edge: (-0.2, 0.3) and (0.2, 0.3).
  const double expected = (Vec2(-0.2, 0.3) - start).norm() + 0.4 + (goal - Vec2(0.2, 0.3)).norm();
  EXPECT_NEAR(path.length_m, expected, 1e-9);
}

TEST(VisibilityGraph, StartInsideEscapesToTheNearestFreePoint) {
  const std::vector<ConvexPolygon> map{ConvexPolygon::rectangle(Vec2(-1, -0.2), Vec2(1, 0.2))};
  const auto path = planVisibilityPath(Vec2(0, 0.1), Vec2(0, 2), map);
  ASSERT_EQ(path.status, PathStatus::kFound);
  EXPECT_TRUE(path.start_escaped);
  ASSERT_EQ(path.waypoints_m.size(), 3U);
  EXPECT_NEAR(path.waypoints_m[1].x(), 0.0, 1e-9);
  EXPECT_NEAR(path.waypoints_m[1].y(), 0.2, 1e-5);
  EXPECT_NEAR(path.length_m, 1.9, 1e-5);
}

TEST(VisibilityGraph, GoalInsideIsMovedOut) {
  const std::vector<ConvexPolygon> map{ConvexPolygon::rectangle(Vec2(1, -1), Vec2(2, 1))};
  const auto path = planVisibilityPath(Vec2(-1, 0), Vec2(1.2, 0), map);
  ASSERT_EQ(path.status, PathStatus::kFound);
  EXPECT_TRUE(path.goal_moved);
  EXPECT_NEAR(path.waypoints_m.back().x(), 1.0, 1e-5);
  EXPECT_NEAR(path.length_m, 2.0, 1e-5);
}

TEST(VisibilityGraph, EnclosedGoalHasNoPath) {
  const std::vector<ConvexPolygon> frame{ConvexPolygon::rectangle(Vec2(-1, 0.8), Vec2(1, 1)),
                                         ConvexPolygon::rectangle(Vec2(-1, -1), Vec2(1, -0.8)),
                                         ConvexPolygon::rectangle(Vec2(-1, -1), Vec2(-0.8, 1)),
                                         ConvexPolygon::rectangle(Vec2(0.8, -1), Vec2(1, 1))};
  const auto path = planVisibilityPath(Vec2(3, 0), Vec2(0, 0), frame);
  EXPECT_EQ(path.status, PathStatus::kNoPath);
  EXPECT_TRUE(path.waypoints_m.empty());
}

TEST(VisibilityGraph, PolygonsFromObstaclesContainTheInflatedObstacles) {
  ObstacleSet set(0.09);
  set.add(StaticCircle{Vec2(0, 0), 0.09});
  set.add(MovingCircle{Vec2(1, 0), Vec2(1, 0), 0.09, 1.0});
  set.add(StaticRectangle{Vec2(-4.5, -1), Vec2(-3.5, 1)});
  const auto polygons = obstaclePolygons(set, 0.5, {8, 0.01});
  ASSERT_EQ(polygons.size(), 3U);
  // Every polygon vertex is outside every inflated obstacle it was made from.
  for (const auto& p : polygons) {
    for (const Vec2& v : p.vertices()) EXPECT_GT(set.distance(v, 0.5), 0.0);
  }
  EXPECT_TRUE(polygons[1].containsStrictly(Vec2(1.5, 0)));  // moved with its velocity
}

TEST(VisibilityGraph, RandomPathsNeverEnterInflatedObstacles) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> px(-4.0, 4.0);
  std::uniform_real_distribution<double> py(-2.8, 2.8);
  int found = 0;
  for (int i = 0; i < 300; ++i) {
    ObstacleSet set(0.09);
    for (int k = 0; k < 11; ++k) set.add(StaticCircle{Vec2(px(rng), py(rng)), 0.09});
    set.add(StaticRectangle{Vec2(-4.5, -1), Vec2(-3.5, 1)});
    set.add(StaticRectangle{Vec2(3.5, -1), Vec2(4.5, 1)});
    const auto polygons = obstaclePolygons(set, 0.0);
    const Vec2 start(px(rng), py(rng));
    const Vec2 goal(px(rng), py(rng));
    const auto path = planVisibilityPath(start, goal, polygons);
    if (path.status != PathStatus::kFound) continue;
    ++found;
    ASSERT_GE(path.length_m, (path.waypoints_m.back() - path.waypoints_m.front()).norm() - 1e-12);
    const std::size_t first_free = path.start_escaped ? 1 : 0;
    for (std::size_t s = first_free; s + 1 < path.waypoints_m.size(); ++s) {
      const Vec2 a = path.waypoints_m[s];
      const Vec2 b = path.waypoints_m[s + 1];
      for (int k = 0; k <= 200; ++k) {
        const Vec2 p = a + (b - a) * (k / 200.0);
        ASSERT_GE(set.distance(p, 0.0), -1e-9) << "case " << i << " segment " << s;
      }
    }
  }
  EXPECT_GT(found, 250);
}

}  // namespace
}  // namespace navbench::planner
