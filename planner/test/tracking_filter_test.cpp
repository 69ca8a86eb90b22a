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

TEST(ConstantVelocityFilter, OneStepMatchesTheHandComputedKalmanGain) {
  // q = 0, sigma = 0.1 m (r = 0.01), velocity prior 1 m/s, dt = 0.1 s:
  // P_pp = r + dt^2 = 0.02, P_pv = dt = 0.1, S = 0.03, K = (2/3, 10/3).
  ConstantVelocityFilter filter(0.0, 0.1, 1.0);
  filter.initialise(Vec2(0.0, 0.0));
  filter.predict(0.1);
  EXPECT_NEAR(filter.covariance()(0, 0), 0.02, 1e-15);
  EXPECT_NEAR(filter.covariance()(0, 2), 0.1, 1e-15);
  filter.correct(Vec2(0.3, -0.3));
  EXPECT_NEAR(filter.position().x(), 0.2, 1e-12);
  EXPECT_NEAR(filter.position().y(), -0.2, 1e-12);
  EXPECT_NEAR(filter.velocity().x(), 1.0, 1e-12);
  EXPECT_NEAR(filter.velocity().y(), -1.0, 1e-12);
  // P_pp' = r * P_pp / S = 0.01 * 2/3; the axes stay uncorrelated.
  EXPECT_NEAR(filter.covariance()(0, 0), 0.01 * 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(filter.covariance()(0, 1), 0.0, 1e-15);
}

TEST(HeadingFilter, InnovationIsWrapped) {
  HeadingFilter filter(1.0, 0.01, 1.0);
  filter.initialise(M_PI - 0.05);
  // Measured just across +pi: the innovation is +0.1, not -2 pi + 0.1.
  EXPECT_NEAR(filter.innovation(-M_PI + 0.05), 0.1, 1e-12);
  filter.correct(-M_PI + 0.05);
  EXPECT_GT(std::abs(filter.heading()), M_PI - 0.06);
  EXPECT_LE(filter.heading(), M_PI);
}

TEST(RobotTrackingFilter, FirstUpdateInitialisesAtRest) {
  RobotTrackingFilter filter;
  EXPECT_FALSE(filter.initialised());
  EXPECT_TRUE(filter.lostAt(0.0));
  EXPECT_EQ(filter.update(2.0, Vec2(1.0, -1.0), 0.5), FilterUpdate::kInitialised);
  EXPECT_TRUE(filter.initialised());
  const RobotState s = filter.stateAt(2.5);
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
  RobotTrackingFilter filter(params);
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
      const RobotState s = filter.stateAt(t);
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

TEST(RobotTrackingFilter, ConvergesOnANoisyConstantVelocityTrack) {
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
      std::printf("velocity RMS: filter %.4f vs finite difference %.4f m/s; yaw rate: filter "
                  "%.4f vs %.4f rad/s; position: filter %.5f m\n",
                  s.filter_velocity_rms_mps, s.difference_velocity_rms_mps,
                  s.filter_yaw_rate_rms_radps, s.difference_yaw_rate_rms_radps,
                  s.filter_position_rms_m);
    }
  }
}

TEST(RobotTrackingFilter, FollowsAnAccelerationWithBoundedLag) {
  // 3 m/s^2 from rest for 1 s (the robots' acceleration limit), seeded noise.
  RobotTrackingFilter filter;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, filter.params().position_sigma_m);
  double worst_error = 0.0;
  for (int frame = 0; frame <= 60; ++frame) {
    const double t = frame * kFrame_s;
    filter.update(t, Vec2(1.5 * t * t + noise(rng), noise(rng)), 0.0);
    if (t >= 0.5) {
      worst_error = std::max(worst_error, std::abs(filter.stateAt(t).velocity_mps.x() - 3.0 * t));
    }
  }
  std::printf("velocity error while accelerating at 3 m/s^2: at most %.3f m/s\n", worst_error);
  EXPECT_LT(worst_error, 0.25);
}

