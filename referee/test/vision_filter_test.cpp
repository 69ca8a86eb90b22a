#include "navbench/referee/vision_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace navbench::referee {
namespace {

constexpr double kDt_s = 1.0 / 60.0;
const RobotKey kBlue0{Team::kBlue, 0};

VisionDetection at(const RobotKey& key, double x_m, double y_m) {
  return VisionDetection{key, Vec2(x_m, y_m)};
}

TEST(VisionFilter, ConstantVelocityIsLearnedExactlyWithoutNoise) {
  VisionFilter filter;
  FilteredFrame last;
  for (int k = 0; k < 60; ++k) {
    const double t = k * kDt_s;
    last = filter.update(t, {at(kBlue0, 1.0 + 2.0 * t, -0.5 * t)});
    ASSERT_TRUE(last.accepted);
  }
  ASSERT_EQ(last.frame.robots.size(), 1u);
  const RobotObservation& robot = last.frame.robots[0];
  EXPECT_NEAR(robot.velocity_mps.x(), 2.0, 1e-3);
  EXPECT_NEAR(robot.velocity_mps.y(), -0.5, 1e-3);
  EXPECT_NEAR(robot.position_m.x(), 1.0 + 2.0 * 59 * kDt_s, 1e-4);
  EXPECT_DOUBLE_EQ(last.frame.time_s, 59 * kDt_s);
}

TEST(VisionFilter, ANewRobotStartsAtRestAtItsDetection) {
  VisionFilter filter;
  const FilteredFrame first = filter.update(0.5, {at(kBlue0, 1.0, 2.0)});
  ASSERT_EQ(first.frame.robots.size(), 1u);
  EXPECT_EQ(first.frame.robots[0].position_m, Vec2(1.0, 2.0));
  EXPECT_EQ(first.frame.robots[0].velocity_mps, Vec2::Zero());
}

// Realistic noise (1.3 mm, seeded): the filtered speed of a robot cruising at 2 m/s stays
// inside the referee's 0.3 m/s drawn-crash band, and the filtered position is no noisier
// than a raw detection.
TEST(VisionFilter, NoisyDetectionsGiveSteadyEstimates) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 0.0013);
  VisionFilter filter;
  double worst_speed_error_mps = 0.0;
  double sum_squared_position_error_m2 = 0.0;
  int samples = 0;
  for (int k = 0; k < 600; ++k) {
    const double t = k * kDt_s;
    const FilteredFrame f = filter.update(t, {at(kBlue0, 2.0 * t + noise(rng), noise(rng))});
    if (k < 60) continue;  // converged after one second
    const RobotObservation& robot = f.frame.robots.at(0);
    worst_speed_error_mps =
        std::max(worst_speed_error_mps, (robot.velocity_mps - Vec2(2.0, 0.0)).norm());
    sum_squared_position_error_m2 += (robot.position_m - Vec2(2.0 * t, 0.0)).squaredNorm();
    ++samples;
  }
  // per axis: the rms over both axes divided by sqrt(2)
  const double rms_position_error_m = std::sqrt(sum_squared_position_error_m2 / samples / 2.0);
  std::printf("worst speed error %.4f m/s, rms position error %.5f m per axis\n",
              worst_speed_error_mps, rms_position_error_m);
  EXPECT_LT(worst_speed_error_mps, 0.3);
  EXPECT_LT(rms_position_error_m, 0.0013);
}

// A crash stops a 2 m/s robot within a frame; the estimate follows within a few frames.
TEST(VisionFilter, AnAbruptStopIsFollowedWithinSixFrames) {
  VisionFilter filter;
  double x_m = 0.0;
  for (int k = 0; k < 60; ++k) {
    filter.update(k * kDt_s, {at(kBlue0, x_m, 0.0)});
    x_m += 2.0 * kDt_s;
  }
  x_m -= 2.0 * kDt_s;  // stopped at the last position
  double speed_mps = 0.0;
  for (int k = 60; k < 66; ++k) {
    const FilteredFrame f = filter.update(k * kDt_s, {at(kBlue0, x_m, 0.0)});
    speed_mps = f.frame.robots.at(0).velocity_mps.norm();
  }
  EXPECT_LT(speed_mps, 0.5);
}

TEST(VisionFilter, AMissingRobotIsCoastedThenForgotten) {
  VisionFilter filter;
  for (int k = 0; k < 30; ++k) filter.update(k * kDt_s, {at(kBlue0, 1.0 * k * kDt_s, 0.0)});
  const RobotKey other{Team::kYellow, 3};
  // 3 frames (50 ms) without blue 0: predicted at 1 m/s
  FilteredFrame f;
  for (int k = 30; k < 33; ++k) f = filter.update(k * kDt_s, {at(other, 2.0, 2.0)});
  ASSERT_EQ(f.frame.robots.size(), 2u);
  EXPECT_EQ(f.frame.robots[0].key, kBlue0);
  EXPECT_NEAR(f.frame.robots[0].position_m.x(), 32 * kDt_s, 1e-3);
  // after max_coast_s (0.1 s) it is dropped
  for (int k = 33; k < 38; ++k) f = filter.update(k * kDt_s, {at(other, 2.0, 2.0)});
  ASSERT_EQ(f.frame.robots.size(), 1u);
  EXPECT_EQ(f.frame.robots[0].key, other);
  EXPECT_EQ(filter.trackCount(), 1u);
}

TEST(VisionFilter, BadDetectionsAndFramesAreRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  VisionFilter filter;
  const FilteredFrame f = filter.update(
      1.0, {at(kBlue0, 0.0, 0.0), at(kBlue0, 0.1, 0.0), at(RobotKey{Team::kBlue, -1}, 0, 0),
            at(RobotKey{Team::kYellow, 1}, nan, 0.0)});
  ASSERT_TRUE(f.accepted);
  ASSERT_EQ(f.rejections.size(), 3u);
  EXPECT_EQ(f.rejections[0].reason, RejectReason::kDuplicateRobot);
  EXPECT_EQ(f.rejections[1].reason, RejectReason::kNegativeRobotId);
  EXPECT_EQ(f.rejections[2].reason, RejectReason::kNonFinitePosition);
  ASSERT_EQ(f.frame.robots.size(), 1u);
  EXPECT_EQ(f.frame.robots[0].position_m, Vec2(0.0, 0.0));  // the first detection is kept

  const FilteredFrame back = filter.update(0.5, {at(kBlue0, 0.0, 0.0)});
  EXPECT_FALSE(back.accepted);
  ASSERT_EQ(back.rejections.size(), 1u);
  EXPECT_EQ(back.rejections[0].reason, RejectReason::kTimeWentBackwards);
  EXPECT_FALSE(filter.update(nan, {}).accepted);
}

TEST(VisionFilter, BadConfigThrows) {
  VisionFilterConfig config;
  config.measurement_sigma_m = 0.0;
  EXPECT_THROW(VisionFilter{config}, std::invalid_argument);
  config = {};
  config.max_coast_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW(VisionFilter{config}, std::invalid_argument);
}

}  // namespace
}  // namespace navbench::referee
