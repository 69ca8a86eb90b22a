#include "navbench/planner/bang_bang_1d.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace navbench::planner {
namespace {

MotionLimits limits(double vmax, double accel, double brake) { return {vmax, accel, brake}; }

TEST(BangBang1D, RestToRestTriangle) {
  const BangBang1D p(0.0, 0.0, 1.0, 0.0, limits(3.0, 2.0, 2.0));
  // Peak sqrt(a d) = sqrt(2) < vmax, so no cruise: T = 2 vp / a.
  EXPECT_NEAR(p.duration(), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(p.position(p.duration() / 2.0), 0.5, 1e-12);
  EXPECT_NEAR(p.velocity(p.duration() / 2.0), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(p.phaseCount(), 2);
}

TEST(BangBang1D, RestToRestTrapezoid) {
  const BangBang1D p(0.0, 0.0, 10.0, 0.0, limits(2.0, 1.0, 1.0));
  // 2 s up (2 m), 6 m at 2 m/s (3 s), 2 s down (2 m).
  EXPECT_NEAR(p.duration(), 7.0, 1e-12);
  EXPECT_NEAR(p.velocity(1.0), 1.0, 1e-12);
  EXPECT_NEAR(p.position(2.0), 2.0, 1e-12);
  EXPECT_NEAR(p.velocity(4.0), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.acceleration(4.0), 0.0);
  EXPECT_NEAR(p.acceleration(6.5), -1.0, 1e-12);
  EXPECT_NEAR(p.position(7.0), 10.0, 1e-12);
  EXPECT_EQ(p.phaseCount(), 3);
}

TEST(BangBang1D, NegativeDirectionMirrorsPositive) {
  const BangBang1D pos(0.0, 0.0, 10.0, 0.0, limits(2.0, 1.0, 1.0));
  const BangBang1D neg(0.0, 0.0, -10.0, 0.0, limits(2.0, 1.0, 1.0));
  EXPECT_NEAR(neg.duration(), pos.duration(), 1e-12);
  for (double t = 0.0; t < 7.0; t += 0.37) EXPECT_NEAR(neg.position(t), -pos.position(t), 1e-12);
}

TEST(BangBang1D, StartsMovingAwayFromGoal) {
  const BangBang1D p(0.0, -1.0, 1.0, 0.0, limits(3.0, 1.0, 1.0));
  // Brake to rest (1 s, ends at -0.5 m), then 1.5 m rest to rest: 2 sqrt(1.5) s.
  EXPECT_NEAR(p.duration(), 1.0 + 2.0 * std::sqrt(1.5), 1e-12);
  EXPECT_NEAR(p.position(1.0), -0.5, 1e-12);
  EXPECT_NEAR(p.velocity(1.0), 0.0, 1e-12);
  EXPECT_NEAR(p.peakSpeed(), std::sqrt(1.5), 1e-12);
}

TEST(BangBang1D, StartAboveVmaxBrakesToVmaxThenCruises) {
  const BangBang1D p(0.0, 4.0, 10.0, 0.0, limits(2.0, 1.0, 1.0));
  // 4 -> 2 m/s: 2 s, 6 m; cruise 2 m: 1 s; 2 -> 0: 2 s, 2 m.
  EXPECT_NEAR(p.duration(), 5.0, 1e-12);
  EXPECT_NEAR(p.velocity(1.0), 3.0, 1e-12);
  EXPECT_NEAR(p.velocity(2.5), 2.0, 1e-12);
  EXPECT_NEAR(p.position(2.0), 6.0, 1e-12);
}

TEST(BangBang1D, StartAboveVmaxOvershootsAndComesBack) {
  const BangBang1D p(0.0, 4.0, 2.0, 0.0, limits(2.0, 1.0, 1.0));
  // Stopping takes 4 s and 8 m, then 6 m back at vmax 2: 2 s + 1 s cruise + 2 s.
  EXPECT_NEAR(p.duration(), 9.0, 1e-12);
  EXPECT_NEAR(p.position(4.0), 8.0, 1e-12);
  EXPECT_NEAR(p.velocity(6.5), -2.0, 1e-12);
  EXPECT_NEAR(p.position(9.0), 2.0, 1e-12);
}

TEST(BangBang1D, NonZeroTargetVelocity) {
  const BangBang1D p(0.0, 0.0, 2.0, 1.0, limits(3.0, 1.0, 1.0));
  // vp^2 = (2 a d + v0^2 + v1^2) / 2 = 2.5; T = vp + (vp - 1).
  const double vp = std::sqrt(2.5);
  EXPECT_NEAR(p.duration(), 2.0 * vp - 1.0, 1e-12);
  EXPECT_NEAR(p.velocity(p.duration()), 1.0, 1e-12);
  // After the end it keeps the target velocity.
  EXPECT_NEAR(p.position(p.duration() + 0.5), 2.5, 1e-12);
}

TEST(BangBang1D, TargetVelocityTooHighForDistanceBacksUpFirst) {
  const BangBang1D p(0.0, 0.0, 1.0, 2.0, limits(3.0, 1.0, 1.0));
  // Reaching 2 m/s from rest needs 2 m; with 1 m available it backs up to -1 m/s first:
  // 0 -> -1 (1 s, -0.5 m), -1 -> 0 (1 s, -0.5 m), 0 -> 2 (2 s, 2 m).
  EXPECT_NEAR(p.duration(), 4.0, 1e-12);
  EXPECT_NEAR(p.velocity(1.0), -1.0, 1e-12);
  EXPECT_NEAR(p.position(2.0), -1.0, 1e-12);
}

TEST(BangBang1D, SeparateBrakingLimit) {
  const BangBang1D p(0.0, 0.0, 10.0, 0.0, limits(10.0, 1.0, 4.0));
  // vp^2 (1/2 + 1/8) = 10 -> vp = 4: 4 s up (8 m), 1 s down (2 m).
  EXPECT_NEAR(p.duration(), 5.0, 1e-12);
  EXPECT_NEAR(p.acceleration(3.9), 1.0, 1e-12);
  EXPECT_NEAR(p.acceleration(4.1), -4.0, 1e-12);
  EXPECT_NEAR(p.position(4.0), 8.0, 1e-12);
}

TEST(BangBang1D, SeparateBrakingWhileMovingAway) {
  const BangBang1D p(0.0, -2.0, 0.0, 0.0, limits(10.0, 1.0, 2.0));
  // Brake 2 -> 0 at 2 m/s^2 (1 s, -1 m), then 1 m: vp^2 (1/2 + 1/4) = 1.
  const double vp = std::sqrt(4.0 / 3.0);
  EXPECT_NEAR(p.duration(), 1.0 + vp / 1.0 + vp / 2.0, 1e-12);
  EXPECT_NEAR(p.acceleration(0.5), 2.0, 1e-12);
  EXPECT_NEAR(p.acceleration(1.5), 1.0, 1e-12);
}

TEST(BangBang1D, AlreadyThereIsZeroDuration) {
  const BangBang1D p(1.5, 0.0, 1.5, 0.0, limits(3.0, 3.0, 3.0));
  EXPECT_DOUBLE_EQ(p.duration(), 0.0);
  EXPECT_DOUBLE_EQ(p.position(1.0), 1.5);
  EXPECT_EQ(p.phaseCount(), 0);
}

TEST(BangBang1D, ExactStopUsesDirectRamp) {
  // The stopping distance from 1 m/s at 1 m/s^2 is exactly 0.5 m.
  const BangBang1D p(0.0, 1.0, 0.5, 0.0, limits(3.0, 1.0, 1.0));
  EXPECT_NEAR(p.duration(), 1.0, 1e-9);
  EXPECT_EQ(p.phaseCount(), 1);
}

TEST(BangBang1D, EvaluationOutsideTheProfileIsClamped) {
  const BangBang1D p(0.0, 1.0, 3.0, 0.0, limits(3.0, 1.0, 1.0));
  EXPECT_DOUBLE_EQ(p.position(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(p.velocity(-1.0), 1.0);
  EXPECT_DOUBLE_EQ(p.position(p.duration() + 10.0), 3.0);
  EXPECT_DOUBLE_EQ(p.velocity(p.duration() + 10.0), 0.0);
  EXPECT_DOUBLE_EQ(p.acceleration(p.duration() + 10.0), 0.0);
}

TEST(BangBang1D, InvalidLimitsThrow) {
  EXPECT_THROW(BangBang1D(0, 0, 1, 0, limits(0.0, 1.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(BangBang1D(0, 0, 1, 0, limits(1.0, -1.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(BangBang1D(0, 0, 1, 0, limits(1.0, 1.0, NAN)), std::invalid_argument);
}

// The symmetric-limit closed form of reference.md, written out independently.
double referenceDuration(double s0, double v0, double s1, double v1, double vmax, double a) {
  const auto dist = [a](double va, double vb) { return (va + vb) * std::abs(vb - va) / (2 * a); };
  const double d = s1 - s0;
  const double sigma = d >= dist(v0, v1) ? 1.0 : -1.0;
  const double vp = sigma * std::sqrt((2 * a * sigma * d + v0 * v0 + v1 * v1) / 2);
  if (std::abs(vp) <= vmax) return (std::abs(vp - v0) + std::abs(vp - v1)) / a;
  const double vc = sigma * vmax;
  const double cruise = (d - dist(v0, vc) - dist(vc, v1)) / vc;
  return (std::abs(vc - v0) + std::abs(vc - v1)) / a + cruise;
}

TEST(BangBang1D, MatchesReferenceClosedFormForSymmetricLimits) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-5.0, 5.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> lim(0.5, 5.0);
  for (int i = 0; i < 5000; ++i) {
    const double vmax = lim(rng);
    const double a = lim(rng);
    // v0 within vmax: the reference form assumes it.
    const double s0 = pos(rng), s1 = pos(rng), v0 = vmax * unit(rng), v1 = vmax * unit(rng);
    const BangBang1D p(s0, v0, s1, v1, limits(vmax, a, a));
    ASSERT_NEAR(p.duration(), referenceDuration(s0, v0, s1, v1, vmax, a), 1e-9)
        << "case " << i << ": s0=" << s0 << " v0=" << v0 << " s1=" << s1 << " v1=" << v1
        << " vmax=" << vmax << " a=" << a;
  }
}

TEST(BangBang1D, PropertiesHoldOnRandomCases) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(-6.0, 6.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> vlim(0.5, 4.0);
  std::uniform_real_distribution<double> alim(0.5, 8.0);
  for (int i = 0; i < 4000; ++i) {
    const MotionLimits lim = limits(vlim(rng), alim(rng), alim(rng));
    const double s0 = pos(rng), s1 = pos(rng);
    // A quarter of the cases start faster than vmax.
    const double v0 = (i % 4 == 0 ? 2.0 : 1.0) * lim.vmax_mps * unit(rng);
    const double v1 = lim.vmax_mps * unit(rng);
    const BangBang1D p(s0, v0, s1, v1, lim);
    SCOPED_TRACE(::testing::Message()
                 << "case " << i << ": s0=" << s0 << " v0=" << v0 << " s1=" << s1 << " v1=" << v1);
    const double T = p.duration();
    ASSERT_TRUE(std::isfinite(T));
    ASSERT_GE(T, 0.0);

    const double v_bound = std::max(lim.vmax_mps, std::abs(v0)) + 1e-9;
    const double a_bound = std::max(lim.accel_mps2, lim.brake_mps2);
    const int steps = 1000;
    const double dt = T / steps;
    State1D prev = p.at(0.0);
    ASSERT_DOUBLE_EQ(prev.s_m, s0);
    ASSERT_DOUBLE_EQ(prev.v_mps, v0);
    for (int k = 1; k <= steps; ++k) {
      // Stop just short of the end so the last check sees the accumulated phases, not the
      // pinned target.
      const double t = k == steps ? std::nextafter(T, 0.0) : k * dt;
      const State1D cur = p.at(t);
      const double h = t - (k - 1) * dt;
      ASSERT_LE(std::abs(cur.v_mps), v_bound);
      if (cur.a_mps2 * cur.v_mps > 0.0) {
        ASSERT_LE(std::abs(cur.a_mps2), lim.accel_mps2 + 1e-9);  // speeding up
      } else {
        ASSERT_LE(std::abs(cur.a_mps2), lim.brake_mps2 + 1e-9);  // slowing down
      }
      // Continuity: a bounded acceleration bounds the change over one step.
      ASSERT_LE(std::abs(cur.v_mps - prev.v_mps), a_bound * h + 1e-9);
      ASSERT_LE(std::abs(cur.s_m - prev.s_m - prev.v_mps * h), 0.5 * a_bound * h * h + 1e-9);
      prev = cur;
    }
    ASSERT_NEAR(prev.s_m, s1, 1e-6);
    ASSERT_NEAR(prev.v_mps, v1, 1e-6);
    ASSERT_DOUBLE_EQ(p.position(T), s1);
    ASSERT_DOUBLE_EQ(p.velocity(T), v1);
  }
}

TEST(BangBang1D, FasterLimitsNeverTakeLonger) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-4.0, 4.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double s1 = pos(rng), v0 = 2.0 * unit(rng);
    const BangBang1D slow(0.0, v0, s1, 0.0, limits(2.0, 2.0, 2.0));
    const BangBang1D fast(0.0, v0, s1, 0.0, limits(2.0, 2.0, 4.0));
    ASSERT_LE(fast.duration(), slow.duration() + 1e-9) << "s1=" << s1 << " v0=" << v0;
  }
}

}  // namespace
}  // namespace navbench::planner