TEST(RobotTrackingFilter, CoastsThroughDroppedDetections) {
  RobotTrackingFilter filter;
  const Vec2 v(2.0, 1.0);
  int frame = 0;
  for (; frame < 60; ++frame) filter.update(frame * kFrame_s, frame * kFrame_s * v, 0.0);
  const double last_t = (frame - 1) * kFrame_s;
  // 12 frames (0.2 s) missing: the estimate keeps moving at the tracked velocity.
  const double gap_t = last_t + 12 * kFrame_s;
  EXPECT_FALSE(filter.lostAt(gap_t));
  EXPECT_LT((filter.stateAt(gap_t).position_m - gap_t * v).norm(), 0.005);
  EXPECT_EQ(filter.update(gap_t, gap_t * v, 0.0), FilterUpdate::kCorrected);
  EXPECT_LT((filter.stateAt(gap_t).velocity_mps - v).norm(), 0.02);
  // The coast grew the covariance, and the correction shrank it again.
  EXPECT_LT(filter.positionVelocityCovariance()(0, 0), 1e-5);
}

TEST(RobotTrackingFilter, WrapsHeadingAcrossPi) {
  // Fast (3 rad/s) and slow (0.1 rad/s) turns through +pi at t = 1.5 s with seeded 0.01 rad
  // noise; the slow one has several frames where the prediction and the detection straddle
  // +-pi.
  for (const double omega : {3.0, 0.1}) {
    RobotTrackingFilter filter;
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, filter.params().heading_sigma_rad);
    const double start = M_PI - 1.5 * omega;
    double worst_error = 0.0;
    double yaw_rate_sq = 0.0;
    int settled = 0;
    int straddles = 0;
    for (int frame = 0; frame < 180; ++frame) {
      const double t = frame * kFrame_s;
      const double truth = wrapAngle(start + omega * t);
      const double measured = wrapAngle(truth + noise(rng));
      if (frame > 0 && std::abs(filter.stateAt(t).heading_rad - measured) > M_PI) ++straddles;
      ASSERT_EQ(filter.update(t, Vec2::Zero(), measured),
                frame == 0 ? FilterUpdate::kInitialised : FilterUpdate::kCorrected)
          << "omega " << omega << " t " << t;
      const RobotState s = filter.stateAt(t);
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
    EXPECT_NEAR(wrapAngle(filter.stateAt(t_end).heading_rad - (start + omega * t_end)), 0.0, 0.2);
  }
}

TEST(RobotTrackingFilter, IgnoresOutOfOrderAndNonFiniteUpdates) {
  RobotTrackingFilter filter;
  filter.update(1.0, Vec2(0.0, 0.0), 0.0);
  filter.update(1.1, Vec2(0.1, 0.0), 0.0);
  const RobotState before = filter.stateAt(1.1);
  EXPECT_EQ(filter.update(1.05, Vec2(5.0, 5.0), 1.0), FilterUpdate::kOutOfOrder);
  EXPECT_EQ(filter.update(1.2, Vec2(NAN, 0.0), 0.0), FilterUpdate::kNonFinite);
  EXPECT_EQ(filter.update(1.2, Vec2(0.2, 0.0), INFINITY), FilterUpdate::kNonFinite);
  EXPECT_EQ(filter.update(NAN, Vec2(0.2, 0.0), 0.0), FilterUpdate::kNonFinite);
  const RobotState after = filter.stateAt(1.1);
  EXPECT_EQ(before.position_m, after.position_m);
  EXPECT_EQ(before.velocity_mps, after.velocity_mps);
  EXPECT_DOUBLE_EQ(filter.lastUpdateTime(), 1.1);
  // The same instant again is a second measurement of it, fused.
  EXPECT_EQ(filter.update(1.1, Vec2(0.1, 0.0), 0.0), FilterUpdate::kCorrected);
}

