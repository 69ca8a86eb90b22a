#include "navbench/planner/strategies/tbb_sampler.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "navbench/planner/collision_checker.hpp"

namespace navbench::planner {
namespace {

const MotionLimits kLimits{3.0, 3.0, 3.0};

TEST(ScoreCandidate, AgreesWithCheckTrajectory) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), vel(-1.5, 1.5), rad(0.05, 0.3);
  const TbbSamplerParams params;
  const CollisionCheckParams check{params.collision_dt_s, params.hold_end_s, true};
  int collisions = 0;
  for (int i = 0; i < 500; ++i) {
    ObstacleSet obstacles(0.09);
    for (int k = 0; k < 4; ++k) {
      obstacles.add(MovingCircle{Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng)), rad(rng)});
    }
    obstacles.add(StaticRectangle{Vec2(pos(rng), pos(rng)), Vec2(2.5, 2.5)});
    const State2D start{Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng))};
    if (obstacles.distance(start.position_m, 0.0) < 0.0) continue;
    const auto path =
        TrajectoryPath::through(start, {{Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng))}},
                                {Vec2(pos(rng), pos(rng)), Vec2::Zero()}, kLimits);
    const CandidateScore s = scoreCandidate(path, obstacles, params, false);
    const CollisionReport r = checkTrajectory(path, obstacles, check);
    ASSERT_EQ(s.collides, r.collides);
    ASSERT_DOUBLE_EQ(s.min_clearance_m, r.min_clearance_m);
    if (s.collides) {
      ++collisions;
      ASSERT_DOUBLE_EQ(s.first_collision_s, r.first_collision_s);
    } else {
      const double penalty = r.min_clearance_m < 0.1 ? 0.3 * (0.1 - r.min_clearance_m) / 0.1 : 0.0;
      ASSERT_NEAR(s.score_s, path.duration() + penalty, 1e-12);
    }
  }
  EXPECT_GT(collisions, 50);  // both branches were exercised
}

TEST(ScoreCandidate, EscapeTimeIsPenalisedNotACollision) {
  ObstacleSet obstacles(0.0);
  obstacles.add(StaticCircle{Vec2(0, 0), 0.5});
  // From the centre at rest straight out to (2, 0): inside until |x| = 0.5, reached at
  // t = sqrt(2 * 0.5 / 3) = 0.577 s (accelerating at 3 m/s^2); checked every 25 ms, the
  // last inside sample is 0.575 s. The first free one, t = 0.6 s, is at x = 1.5 * 0.36 =
  // 0.54: clearance 0.04 m, penalty 0.3 * (0.1 - 0.04) / 0.1 = 0.18 s.
  const auto path =
      TrajectoryPath::through({Vec2(0, 0), Vec2::Zero()}, {}, {Vec2(2, 0), Vec2::Zero()}, kLimits);
  TbbSamplerParams params;
  const CandidateScore s = scoreCandidate(path, obstacles, params, true);
  EXPECT_FALSE(s.collides);
  EXPECT_NEAR(s.time_inside_s, 0.575, 1e-9);
  EXPECT_NEAR(s.score_s, path.duration() + params.inside_penalty * 0.575 + 0.18, 1e-9);
  EXPECT_TRUE(scoreCandidate(path, obstacles, params, false).collides);
}

TEST(BangBangSampler, FreeSpaceTakesTheDirectTrajectoryAndBoundsOutTheRest) {
  BangBangSampler sampler(TbbSamplerParams{}, 1);
  const State2D start{Vec2(0, 0), Vec2::Zero()};
  const State2D goal{Vec2(3, 1), Vec2::Zero()};
  const SamplerResult r = sampler.plan(start, goal, ObstacleSet(0.09), kLimits);
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.via.empty());
  // reference.md: (0,0) -> (3,1) with vmax = amax = 3 takes 2.05409 s.
  EXPECT_NEAR(r.path.duration(), 2.05409, 1e-4);
  // The direct one plus 30 random pivots (no last choice, no collision, no escape).
  EXPECT_EQ(r.candidates, 31);
  EXPECT_EQ(r.checked, 1);  // every other candidate is at least as long as the optimum
}

