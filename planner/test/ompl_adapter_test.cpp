#include "navbench/planner/ompl_adapter.hpp"

#include <gtest/gtest.h>

#include "ompl_test_support.hpp"

namespace navbench::planner {
namespace {

using ompl_test::robotWall;

const Box kBox{Vec2(-4.8, -3.3), Vec2(4.8, 3.3)};

TEST(OmplAdapter, FindsAValidPathAroundTheWall) {
  configureOmplOnce(1);
  const ObstacleSet wall = robotWall();
  const ClearanceSpace space(wall, kBox, 0.001, 0.03, {Vec2(-1.5, 0), Vec2(1.5, 0)});
  const GeometricPath path =
      solveWithOmpl(space, Vec2(-1.5, 0), Vec2(1.5, 0), OmplSolveParams{}, 7, 1, {});
  ASSERT_TRUE(path.found);
  EXPECT_FALSE(path.wall_clock_capped);
  ASSERT_GE(path.waypoints_m.size(), 2u);  // around an end of the wall: at least one corner
  EXPECT_EQ(path.waypoints_m.back(), Vec2(1.5, 0));
  Vec2 from(-1.5, 0);
  for (const Vec2& w : path.waypoints_m) {
    EXPECT_TRUE(space.segmentValid(from, w));
    from = w;
  }
}

TEST(OmplAdapter, TheSameSeedAndCallGiveTheSamePathAnotherCallAnother) {
  configureOmplOnce(1);
  const ObstacleSet wall = robotWall();
  const ClearanceSpace space(wall, kBox, 0.001);
  const auto solve = [&](std::uint64_t seed, std::uint64_t call) {
    return solveWithOmpl(space, Vec2(-1.5, 0.3), Vec2(1.5, -0.2), OmplSolveParams{}, seed, call, {})
        .waypoints_m;
  };
  EXPECT_EQ(solve(3, 1), solve(3, 1));
  EXPECT_NE(omplSeed(3, 1, 1), omplSeed(3, 2, 1));
  EXPECT_NE(omplSeed(3, 1, 1), omplSeed(3, 1, 2));
  EXPECT_NE(omplSeed(3, 1, 1), omplSeed(4, 1, 1));
}

TEST(OmplAdapter, AnIterationBudgetOfOneFindsNothing) {
  configureOmplOnce(1);
  const ObstacleSet wall = robotWall();
  const ClearanceSpace space(wall, kBox, 0.001);
  OmplSolveParams one;
  one.max_iterations = 1;
  for (const OmplPlanner planner : {OmplPlanner::kRrtConnect, OmplPlanner::kRrtStar}) {
    one.planner = planner;
    const GeometricPath path = solveWithOmpl(space, Vec2(-1.5, 0), Vec2(1.5, 0), one, 1, 1, {});
    EXPECT_FALSE(path.found);
    EXPECT_TRUE(path.waypoints_m.empty());
    EXPECT_FALSE(path.wall_clock_capped);
  }
}

TEST(OmplAdapter, TheClockOnlyCapsWhenABudgetIsSet) {
  configureOmplOnce(1);
  const ObstacleSet wall = robotWall();
  const ClearanceSpace space(wall, kBox, 0.001);
  int readings = 0;
  const MonotonicClock clock = [&readings] { return 0.01 * ++readings; };  // 10 ms per reading
  OmplSolveParams capped;
  capped.time_budget_s = 0.025;
  const GeometricPath cut = solveWithOmpl(space, Vec2(-1.5, 0), Vec2(1.5, 0), capped, 1, 1, clock);
  EXPECT_TRUE(cut.wall_clock_capped);
  EXPECT_FALSE(cut.found);
  EXPECT_LE(readings, 5);  // the deadline, then a reading per termination check until it passes
  capped.time_budget_s = 0.0;
  readings = 0;
  const GeometricPath free = solveWithOmpl(space, Vec2(-1.5, 0), Vec2(1.5, 0), capped, 1, 1, clock);
  EXPECT_TRUE(free.found);
  EXPECT_EQ(readings, 0);
}

}  // namespace
}  // namespace navbench::planner