TEST(RobotTrackingFilter, LosesATrackAfterMaxCoast) {
  RobotTrackingFilter filter;
  for (int frame = 0; frame < 30; ++frame) {
    filter.update(frame * kFrame_s, Vec2(frame * kFrame_s, 0.0), 0.0);
  }
  const double last = 29 * kFrame_s;
  EXPECT_FALSE(filter.lostAt(last + 0.499));
  EXPECT_TRUE(filter.lostAt(last + 0.501));
  EXPECT_GT(filter.stateAt(last).velocity_mps.x(), 0.9);
  // Seen again after the coast: a new track at rest, nothing kept from the old one.
  EXPECT_EQ(filter.update(last + 0.6, Vec2(3.0, 3.0), 1.0), FilterUpdate::kReinitialised);
  EXPECT_EQ(filter.stateAt(last + 0.6).velocity_mps, Vec2::Zero());
  EXPECT_TRUE(filter.stateAt(last + 0.6).position_m.isApprox(Vec2(3.0, 3.0)));
}

TEST(RobotTrackingFilter, RestartsOnATeleport) {
  RobotTrackingFilter filter;
  for (int frame = 0; frame < 30; ++frame) filter.update(frame * kFrame_s, Vec2::Zero(), 0.0);
  EXPECT_EQ(filter.update(30 * kFrame_s, Vec2(2.0, 0.0), 0.0), FilterUpdate::kReinitialised);
  EXPECT_TRUE(filter.stateAt(30 * kFrame_s).position_m.isApprox(Vec2(2.0, 0.0)));
  // A heading flip alone restarts the heading.
  EXPECT_EQ(filter.update(31 * kFrame_s, Vec2(2.0, 0.0), 2.0), FilterUpdate::kReinitialised);
  EXPECT_DOUBLE_EQ(filter.stateAt(31 * kFrame_s).heading_rad, 2.0);
  EXPECT_EQ(filter.update(32 * kFrame_s, Vec2(2.0, 0.0), 2.0), FilterUpdate::kCorrected);
}

TEST(RobotTrackingFilter, RejectsInvalidParameters) {
  TrackingFilterParams bad;
  bad.position_sigma_m = 0.0;
  EXPECT_THROW(RobotTrackingFilter{bad}, std::invalid_argument);
  bad = {};
  bad.max_coast_s = NAN;
  EXPECT_THROW(RobotTrackingFilter{bad}, std::invalid_argument);
  bad = {};
  bad.accel_density_m2ps3 = -1.0;
  EXPECT_THROW(RobotTrackingFilter{bad}, std::invalid_argument);
}

TEST(BallTrackingFilter, FollowsAKickWithinAFewFrames) {
  BallTrackingFilter filter;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, filter.params().position_sigma_m);
  Vec2 truth(0.5, 0.5);
  const Vec2 kick(4.0, -1.0);
  FilterUpdate at_kick = FilterUpdate::kCorrected;
  for (int frame = 0; frame < 90; ++frame) {
    const double t = frame * kFrame_s;
    if (frame > 30) truth += kick * kFrame_s;  // kicked at frame 30
    const FilterUpdate result = filter.update(t, truth + Vec2(noise(rng), noise(rng)));
    if (frame == 31) at_kick = result;
    if (frame == 29) {
      EXPECT_LT(filter.velocity().norm(), 0.08);
    }
  }
  // The 7 cm jump from rest is implausible for a settled filter: restarted.
  EXPECT_EQ(at_kick, FilterUpdate::kReinitialised);
  EXPECT_LT((filter.velocity() - kick).norm(), 0.1);
  EXPECT_LT((filter.positionAt(filter.lastUpdateTime()) - truth).norm(), 0.005);
  EXPECT_TRUE(filter.lostAt(89 * kFrame_s + 0.51));
  EXPECT_EQ(filter.update(0.0, Vec2::Zero()), FilterUpdate::kOutOfOrder);
}

}  // namespace
}  // namespace navbench::planner
