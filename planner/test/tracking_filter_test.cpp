#include "navbench/planner/tracking_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace navbench::planner {
namespace {

constexpr double kFrame_s = 1.0 / 60.0;

// The filter's mechanics (hand-computed gains, wrapping, bad input, lifecycle) are tested in
// common/test/kalman_test.cpp; these tests pin the planner's configuration of it.
KalmanTrack robotFilter(const TrackingFilterParams& params = {}) {
  return KalmanTrack(robotTrackParams(params));
}
KalmanTrack ballFilter() { return KalmanTrack(ballTrackParams(BallFilterParams{})); }

TEST(PlannerRobotTrack, FirstUpdateInitialisesAtRest) {
  KalmanTrack filter = robotFilter();
  EXPECT_FALSE(filter.initialised());
  EXPECT_TRUE(filter.lostAt(0.0));
  EXPECT_EQ(filter.update(2.0, Vec2(1.0, -1.0), 0.5), TrackUpdate::kInitialised);
  EXPECT_TRUE(filter.initialised());
  const RobotState s = robotStateAt(filter, 2.5);
  EXPECT_TRUE(s.position_m.isApprox(Vec2(1.0, -1.0)));
  EXPECT_EQ(s.velocity_mps, Vec2::Zero());
  EXPECT_DOUBLE_EQ(s.heading_rad, 0.5);
  EXPECT_DOUBLE_EQ(filter.lastUpdateTime(), 2.0);
  EXPECT_NEAR(filter.positionVelocityCovariance()(0, 0), 0.0013 * 0.0013, 1e-15);
  EXPECT_NEAR(filter.headingCovariance()(1, 1), 25.0, 1e-12);
}

struct ConvergenceStats {
  double filter_velocity_rms_mps = 0.0;
  double difference_velocity_rms_mps = 0.0;
  double filter_yaw_rate_rms_radps = 0.0;
  double difference_yaw_rate_rms_radps = 0.0;
  double filter_position_rms_m = 0.0;
  int samples = 0;
};

// A robot at constant velocity and yaw rate seen with the realistic preset's noise and
// dropouts; errors are collected after a 1 s settling time.
ConvergenceStats runConstantVelocity(std::uint64_t seed, const Vec2& velocity_mps,
                                     double yaw_rate_radps) {
  const TrackingFilterParams params;
  KalmanTrack filter = robotFilter(params);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> position_noise(0.0, params.position_sigma_m);
  std::normal_distribution<double> heading_noise(0.0, params.heading_sigma_rad);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vec2 start(-1.0, 0.5);
  ConvergenceStats stats;
  bool have_previous = false;
  double previous_t = 0.0;
  Vec2 previous_p = Vec2::Zero();
  double previous_h = 0.0;
  for (int frame = 0; frame < 240; ++frame) {
    const double t = frame * kFrame_s;
    if (unit(rng) < 0.02) continue;  // dropped detection
    const Vec2 truth = start + t * velocity_mps;
    const Vec2 z = truth + Vec2(position_noise(rng), position_noise(rng));
    const double h = wrapAngle(0.3 + yaw_rate_radps * t + heading_noise(rng));
    EXPECT_TRUE(accepted(filter.update(t, z, h)));
    if (have_previous && t >= 1.0) {
      const RobotState s = robotStateAt(filter, t);
      const Vec2 fd = (z - previous_p) / (t - previous_t);
      const double fd_omega = wrapAngle(h - previous_h) / (t - previous_t);
      stats.filter_velocity_rms_mps += (s.velocity_mps - velocity_mps).squaredNorm();
      stats.difference_velocity_rms_mps += (fd - velocity_mps).squaredNorm();
      stats.filter_yaw_rate_rms_radps += std::pow(s.yaw_rate_radps - yaw_rate_radps, 2);
      stats.difference_yaw_rate_rms_radps += std::pow(fd_omega - yaw_rate_radps, 2);
      stats.filter_position_rms_m += (s.position_m - truth).squaredNorm();
      ++stats.samples;
    }
    have_previous = true;
    previous_t = t;
    previous_p = z;
    previous_h = h;
  }
  const double n = stats.samples;
  stats.filter_velocity_rms_mps = std::sqrt(stats.filter_velocity_rms_mps / n);
  stats.difference_velocity_rms_mps = std::sqrt(stats.difference_velocity_rms_mps / n);
  stats.filter_yaw_rate_rms_radps = std::sqrt(stats.filter_yaw_rate_rms_radps / n);
  stats.difference_yaw_rate_rms_radps = std::sqrt(stats.difference_yaw_rate_rms_radps / n);
  stats.filter_position_rms_m = std::sqrt(stats.filter_position_rms_m / n);
  return stats;
}

TEST(PlannerRobotTrack, ConvergesOnANoisyConstantVelocityTrack) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const ConvergenceStats s = runConstantVelocity(seed, Vec2(1.2, -0.7), 2.0);
    ASSERT_GT(s.samples, 100);
    // Finite differences of 1.3 mm noise at 60 Hz: about 1.3e-3 * sqrt(2) * 60 * sqrt(2)
    // = 0.156 m/s (two axes); the filter must be several times better (the process noise
    // that lets it follow a 3 m/s^2 manoeuvre caps the gain near 3x).
    EXPECT_GT(s.difference_velocity_rms_mps, 0.12) << "seed " << seed;
    EXPECT_LT(s.filter_velocity_rms_mps, s.difference_velocity_rms_mps / 2.5) << "seed " << seed;
    EXPECT_LT(s.filter_yaw_rate_rms_radps, s.difference_yaw_rate_rms_radps / 2.5)
        << "seed " << seed;
    // Raw detections are off by 1.3 mm * sqrt(2) = 1.84 mm (RMS, two axes).
    EXPECT_LT(s.filter_position_rms_m, 0.0013 * std::sqrt(2.0)) << "seed " << seed;
    if (seed == 1) {
      std::printf(
          "velocity RMS: filter %.4f vs finite difference %.4f m/s; yaw rate: filter "
          "%.4f vs %.4f rad/s; position: filter %.5f m\n",
          s.filter_velocity_rms_mps, s.difference_velocity_rms_mps, s.filter_yaw_rate_rms_radps,
          s.difference_yaw_rate_rms_radps, s.filter_position_rms_m);
    }
  }
}

