#include "navbench/planner/obstacle_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace navbench::planner {
namespace {

constexpr double kFrame_s = 1.0 / 60.0;
const RobotKey kSelf{Team::kBlue, 0};
const RobotKey kMate{Team::kBlue, 1};
const RobotKey kOpponent{Team::kYellow, 2};
const std::map<RobotKey, std::vector<TrajectoryPoint>> kNoPlans;

ObstacleOptions robotsOnly() {
  ObstacleOptions options;
  options.avoid_defense_areas = false;
  options.avoid_field_boundary = false;
  options.avoid_goal_walls = false;
  return options;
}

ObstacleOptions staticOnly(bool defense, bool boundary, bool goals) {
  ObstacleOptions options;
  options.avoid_defense_areas = defense;
  options.avoid_field_boundary = boundary;
  options.avoid_goal_walls = goals;
  return options;
}

TEST(BuildObstacles, ARobotIsACircleInflatedOnce) {
  WorldModel world;
  world.update(0.0, {{kSelf, Vec2(-1.0, 0.0)}, {kOpponent, Vec2(1.0, 0.0)}}, {});
  const FieldGeometry field;
  const ObstacleSet set = buildObstacles(world, kSelf, field, robotsOnly(), kNoPlans, 0.0);
  ASSERT_EQ(set.size(), 1U);  // the robot itself is never its own obstacle
  ASSERT_EQ(set.movingCircles().size(), 1U);
  EXPECT_NEAR(set.movingCircles()[0].radius_m, 2.0 * 0.09, 1e-15);
  EXPECT_NEAR(set.distance(Vec2(1.3, 0.0), 0.0), 0.3 - 2.0 * 0.09, 1e-12);
  EXPECT_NEAR(set.distance(Vec2(1.0, -0.3), 0.0), 0.3 - 2.0 * 0.09, 1e-12);

  ObstacleOptions stop = robotsOnly();
  stop.extra_margin_m = 0.1;
  const ObstacleSet wider = buildObstacles(world, kSelf, field, stop, kNoPlans, 0.0);
  EXPECT_NEAR(wider.distance(Vec2(1.5, 0.0), 0.0), 0.5 - 0.28, 1e-12);
}

TEST(BuildObstacles, AMovingRobotMovesAtItsFilteredVelocityFromNow) {
  WorldModel world;
  const Vec2 v(1.0, -0.5);
  int frame = 0;
  for (; frame < 120; ++frame) {
    const double t = frame * kFrame_s;
    world.update(t, {{kSelf, Vec2(-2.0, 0.0)}, {kOpponent, Vec2(0.0, 1.0) + t * v}}, {});
  }
  const double last_t = (frame - 1) * kFrame_s;
  const TrackedRobot* opponent = world.robot(kOpponent);
  ASSERT_NE(opponent, nullptr);
  ASSERT_LT((opponent->filtered.velocity_mps - v).norm(), 1e-3);
  // Planning 50 ms after the frame: the circle starts where the filter puts it then.
  const double now_s = last_t + 0.05;
  ObstacleOptions options = robotsOnly();
  options.prediction_horizon_s = 0.8;
  const ObstacleSet set = buildObstacles(world, kSelf, FieldGeometry{}, options, kNoPlans, now_s);
  ASSERT_EQ(set.movingCircles().size(), 1U);
  const MovingCircle& m = set.movingCircles()[0];
  const Vec2 at_now = opponent->filtered.position_m + 0.05 * opponent->filtered.velocity_mps;
  EXPECT_LT((m.centerAt(0.0) - at_now).norm(), 1e-12);
  EXPECT_LT((m.centerAt(0.0) - (Vec2(0.0, 1.0) + now_s * v)).norm(), 1e-3);
  for (const double t : {0.0, 0.3, 0.8}) {
    const Vec2 centre = at_now + t * opponent->filtered.velocity_mps;
    EXPECT_NEAR(set.distance(centre + Vec2(0.0, 0.4), t), 0.4 - 0.18, 1e-9) << "t " << t;
  }
  // Past the horizon the circle stays where the prediction ends.
  const Vec2 end = at_now + 0.8 * opponent->filtered.velocity_mps;
  EXPECT_NEAR(set.distance(end + Vec2(0.4, 0.0), 2.0), 0.4 - 0.18, 1e-9);
}

TEST(BuildObstacles, TeammatesWithAPlanFollowIt) {
  WorldModel world;
  world.update(0.0,
               {{kSelf, Vec2(-1.0, 0.0)},
                {kMate, Vec2(1.0, 0.0)},
                {kOpponent, Vec2(0.0, 2.0)},
                {{Team::kBlue, 4}, Vec2(0.0, -2.0)}},
               {});
  std::map<RobotKey, std::vector<TrajectoryPoint>> plans;
  plans[kMate] = {{0.0, Vec2(1.0, 0.0)}, {1.0, Vec2(2.0, 0.0)}, {2.0, Vec2(2.0, 1.0)}};
  plans[kOpponent] = {{0.0, Vec2(5.0, 5.0)}};         // not a teammate: ignored
  plans[kSelf] = {{0.0, Vec2(-1.0, 0.0)}};            // self: ignored
  plans[{Team::kBlue, 7}] = {{0.0, Vec2(0.0, 0.0)}};  // not tracked: ignored
  plans[{Team::kBlue, 4}] = {{0.0, Vec2(NAN, 0.0)}};  // unusable: a moving circle instead
  const ObstacleSet set = buildObstacles(world, kSelf, FieldGeometry{}, robotsOnly(), plans, 0.0);
  ASSERT_EQ(set.plannedCircles().size(), 1U);
  EXPECT_EQ(set.movingCircles().size(), 2U);  // opponent and blue 4
  const PlannedCircle& p = set.plannedCircles()[0];
  EXPECT_NEAR(p.radius_m, 0.18, 1e-15);
  EXPECT_TRUE(p.centerAt(0.5).isApprox(Vec2(1.5, 0.0)));
  EXPECT_NEAR(set.distance(Vec2(1.5, 0.3), 0.5), 0.3 - 0.18, 1e-12);
  EXPECT_NEAR(set.distance(Vec2(2.0, 0.8), 1.7), 0.1 - 0.18, 1e-12);  // (2, 0.7) at 1.7 s
  EXPECT_NEAR(set.distance(Vec2(2.3, 1.0), 9.0), 0.3 - 0.18, 1e-12);  // stays at the end
}

TEST(BuildObstacles, StaticObstacleCounts) {
  const WorldModel world;  // empty
  const FieldGeometry field;
  EXPECT_EQ(buildObstacles(world, kSelf, field, {}, kNoPlans, 0.0).size(), 12U);
  EXPECT_EQ(
      buildObstacles(world, kSelf, field, staticOnly(false, true, true), kNoPlans, 0.0).size(),
      10U);
  EXPECT_EQ(
      buildObstacles(world, kSelf, field, staticOnly(true, false, false), kNoPlans, 0.0).size(),
      2U);
  EXPECT_EQ(
      buildObstacles(world, kSelf, field, staticOnly(false, false, true), kNoPlans, 0.0).size(),
      6U);
  EXPECT_TRUE(buildObstacles(world, kSelf, field, robotsOnly(), kNoPlans, 0.0).empty());
}

TEST(BuildObstacles, DefenseAreasOnlyWhenAsked) {
  const WorldModel world;
  const FieldGeometry field;  // division B: areas 2 m wide, 1 m deep, goal line at |x| = 4.5
  const ObstacleSet with =
      buildObstacles(world, kSelf, field, staticOnly(true, false, false), kNoPlans, 0.0);
  // 0.3 m in front of the blue area: 0.3 - 0.09.
  EXPECT_NEAR(with.distance(Vec2(-3.2, 0.0), 0.0), 0.21, 1e-12);
  EXPECT_NEAR(with.distance(Vec2(3.2, 0.5), 0.0), 0.21, 1e-12);   // yellow's
  EXPECT_NEAR(with.distance(Vec2(-4.0, 1.3), 0.0), 0.21, 1e-12);  // beside it
  EXPECT_TRUE(with.collides(Vec2(-4.0, 0.0), 0.0));
  // Behind the goal line it continues, as the referee counts it.
  EXPECT_TRUE(with.collides(Vec2(-4.6, 0.0), 0.0));
  const ObstacleSet without = buildObstacles(world, kSelf, field, robotsOnly(), kNoPlans, 0.0);
  EXPECT_FALSE(without.collides(Vec2(-4.0, 0.0), 0.0));

  ObstacleOptions stop = staticOnly(true, false, false);
  stop.defense_area_margin_m = 0.2;
  const ObstacleSet wider = buildObstacles(world, kSelf, field, stop, kNoPlans, 0.0);
  EXPECT_NEAR(wider.distance(Vec2(-3.0, 0.0), 0.0), 0.5 - 0.29, 1e-12);
}

TEST(BuildObstacles, FieldBoundaryAndGoalWalls) {
  const WorldModel world;
  const FieldGeometry field;  // run-off 0.3 m: walls at |x| = 4.8, |y| = 3.3
  const ObstacleSet walls =
      buildObstacles(world, kSelf, field, staticOnly(false, true, false), kNoPlans, 0.0);
  EXPECT_NEAR(walls.distance(Vec2(0.0, 3.0), 0.0), 0.3 - 0.09, 1e-12);
  EXPECT_NEAR(walls.distance(Vec2(-4.6, 0.0), 0.0), 0.2 - 0.09, 1e-12);
  EXPECT_TRUE(walls.collides(Vec2(0.0, -3.25), 0.0));
  EXPECT_TRUE(walls.collides(Vec2(4.9, 0.0), 0.0));  // in the wall itself

  const ObstacleSet goals =
      buildObstacles(world, kSelf, field, staticOnly(false, false, true), kNoPlans, 0.0);
  // In the yellow goal mouth: back wall at x = 4.68, side walls at |y| = 0.5.
  EXPECT_NEAR(goals.distance(Vec2(4.55, 0.0), 0.0), 0.13 - 0.09, 1e-12);
  EXPECT_NEAR(goals.distance(Vec2(-4.55, 0.3), 0.0), 0.13 - 0.09, 1e-12);
  EXPECT_NEAR(goals.distance(Vec2(4.6, 0.7), 0.0), 0.18 - 0.09, 1e-12);  // outside a side
  EXPECT_NEAR(goals.distance(Vec2(4.0, 0.5), 0.0), 0.5 - 0.09, 1e-12);   // in front of a post
}

TEST(BuildObstacles, StopKeepsTheBallAway) {
  const WorldModel world;
  ObstacleOptions stop = robotsOnly();
  stop.avoid_ball_center_m = Vec2(1.0, 1.0);
  const ObstacleSet set = buildObstacles(world, kSelf, FieldGeometry{}, stop, kNoPlans, 0.0);
  ASSERT_EQ(set.circles().size(), 1U);
  EXPECT_NEAR(set.distance(Vec2(1.0, 2.0), 0.0), 1.0 - 0.59, 1e-12);
}

// Seeded property: the obstacle set's distance equals the brute-force minimum over the
// tracked robots extrapolated by hand, for random worlds.
TEST(BuildObstacles, AgreesWithBruteForceOnRandomWorlds) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> x(-4.0, 4.0);
  std::uniform_real_distribution<double> y(-3.0, 3.0);
  std::uniform_real_distribution<double> speed(-2.0, 2.0);
  std::uniform_real_distribution<double> t(0.0, 1.5);
  for (int world_index = 0; world_index < 50; ++world_index) {
    WorldModel world;
    std::vector<RobotObservation> first;
    std::vector<RobotObservation> second;
    for (int id = 0; id < 6; ++id) {
      for (const Team team : {Team::kBlue, Team::kYellow}) {
        const Vec2 p(x(rng), y(rng));
        const Vec2 v(speed(rng), speed(rng));
        first.push_back({{team, id}, p, 0.0, 1.0});
        second.push_back({{team, id}, p + 0.1 * v, 0.0, 1.0});
      }
    }
    world.update(0.0, first, {});
    world.update(0.1, second, {});
    const ObstacleSet set =
        buildObstacles(world, kSelf, FieldGeometry{}, robotsOnly(), kNoPlans, 0.12);
    ASSERT_EQ(set.size(), 11U);
    for (int query = 0; query < 20; ++query) {
      const Vec2 p(x(rng), y(rng));
      const double tq = t(rng);
      double expected = INFINITY;
      for (const TrackedRobot& r : world.robots()) {
        if (r.robot == kSelf) continue;
        const RobotState s = r.filteredAt(0.12 + std::min(tq, 0.8));
        expected = std::min(expected, (p - s.position_m).norm() - 0.18);
      }
      EXPECT_NEAR(set.distance(p, tq), expected, 1e-9);
    }
  }
}

}  // namespace
}  // namespace navbench::planner
