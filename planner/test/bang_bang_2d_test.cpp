#include "navbench/planner/bang_bang_2d.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace navbench::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;

State2D rest(double x, double y) { return {Vec2(x, y), Vec2::Zero()}; }

TEST(BangBang2D, RegressionThreeByOne) {
  // reference.md: (0,0) -> (3,1) at rest with vmax = amax = 3 takes 2.05409 s at 18.435 deg.
  const BangBang2D traj(rest(0, 0), rest(3, 1), {3.0, 3.0, 3.0});
  EXPECT_NEAR(traj.duration(), 2.05409, 5e-5);
  EXPECT_NEAR(traj.splitAngle() * 180.0 / kPi, 18.435, 5e-3);
  EXPECT_NEAR(traj.x().duration(), traj.y().duration(), 1e-5);
  EXPECT_TRUE(traj.position(traj.duration()).isApprox(Vec2(3, 1), 1e-12));
}

TEST(BangBang2D, SingleAxisMoveGetsNearlyAllOfTheLimits) {
  const MotionLimits lim{3.0, 3.0, 3.0};
  const BangBang2D traj(rest(0, 0), rest(2, 0), lim);
  const BangBang1D alone(0, 0, 2, 0, lim);
  EXPECT_NEAR(traj.duration(), alone.duration(), 1e-5);
}

TEST(BangBang2D, EvaluatesBothAxes) {
  const BangBang2D traj({Vec2(1, -1), Vec2(0.5, 0.2)}, rest(-2, 2), {3.0, 2.0, 4.0});
  const double t = 0.3 * traj.duration();
  const TrajectoryPoint p = traj.at(t);
  EXPECT_DOUBLE_EQ(p.position_m.x(), traj.x().position(t));
  EXPECT_DOUBLE_EQ(p.position_m.y(), traj.y().position(t));
  EXPECT_TRUE(p.velocity_mps.isApprox(traj.velocity(t)));
  EXPECT_TRUE(p.acceleration_mps2.isApprox(traj.acceleration(t)));
}

TEST(BangBang2D, RandomCasesEndTogetherWithinLimits) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-4.5, 4.5);
  std::uniform_real_distribution<double> vel(-3.5, 3.5);
  std::uniform_real_distribution<double> acc(1.0, 7.0);
  for (int i = 0; i < 2000; ++i) {
    const MotionLimits lim{3.0, acc(rng), acc(rng)};
    const State2D start{Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng))};
    const State2D goal = rest(pos(rng), pos(rng));
    const BangBang2D traj(start, goal, lim);
    SCOPED_TRACE(::testing::Message() << "case " << i << ": p0=" << start.position_m.transpose()
                                      << " v0=" << start.velocity_mps.transpose()
                                      << " p1=" << goal.position_m.transpose());
    // A target at rest leaves every axis time continuous in alpha, so they always meet.
    ASSERT_NEAR(traj.x().duration(), traj.y().duration(), 1e-5);
    ASSERT_TRUE(traj.position(traj.duration()).isApprox(goal.position_m, 1e-9));
    ASSERT_LE(traj.velocity(traj.duration()).norm(), 1e-9);
    // Each axis keeps to its share of vmax, or to its start speed while braking from above
    // it. (The norm can exceed vmax briefly when one axis starts above its share: that axis
    // is still braking while the other already accelerates; see docs/trajectories.md.)
    const double vx_bound =
        std::max(lim.vmax_mps * std::cos(traj.splitAngle()), std::abs(start.velocity_mps.x()));
    const double vy_bound =
        std::max(lim.vmax_mps * std::sin(traj.splitAngle()), std::abs(start.velocity_mps.y()));
    const double a_bound = std::max(lim.accel_mps2, lim.brake_mps2) + 1e-9;
    for (int k = 0; k <= 200; ++k) {
      const TrajectoryPoint p = traj.at(traj.duration() * k / 200.0);
      ASSERT_LE(std::abs(p.velocity_mps.x()), vx_bound + 1e-9);
      ASSERT_LE(std::abs(p.velocity_mps.y()), vy_bound + 1e-9);
      ASSERT_LE(p.acceleration_mps2.norm(), a_bound);
    }
  }
}

TEST(BangBang2D, SpeedNormStaysWithinVmaxFromWithinVmax) {
  // Starting with each axis within its share, the norm never exceeds vmax.
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> pos(-4.5, 4.5);
  const MotionLimits lim{3.0, 3.0, 6.0};
  for (int i = 0; i < 1000; ++i) {
    const State2D start{Vec2(pos(rng), pos(rng)), Vec2::Zero()};
    const BangBang2D traj(start, rest(pos(rng), pos(rng)), lim);
    for (int k = 0; k <= 100; ++k) {
      ASSERT_LE(traj.velocity(traj.duration() * k / 100.0).norm(), lim.vmax_mps + 1e-9);
    }
  }
}

TEST(BangBang2D, NotSlowerThanTheSlowerAxisAlone) {
  // Splitting the limits can only slow each axis down, never below its solo time.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-4.0, 4.0);
  const MotionLimits lim{3.0, 3.0, 3.0};
  for (int i = 0; i < 500; ++i) {
    const Vec2 goal(pos(rng), pos(rng));
    const BangBang2D traj(rest(0, 0), rest(goal.x(), goal.y()), lim);
    const double solo = std::max(BangBang1D(0, 0, goal.x(), 0, lim).duration(),
                                 BangBang1D(0, 0, goal.y(), 0, lim).duration());
    ASSERT_GE(traj.duration(), solo - 1e-9);
    // And never slower than driving the straight line at the full limits.
    const double straight = BangBang1D(0, 0, goal.norm(), 0, lim).duration();
    ASSERT_LE(traj.duration(), straight + 1e-4);
  }
}

TEST(SampleTrajectory, IncludesStartAndEnd) {
  const BangBang2D traj(rest(0, 0), rest(1, 0), {3.0, 3.0, 3.0});
  const auto points = sampleTrajectory(traj, 0.1);
  ASSERT_GE(points.size(), 2U);
  EXPECT_DOUBLE_EQ(points.front().t_s, 0.0);
  EXPECT_DOUBLE_EQ(points.back().t_s, traj.duration());
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    EXPECT_NEAR(points[i].t_s - points[i - 1].t_s, 0.1, 1e-12);
  }
  EXPECT_THROW(sampleTrajectory(traj, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace navbench::planner
