#include <gtest/gtest.h>

#include <cmath>

#include "navbench/planner/strategies/vg.hpp"
#include "navbench/planner/strategy_registry.hpp"

namespace navbench::planner {
namespace {

const VgParams kParams;  // min 0.3, max 3, gain 3/s, decel 1.5, switch 0.1 m

TEST(DiscreteNavigator, SpeedIsTheSmallestOfCapGainAndBrakingCurve) {
  const std::vector<Vec2> w{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1)};
  std::size_t next = 1;
  // d = 1: min(3, 3 * 1, sqrt(2 * 1.5 * 1) = 1.7321)
  Vec2 c = discreteNavigatorCommand(w, Vec2(0, 0), kParams, 3.0, next);
  EXPECT_EQ(next, 1U);
  EXPECT_NEAR(c.x(), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(c.y(), 0.0, 1e-12);
  // d = 0.2: min(3, 0.6, 0.7746) = 0.6, slowing toward the switch
  c = discreteNavigatorCommand(w, Vec2(0.8, 0), kParams, 3.0, next);
  EXPECT_NEAR(c.norm(), 0.6, 1e-12);
  // d = 0.11 (outside the radius): 3 * 0.11 = 0.33
  c = discreteNavigatorCommand(w, Vec2(0.89, 0), kParams, 3.0, next);
  EXPECT_NEAR(c.norm(), 0.33, 1e-12);
  EXPECT_EQ(next, 1U);
}

TEST(DiscreteNavigator, SwitchesWithinTheRadiusAndKeepsTheFloorOnlyBeforeTheGoal) {
  const std::vector<Vec2> w{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(2, 1)};
  std::size_t next = 1;
  // Within 0.1 m of (1, 0): aim at (1, 1), d = |(0.05, 1)| = 1.00125 -> sqrt(3 * d) = 1.7331
  const Vec2 c = discreteNavigatorCommand(w, Vec2(0.95, 0), kParams, 3.0, next);
  EXPECT_EQ(next, 2U);
  EXPECT_NEAR(c.norm(), std::sqrt(3.0 * std::hypot(0.05, 1.0)), 1e-12);
  EXPECT_NEAR(c.normalized().dot(Vec2(0.05, 1.0).normalized()), 1.0, 1e-12);
  // 0.05 m before the intermediate (1, 1), within the radius: the goal is next
  next = 2;
  discreteNavigatorCommand(w, Vec2(1, 0.95), kParams, 3.0, next);
  EXPECT_EQ(next, 3U);
  // Intermediate at d = 0.105, just outside the radius: 3 d = 0.315, above the floor
  const std::vector<Vec2> w2{Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)};
  next = 1;
  EXPECT_NEAR(discreteNavigatorCommand(w2, Vec2(0.895, 0), kParams, 3.0, next).norm(), 0.315,
              1e-12);
  VgParams slow_floor = kParams;
  slow_floor.switch_radius_m = 0.01;
  next = 1;
  EXPECT_NEAR(discreteNavigatorCommand(w2, Vec2(0.95, 0), slow_floor, 3.0, next).norm(), 0.3,
              1e-12);
  // Final approach: no floor, 3 * 0.05 = 0.15
  next = 2;
  EXPECT_NEAR(discreteNavigatorCommand(w2, Vec2(1.95, 0), kParams, 3.0, next).norm(), 0.15, 1e-12);
  // The task's speed cap wins over everything
  next = 1;
  EXPECT_NEAR(discreteNavigatorCommand(w2, Vec2(0, 0), kParams, 0.5, next).norm(), 0.5, 1e-12);
}

PlanningInput inputAt(const Vec2& p, const Vec2& goal, const ObstacleSet& obstacles) {
  PlanningInput in;
  in.vision.position_m = p;
  in.filtered.position_m = p;
  in.target_position_m = goal;
  in.obstacles = obstacles;
  return in;
}

TEST(VgStrategy, StraightLineInFreeSpace) {
  VgStrategy vg(kParams);
  const PlanningOutput out = vg.plan(inputAt(Vec2(0, 0), Vec2(2, 0), ObstacleSet(0.09)));
  // d = 2: min(3, 6, sqrt(6)) = 2.449 m/s toward +x
  EXPECT_NEAR(out.command_velocity_mps.x(), std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(out.command_velocity_mps.y(), 0.0, 1e-12);
  EXPECT_EQ(out.reference_position_m, Vec2(0, 0));
  for (const auto& s : out.samples) EXPECT_NEAR(s.position_m.y(), 0.0, 1e-12);
  EXPECT_LE((out.samples.back().position_m - Vec2(2, 0)).norm(), kParams.arrival_tolerance_m);
  // Point-robot rollout of v = sqrt(3 d) then 3 d: slower than the 1.633 s bang-bang optimum.
  EXPECT_GT(out.estimated_time_to_goal_s, 1.633);
  EXPECT_LT(out.estimated_time_to_goal_s, 4.0);
  EXPECT_DOUBLE_EQ(out.estimated_time_to_goal_s, out.samples.back().t_s);
}

TEST(VgStrategy, GoesAroundAnObstacleAlongTheShortestPolylineAndSlowsAtTheCorner) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticCircle{Vec2(1.0, 0.0), 0.2});
  VgStrategy vg(kParams);
  const PlanningOutput out = vg.plan(inputAt(Vec2(0, 0), Vec2(2, 0), obstacles));
  const auto polygons =
      obstaclePolygons(obstacles, 0.0, {kParams.circle_sides, kParams.vertex_margin_m});
  const WaypointPath path = planVisibilityPath(Vec2(0, 0), Vec2(2, 0), polygons);
  ASSERT_EQ(path.status, PathStatus::kFound);
  ASSERT_GT(path.waypoints_m.size(), 2U);
  // The command points at the first corner.
  const Vec2 to_corner = (path.waypoints_m[1] - Vec2(0, 0)).normalized();
  EXPECT_NEAR(out.command_velocity_mps.normalized().dot(to_corner), 1.0, 1e-12);
  // Samples walk the polyline: their path length is the graph's (to within the arrival
  // tolerance), and they never enter the inflated obstacle.
  double length = 0.0;
  double slowest_mid = 1e9;
  for (std::size_t i = 1; i < out.samples.size(); ++i) {
    length += (out.samples[i].position_m - out.samples[i - 1].position_m).norm();
    EXPECT_GE(obstacles.distance(out.samples[i].position_m, 0.0), 0.0);
    if (i + 10 < out.samples.size()) {
      slowest_mid = std::min(slowest_mid, out.samples[i].velocity_mps.norm());
    }
  }
  EXPECT_NEAR(length, path.length_m, kParams.arrival_tolerance_m + 1e-9);
  // It slows to about the floor speed at the switches.
  EXPECT_LT(slowest_mid, 0.5);
}

