#include "navbench/planner/waypoint_timing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace navbench::planner {
namespace {

const MotionLimits kLimits{3.0, 3.0, 3.0};

TEST(WalkWaypoints, WalksAtTheSpeedLawAndPassesCornersWithinAStep) {
  // 1 m/s everywhere, 0.1 s steps: 0.1 m per step along an L of 0.25 + 0.25 m.
  const std::vector<Vec2> w{Vec2(0, 0), Vec2(0.25, 0), Vec2(0.25, 0.25)};
  const auto samples =
      walkWaypoints(w, [](const Vec2&, std::size_t) { return 1.0; }, {0.1, 0.001, 10.0});
  ASSERT_EQ(samples.size(), 6u);  // t = 0, 0.1, ..., 0.5: the goal is reached in step 5
  EXPECT_EQ(samples[0].velocity_mps, Vec2(1, 0));
  // 0.3 m along: round the corner.
  EXPECT_TRUE(samples[3].position_m.isApprox(Vec2(0.25, 0.05)));
  EXPECT_TRUE(samples[3].velocity_mps.isApprox(Vec2(0, 1)));
  EXPECT_TRUE(samples.back().position_m.isApprox(w.back()));
  EXPECT_EQ(samples.back().velocity_mps, Vec2::Zero());
  EXPECT_NEAR(samples.back().t_s, 0.5, 1e-12);
}

TEST(WalkWaypoints, StopsAtTheToleranceOrTheTimeLimit) {
  const std::vector<Vec2> w{Vec2(0, 0), Vec2(1, 0)};
  // Arrival within 0.15 m: after 9 steps of 0.1 m the rest is 0.1 m.
  EXPECT_NEAR(
      walkWaypoints(w, [](const Vec2&, std::size_t) { return 1.0; }, {0.1, 0.15, 10.0}).back().t_s,
      0.9, 1e-9);
  // Standing still: the walk ends at max_s, 0.5 s = 5 steps.
  const auto still =
      walkWaypoints(w, [](const Vec2&, std::size_t) { return 0.0; }, {0.1, 0.01, 0.5});
  EXPECT_EQ(still.size(), 6u);
  EXPECT_EQ(still.back().position_m, Vec2(0, 0));
  EXPECT_EQ(walkWaypoints({Vec2(1, 2)}, {}, {}).size(), 1u);
}

TEST(ViaStates, CornerSpeedsFollowTheTurnTheCurvatureAndReachability) {
  // A 90 degree corner at (2, 0) between legs of 2 m: the turn allows 0.5 vmax = 1.5 m/s,
  // the curvature sqrt(3 * 2 / (pi / 2)) = 1.954 m/s, reachability from rest over 2 m at
  // 3 m/s^2 sqrt(12) = 3.46 m/s. Along the bisector (1, 1) / sqrt(2).
  const std::vector<Vec2> w{Vec2(2, 0), Vec2(2, 2)};
  const auto via = viaStates(Vec2(0, 0), 0.0, w, 0.0, kLimits, 1.0, 1.0);
  ASSERT_EQ(via.size(), 1u);
  EXPECT_EQ(via[0].position_m, Vec2(2, 0));
  EXPECT_NEAR(via[0].velocity_mps.norm(), 1.5, 1e-12);
  EXPECT_TRUE(via[0].velocity_mps.normalized().isApprox(Vec2(1, 1).normalized()));
  // Short legs: the curvature bound sqrt(3 * 0.2 / (pi / 2)) = 0.618 m/s wins.
  const auto tight =
      viaStates(Vec2(0, 0), 0.0, {Vec2(0.2, 0), Vec2(0.2, 0.2)}, 0.0, kLimits, 1.0, 1.0);
  EXPECT_NEAR(tight[0].velocity_mps.norm(), std::sqrt(0.6 / (M_PI / 2.0)), 1e-12);
  // Scale 0 and reversals stop at the corner; a straight corner goes full speed if reachable.
  EXPECT_EQ(viaStates(Vec2(0, 0), 0.0, w, 0.0, kLimits, 1.0, 0.0)[0].velocity_mps, Vec2::Zero());
  EXPECT_EQ(
      viaStates(Vec2(0, 0), 0.0, {Vec2(1, 0), Vec2(0, 0)}, 0.0, kLimits, 1.0, 1.0)[0].velocity_mps,
      Vec2::Zero());
  const auto straight =
      viaStates(Vec2(0, 0), 3.0, {Vec2(1, 0), Vec2(5, 0)}, 3.0, kLimits, 1.0, 1.0);
  EXPECT_NEAR(straight[0].velocity_mps.x(), 3.0, 1e-12);
  EXPECT_TRUE(viaStates(Vec2(0, 0), 0.0, {Vec2(1, 0)}, 0.0, kLimits, 1.0, 1.0).empty());
}

TEST(TimeThroughCorners, TheQuickestFreeRungAndEveryRungCollidingIsReported) {
  const std::vector<Vec2> w{Vec2(1, 0), Vec2(1, 1)};
  const State2D start{Vec2::Zero(), Vec2::Zero()};
  const TimedWaypoints free =
      timeThroughCorners(start, w, Vec2::Zero(), false, kLimits, ObstacleSet(0.0), CornerTiming{});
  EXPECT_FALSE(free.collides);
  // In free space every rung is free: the quickest of the five corner speeds wins (not
  // necessarily the fastest corner: a bulge can cost more than it saves).
  double quickest_s = 1e9;
  for (const double scale : {1.0, 0.75, 0.5, 0.25, 0.0}) {
    const auto rung =
        TrajectoryPath::through(start, viaStates(Vec2::Zero(), 0.0, w, 0.0, kLimits, 1.0, scale),
                                {w.back(), Vec2::Zero()}, kLimits);
    quickest_s = std::min(quickest_s, rung.duration());
  }
  EXPECT_EQ(free.path.duration(), quickest_s);
  // An obstacle on the goal: every rung collides; the one stopping at every corner is kept.
  ObstacleSet blocked(0.0);
  blocked.add(StaticCircle{Vec2(1, 1), 0.1});
  const TimedWaypoints none =
      timeThroughCorners(start, w, Vec2::Zero(), false, kLimits, blocked, CornerTiming{});
  EXPECT_TRUE(none.collides);
  EXPECT_EQ(none.path.segments().size(), 2u);
  EXPECT_NEAR(none.path.at(none.path.segments()[0].length_s).velocity_mps.norm(), 0.0, 1e-9);
}

TEST(TimeThroughCorners, AnEscapeLegIsNotChecked) {
  // The start is inside a disc; the first leg leaves it. Checked from its end on: free.
  ObstacleSet inside(0.0);
  inside.add(StaticCircle{Vec2(0, 0), 0.3});
  const std::vector<Vec2> w{Vec2(0.4, 0), Vec2(2, 0)};
  const State2D start{Vec2::Zero(), Vec2::Zero()};
  EXPECT_FALSE(
      timeThroughCorners(start, w, Vec2::Zero(), true, kLimits, inside, CornerTiming{}).collides);
  EXPECT_TRUE(
      timeThroughCorners(start, w, Vec2::Zero(), false, kLimits, inside, CornerTiming{}).collides);
}

// Each axis keeps to max(its share of vmax, its start speed) (docs/trajectories.md), so the
// speed norm stays within sqrt(2) vmax; positions are continuous.
TEST(TimeThroughCorners, SeededPolylinesRunFromTheStartToTheGoalContinuously) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    std::vector<Vec2> w;
    for (int k = 0; k < 3; ++k) w.emplace_back(pos(rng), pos(rng));
    const State2D start{Vec2(pos(rng), pos(rng)), Vec2::Zero()};
    const TimedWaypoints timed = timeThroughCorners(start, w, Vec2::Zero(), false, kLimits,
                                                    ObstacleSet(0.0), CornerTiming{});
    ASSERT_FALSE(timed.collides);
    ASSERT_TRUE(timed.path.position(timed.path.duration()).isApprox(w.back(), 1e-6));
    ASSERT_EQ(timed.path.position(0.0), start.position_m);
    for (double t = 0.0; t < timed.path.duration(); t += 0.01) {
      ASSERT_LE(timed.path.velocity(t).norm(), std::sqrt(2.0) * 3.0 + 1e-9) << i << " t " << t;
      ASSERT_LE((timed.path.position(t + 0.01) - timed.path.position(t)).norm(),
                std::sqrt(2.0) * 3.0 * 0.01 + 1e-9);
    }
  }
}

}  // namespace
}  // namespace navbench::planner