TEST(PlannerRobotTrack, FollowsAnAccelerationWithBoundedLag) {
  // 3 m/s^2 from rest for 1 s (the robots' acceleration limit), seeded noise.
  KalmanTrack filter = robotFilter();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, TrackingFilterParams{}.position_sigma_m);
  double worst_error = 0.0;
  for (int frame = 0; frame <= 60; ++frame) {
    const double t = frame * kFrame_s;
    filter.update(t, Vec2(1.5 * t * t + noise(rng), noise(rng)), 0.0);
    if (t >= 0.5) {
      const double vx_mps = robotStateAt(filter, t).velocity_mps.x();
      worst_error = std::max(worst_error, std::abs(vx_mps - 3.0 * t));
    }
  }
  std::printf("velocity error while accelerating at 3 m/s^2: at most %.3f m/s\n", worst_error);
  EXPECT_LT(worst_error, 0.25);
}

TEST(PlannerRobotTrack, CoastsThroughDroppedDetections) {
  KalmanTrack filter = robotFilter();
  const Vec2 v(2.0, 1.0);
  int frame = 0;
  for (; frame < 60; ++frame) filter.update(frame * kFrame_s, frame * kFrame_s * v, 0.0);
  const double last_t = (frame - 1) * kFrame_s;
  // 12 frames (0.2 s) missing: the estimate keeps moving at the tracked velocity.
  const double gap_t = last_t + 12 * kFrame_s;
  EXPECT_FALSE(filter.lostAt(gap_t));
  EXPECT_LT((robotStateAt(filter, gap_t).position_m - gap_t * v).norm(), 0.005);
  EXPECT_EQ(filter.update(gap_t, gap_t * v, 0.0), TrackUpdate::kCorrected);
  EXPECT_LT((robotStateAt(filter, gap_t).velocity_mps - v).norm(), 0.02);
  // The coast grew the covariance, and the correction shrank it again.
  EXPECT_LT(filter.positionVelocityCovariance()(0, 0), 1e-5);
}

TEST(PlannerRobotTrack, WrapsHeadingAcrossPi) {
  // Fast (3 rad/s) and slow (0.1 rad/s) turns through +pi at t = 1.5 s with seeded 0.01 rad
  // noise; the slow one has several frames where the prediction and the detection straddle
  // +-pi.
  for (const double omega : {3.0, 0.1}) {
    KalmanTrack filter = robotFilter();
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, TrackingFilterParams{}.heading_sigma_rad);
    const double start = M_PI - 1.5 * omega;
    double worst_error = 0.0;
    double yaw_rate_sq = 0.0;
    int settled = 0;
    int straddles = 0;
    for (int frame = 0; frame < 180; ++frame) {
      const double t = frame * kFrame_s;
      const double truth = wrapAngle(start + omega * t);
      const double measured = wrapAngle(truth + noise(rng));
      if (frame > 0 && std::abs(filter.headingAt(t) - measured) > M_PI) ++straddles;
      ASSERT_EQ(filter.update(t, Vec2::Zero(), measured),
                frame == 0 ? TrackUpdate::kInitialised : TrackUpdate::kCorrected)
          << "omega " << omega << " t " << t;
      const RobotState s = robotStateAt(filter, t);
      EXPECT_GT(s.heading_rad, -M_PI);
      EXPECT_LE(s.heading_rad, M_PI);
      if (t > 0.5) {
        worst_error = std::max(worst_error, std::abs(wrapAngle(s.heading_rad - truth)));
        yaw_rate_sq += std::pow(s.yaw_rate_radps - omega, 2);
        ++settled;
      }
    }
    if (omega < 1.0) {
      EXPECT_GT(straddles, 2);
    }
    EXPECT_LT(worst_error, 0.03) << "omega " << omega;  // 3 sigma of the detection noise
    EXPECT_LT(std::sqrt(yaw_rate_sq / settled), 0.4) << "omega " << omega;
    // Extrapolation wraps too.
    const double t_end = 179 * kFrame_s + 0.5;
    EXPECT_NEAR(wrapAngle(filter.headingAt(t_end) - (start + omega * t_end)), 0.0, 0.2);
  }
}