TEST(BangBangSampler, GoesAroundAnObstacleAndKeepsItsChoice) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticCircle{Vec2(1.5, 0.0), 0.3});
  BangBangSampler sampler(TbbSamplerParams{}, 3);
  const State2D start{Vec2(0, 0), Vec2::Zero()};
  const State2D goal{Vec2(3, 0), Vec2::Zero()};
  const SamplerResult first = sampler.plan(start, goal, obstacles, kLimits);
  ASSERT_TRUE(first.valid);
  EXPECT_FALSE(first.via.empty());
  EXPECT_GE(first.check.min_clearance_m, 0.0);
  EXPECT_GT(first.path.duration(), BangBang2D(start, goal, kLimits).duration());
  // Same situation again: the new samples must beat the kept choice by 0.05 s to replace it,
  // and the score can only improve.
  const SamplerResult second = sampler.plan(start, goal, obstacles, kLimits);
  ASSERT_TRUE(second.valid);
  EXPECT_LE(second.score_s, first.score_s + 1e-12);
  if (!second.kept_previous) {
    EXPECT_LT(second.score_s, first.score_s - 0.05 + 1e-12);
  }
}

TEST(BangBangSampler, MovesABlockedGoalAndEscapesABlockedStart) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticCircle{Vec2(2.0, 0.0), 0.2});
  obstacles.add(StaticCircle{Vec2(0.0, 0.0), 0.2});
  BangBangSampler sampler(TbbSamplerParams{}, 3);
  const SamplerResult r = sampler.plan({Vec2(0.05, 0.0), Vec2::Zero()},
                                       {Vec2(1.95, 0.0), Vec2::Zero()}, obstacles, kLimits);
  EXPECT_TRUE(r.start_escaped);
  EXPECT_TRUE(r.goal_moved);
  EXPECT_TRUE(r.valid);
  // The moved goal keeps 2 cm: 2.0 - 0.29 - 0.02, on the 1 cm ring grid.
  EXPECT_NEAR(r.goal.position_m.x(), 2.0 - 0.31, 0.011);
  EXPECT_GE(obstacles.distance(r.path.position(r.path.duration()), 0.0), 0.0);
}

TEST(BangBangSampler, NothingFreeTakesTheLatestCollisionAndIsNotValid) {
  // A closed frame of walls around the goal: every candidate hits it; the goal inside it is
  // free, so it is not moved.
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticRectangle{Vec2(2.0, -1.0), Vec2(4.0, -0.8)});
  obstacles.add(StaticRectangle{Vec2(2.0, 0.8), Vec2(4.0, 1.0)});
  obstacles.add(StaticRectangle{Vec2(2.0, -1.0), Vec2(2.2, 1.0)});
  obstacles.add(StaticRectangle{Vec2(3.8, -1.0), Vec2(4.0, 1.0)});
  BangBangSampler sampler(TbbSamplerParams{}, 5);
  const SamplerResult r =
      sampler.plan({Vec2(0, 0), Vec2::Zero()}, {Vec2(3, 0), Vec2::Zero()}, obstacles, kLimits);
  EXPECT_FALSE(r.valid);
  EXPECT_FALSE(r.goal_moved);
  EXPECT_TRUE(r.check.collides);
  EXPECT_EQ(r.checked, r.candidates);  // no bound applies: all were checked
  EXPECT_EQ(r.score_s, std::numeric_limits<double>::infinity());
}

TEST(BangBangSampler, ResetPlansLikeAFreshSampler) {
  ObstacleSet obstacles(0.09);
  obstacles.add(StaticCircle{Vec2(1.5, 0.1), 0.3});
  const State2D start{Vec2(0, 0), Vec2::Zero()};
  const State2D goal{Vec2(3, 0), Vec2::Zero()};
  BangBangSampler used(TbbSamplerParams{}, 9);
  for (int k = 0; k < 3; ++k) used.plan(start, goal, obstacles, kLimits);
  used.reset();
  BangBangSampler fresh(TbbSamplerParams{}, 9);
  const SamplerResult a = used.plan(start, goal, obstacles, kLimits);
  const SamplerResult b = fresh.plan(start, goal, obstacles, kLimits);
  EXPECT_EQ(a.path.duration(), b.path.duration());
  EXPECT_EQ(a.via.size(), b.via.size());
  EXPECT_EQ(a.candidates, b.candidates);
}

}  // namespace
}  // namespace navbench::planner
