#include "navbench/planner/strategies/tbb_candidates.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace navbench::planner {
namespace {

const State2D kAtRest{Vec2::Zero(), Vec2::Zero()};

TEST(CandidateFrame, IsTheStartGoalLine) {
  const CandidateFrame f(kAtRest, {Vec2(3, 4), Vec2::Zero()}, 2.0);
  EXPECT_DOUBLE_EQ(f.distance_m, 5.0);
  EXPECT_TRUE(f.dir.isApprox(Vec2(0.6, 0.8)));
  EXPECT_TRUE(f.normal.isApprox(Vec2(-0.8, 0.6)));
  EXPECT_EQ(f.to_goal, Vec2(3, 4));
  // Start = goal: +x, so the generators still have a direction.
  const CandidateFrame same(kAtRest, kAtRest, 2.0);
  EXPECT_EQ(same.dir, Vec2::UnitX());
  EXPECT_EQ(same.normal, Vec2::UnitY());
  EXPECT_EQ(unitOr(Vec2(1e-12, 0), Vec2(0, -1)), Vec2(0, -1));
}

TEST(RemainingPivots, DropsReachedAndPassedOnesFromTheFront) {
  const Pivots via{{Vec2(0.03, 0.0), Vec2::Zero()},  // within 5 cm: reached
                   {Vec2(-1.0, 0.0), Vec2(1.0, 0)},  // behind, moving away from us: passed
                   {Vec2(1.0, 0.0), Vec2(1.0, 0)},   // ahead: kept, and all after it
                   {Vec2(0.0, 0.01), Vec2::Zero()}};
  const Pivots left = remainingPivots(via, Vec2::Zero());
  ASSERT_EQ(left.size(), 2u);
  EXPECT_EQ(left[0].position_m, Vec2(1.0, 0.0));
  // A slow pivot behind the robot has no direction to be passed along: kept.
  EXPECT_EQ(remainingPivots({{Vec2(-1.0, 0.0), Vec2(0.05, 0)}}, Vec2::Zero()).size(), 1u);
  EXPECT_TRUE(remainingPivots({{Vec2(0.0, 0.049), Vec2::Zero()}}, Vec2::Zero()).empty());
}

TEST(PreviousVariants, ItselfWithoutItsFirstPivotAndPerturbations) {
  TbbSamplerParams p;
  p.perturbations = 5;
  const Pivots via{{Vec2(1, 0), Vec2(2.9, 0)}, {Vec2(2, 1), Vec2::Zero()}};
  std::mt19937_64 rng(4);
  const auto out = previousVariants(via, p, 3.0, rng);
  ASSERT_EQ(out.size(), 1u + 1u + 5u);
  EXPECT_EQ(out[0].size(), 2u);
  ASSERT_EQ(out[1].size(), 1u);
  EXPECT_EQ(out[1][0].position_m, Vec2(2, 1));
  for (std::size_t k = 2; k < out.size(); ++k) {
    EXPECT_NE(out[k][0].position_m, via[0].position_m);
    EXPECT_LE(out[k][0].velocity_mps.norm(), 3.0 + 1e-12);  // capped at vmax
    EXPECT_EQ(out[k][1].position_m, via[1].position_m);     // only the first pivot moves
  }
  // No spread, no change; a single pivot has no "without its first" variant.
  p.perturb_position_sigma_m = 0.0;
  p.perturb_velocity_sigma_mps = 0.0;
  const auto still = previousVariants({via[1]}, p, 3.0, rng);
  ASSERT_EQ(still.size(), 1u + 5u);
  for (const Pivots& q : still) EXPECT_EQ(q[0].position_m, Vec2(2, 1));
}

TEST(EvasionPivots, AlternateSidesFurtherOutEveryPair) {
  const CandidateFrame f(kAtRest, {Vec2(3, 0), Vec2::Zero()}, 2.0);
  std::mt19937_64 rng(1);
  const auto out = evasionPivots(Vec2(1, 0), f, 4, rng);
  ASSERT_EQ(out.size(), 4u);
  const Vec2 expected[] = {Vec2(1, 0.25), Vec2(1, -0.25), Vec2(1, 0.5), Vec2(1, -0.5)};
  for (std::size_t k = 0; k < 4; ++k) {
    ASSERT_EQ(out[k].size(), 1u);
    EXPECT_TRUE(out[k][0].position_m.isApprox(expected[k])) << k;
    const Vec2 v = out[k][0].velocity_mps;
    EXPECT_NEAR(v.y(), 0.0, 1e-12);  // along the line
    EXPECT_GE(v.x(), 0.3 * 2.0);
    EXPECT_LE(v.x(), 2.0);
  }
}

TEST(GraphPivots, TheCornersAroundAnObstacleAtRestAndMoving) {
  const CandidateFrame f(kAtRest, {Vec2(3, 0), Vec2::Zero()}, 2.0);
  EXPECT_TRUE(graphPivots(f, ObstacleSet(0.09)).empty());  // free: no corner
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticCircle{Vec2(1.5, 0.0), 0.3});
  const auto out = graphPivots(f, obstacles);
  ASSERT_EQ(out.size(), 6u);  // at rest, two moving, the first corner alone at three speeds
  ASSERT_FALSE(out[0].empty());
  for (const State2D& corner : out[0]) {
    EXPECT_EQ(corner.velocity_mps, Vec2::Zero());
    EXPECT_GE(obstacles.distance(corner.position_m, 0.0), 0.0);
  }
  EXPECT_NEAR(out[1][0].velocity_mps.norm(), 0.3 * 2.0, 1e-12);
  EXPECT_NEAR(out[2][0].velocity_mps.norm(), 0.6 * 2.0, 1e-12);
  for (std::size_t k = 3; k < 6; ++k) {
    ASSERT_EQ(out[k].size(), 1u);
    EXPECT_EQ(out[k][0].position_m, out[0][0].position_m);
  }
  EXPECT_NEAR(out[5][0].velocity_mps.norm(), 2.0, 1e-12);
}