TEST(PlannerRobotTrack, LosesATrackAfterMaxCoast) {
  KalmanTrack filter = robotFilter();
  for (int frame = 0; frame < 30; ++frame) {
    filter.update(frame * kFrame_s, Vec2(frame * kFrame_s, 0.0), 0.0);
  }
  const double last = 29 * kFrame_s;
  EXPECT_FALSE(filter.lostAt(last + 0.499));
  EXPECT_TRUE(filter.lostAt(last + 0.501));
  EXPECT_GT(robotStateAt(filter, last).velocity_mps.x(), 0.9);
  // Seen again after the coast: a new track at rest, nothing kept from the old one.
  EXPECT_EQ(filter.update(last + 0.6, Vec2(3.0, 3.0), 1.0), TrackUpdate::kReinitialised);
  EXPECT_EQ(robotStateAt(filter, last + 0.6).velocity_mps, Vec2::Zero());
  EXPECT_TRUE(robotStateAt(filter, last + 0.6).position_m.isApprox(Vec2(3.0, 3.0)));
}

TEST(PlannerRobotTrack, RestartsOnATeleport) {
  KalmanTrack filter = robotFilter();
  for (int frame = 0; frame < 30; ++frame) filter.update(frame * kFrame_s, Vec2::Zero(), 0.0);
  EXPECT_EQ(filter.update(30 * kFrame_s, Vec2(2.0, 0.0), 0.0), TrackUpdate::kReinitialised);
  EXPECT_TRUE(robotStateAt(filter, 30 * kFrame_s).position_m.isApprox(Vec2(2.0, 0.0)));
  // A heading flip alone restarts the heading.
  EXPECT_EQ(filter.update(31 * kFrame_s, Vec2(2.0, 0.0), 2.0), TrackUpdate::kReinitialised);
  EXPECT_DOUBLE_EQ(robotStateAt(filter, 31 * kFrame_s).heading_rad, 2.0);
  EXPECT_EQ(filter.update(32 * kFrame_s, Vec2(2.0, 0.0), 2.0), TrackUpdate::kCorrected);
}

TEST(PlannerRobotTrack, RejectsInvalidParameters) {
  TrackingFilterParams bad;
  bad.position_sigma_m = 0.0;
  EXPECT_THROW(KalmanTrack{robotTrackParams(bad)}, std::invalid_argument);
  bad = {};
  bad.max_coast_s = NAN;
  EXPECT_THROW(KalmanTrack{robotTrackParams(bad)}, std::invalid_argument);
  bad = {};
  bad.accel_density_m2ps3 = -1.0;
  EXPECT_THROW(KalmanTrack{robotTrackParams(bad)}, std::invalid_argument);
}

TEST(PlannerBallTrack, FollowsAKickWithinAFewFrames) {
  KalmanTrack filter = ballFilter();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, BallFilterParams{}.position_sigma_m);
  Vec2 truth(0.5, 0.5);
  const Vec2 kick(4.0, -1.0);
  TrackUpdate at_kick = TrackUpdate::kCorrected;
  for (int frame = 0; frame < 90; ++frame) {
    const double t = frame * kFrame_s;
    if (frame > 30) truth += kick * kFrame_s;  // kicked at frame 30
    const TrackUpdate result = filter.update(t, truth + Vec2(noise(rng), noise(rng)));
    if (frame == 31) at_kick = result;
    if (frame == 29) {
      EXPECT_LT(filter.velocity().norm(), 0.08);
    }
  }
  // The 7 cm jump from rest is implausible for a settled filter: restarted.
  EXPECT_EQ(at_kick, TrackUpdate::kReinitialised);
  EXPECT_LT((filter.velocity() - kick).norm(), 0.1);
  EXPECT_LT((filter.positionAt(filter.lastUpdateTime()) - truth).norm(), 0.005);
  EXPECT_TRUE(filter.lostAt(89 * kFrame_s + 0.51));
  EXPECT_EQ(filter.update(0.0, Vec2::Zero()), TrackUpdate::kOutOfOrder);
}

}  // namespace
}  // namespace navbench::planner