TEST(VgStrategy, EnclosedRobotStops) {
  ObstacleSet obstacles(0.09);
  for (int k = 0; k < 12; ++k) {
    const double a = 2.0 * M_PI * k / 12;
    obstacles.add(StaticCircle{Vec2(0.5 * std::cos(a), 0.5 * std::sin(a)), 0.15});
  }
  VgStrategy vg(kParams);
  const PlanningOutput out = vg.plan(inputAt(Vec2(0, 0), Vec2(2, 0), obstacles));
  EXPECT_EQ(out.command_velocity_mps, Vec2::Zero());
  EXPECT_EQ(out.status, PlanStatus::kNoPath);
  // The plan is to stay where it is.
  ASSERT_EQ(out.samples.size(), 1U);
  EXPECT_EQ(out.samples[0].position_m, Vec2(0, 0));
}

TEST(VgStrategy, ParametersOutsideTheirRangesThrow) {
  VgParams p = kParams;
  p.min_speed_mps = 4.0;  // above max_speed_mps
  EXPECT_THROW(VgStrategy{p}, params::Error);
  p = kParams;
  p.circle_sides = 2;
  EXPECT_THROW(VgStrategy{p}, params::Error);
}

TEST(VgStrategy, DefaultsAreDocumented) {
  const std::string yaml = strategyDefaultsYaml("vg");
  EXPECT_NE(yaml.find("min_speed_mps: 0.3  #"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("switch_radius_m: 0.1  #"), std::string::npos) << yaml;
}

}  // namespace
}  // namespace navbench::planner