TEST(RandomPivots, StayInTheBandAndHeadRoughlyForTheGoal) {
  const CandidateFrame f(kAtRest, {Vec2(2, 0), Vec2::Zero()}, 3.0);
  TbbSamplerParams p;  // 30 samples, lateral 0.6 of 2 m = 1.2 m
  std::mt19937_64 rng(8);
  const auto out = randomPivots(f, p, rng);
  ASSERT_EQ(out.size(), 30u);
  for (const Pivots& q : out) {
    ASSERT_EQ(q.size(), 1u);
    const Vec2 at = q[0].position_m;
    EXPECT_GE(at.x(), 0.1 * 2.0 - 1e-12);
    EXPECT_LE(at.x(), 0.9 * 2.0 + 1e-12);
    EXPECT_LE(std::abs(at.y()), 1.2 + 1e-12);
    const Vec2 v = q[0].velocity_mps;
    EXPECT_LE(v.norm(), 3.0 + 1e-12);
    if (v.norm() > 1e-6) {
      const double cos_turn = v.normalized().dot((f.goal.position_m - at).normalized());
      EXPECT_GE(cos_turn, std::cos(0.6) - 1e-9);
    }
  }
  // Same seed, same pivots.
  std::mt19937_64 again(8);
  EXPECT_EQ(randomPivots(f, p, again)[7][0].position_m, out[7][0].position_m);
}

TEST(EscapePivots, TheNearestFreePointAtRestAndTowardTheGoal) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticCircle{Vec2(0, 0), 0.2});  // inflated 0.29
  const CandidateFrame f({Vec2(0.1, 0.0), Vec2::Zero()}, {Vec2(3, 0), Vec2::Zero()}, 2.0);
  const auto out = escapePivots(f, obstacles, 3.0);
  ASSERT_EQ(out.size(), 2u);
  const Vec2 exit = out[0][0].position_m;
  EXPECT_GE(obstacles.distance(exit, 0.0), 0.02);  // 2 cm clear
  EXPECT_NEAR(exit.x(), 0.31, 0.011);
  EXPECT_EQ(out[0][0].velocity_mps, Vec2::Zero());
  EXPECT_EQ(out[1][0].position_m, exit);
  EXPECT_NEAR(out[1][0].velocity_mps.norm(), 1.0, 1e-12);  // half of vmax
  EXPECT_GT(out[1][0].velocity_mps.x(), 0.0);
  EXPECT_TRUE(escapePivots(f, obstacles, 0.1).empty());  // nothing free within 10 cm
}

}  // namespace
}  // namespace navbench::planner
