#include "navbench/common/kalman.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>

namespace navbench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

KalmanAxisParams axis(ProcessNoise model, double process_noise, double measurement_sigma,
                      double initial_rate_sigma, bool wrapped = false) {
  return KalmanAxisParams{model, process_noise, measurement_sigma, initial_rate_sigma, wrapped};
}

// A robot-like track with round numbers: 1 cm / 0.01 rad noise, 0.5 s coast, gated jumps.
KalmanTrackParams robotParams() {
  KalmanTrackParams params;
  params.position = axis(ProcessNoise::kWhiteAccelerationDensity, 1.0, 0.01, 1.0);
  params.heading = axis(ProcessNoise::kWhiteAccelerationDensity, 1.0, 0.01, 1.0, true);
  params.max_coast_s = 0.5;
  params.reinit_distance_m = 0.5;
  params.reinit_heading_rad = 0.5;
  params.gate_sigmas = 5.0;
  return params;
}

TEST(KalmanAxis, OneStepMatchesTheHandComputedKalmanGain) {
  // q = 0, sigma = 0.1 m (r = 0.01), velocity prior 1 m/s, dt = 0.1 s:
  // P_pp = r + dt^2 = 0.02, P_pv = dt = 0.1, S = 0.03, K = (2/3, 10/3).
  KalmanAxis filter(axis(ProcessNoise::kWhiteAccelerationDensity, 0.0, 0.1, 1.0));
  filter.initialise(0.0);
  filter.predict(0.1);
  EXPECT_NEAR(filter.covariance()(0, 0), 0.02, 1e-15);
  EXPECT_NEAR(filter.covariance()(0, 1), 0.1, 1e-15);
  EXPECT_NEAR(filter.innovationVariance(), 0.03, 1e-15);
  filter.correct(0.3);
  EXPECT_NEAR(filter.value(), 0.2, 1e-12);
  EXPECT_NEAR(filter.rate(), 1.0, 1e-12);
  // P_pp' = r * P_pp / S = 0.01 * 2/3
  EXPECT_NEAR(filter.covariance()(0, 0), 0.01 * 2.0 / 3.0, 1e-15);
}

// An axis with r = 0.01 and a 1 m/s velocity prior, started at 1 m and predicted over
// `steps_s` without a measurement.
KalmanAxis predicted(ProcessNoise model, double process_noise,
                     std::initializer_list<double> steps_s) {
  KalmanAxis filter(axis(model, process_noise, 0.1, 1.0));
  filter.initialise(1.0);
  for (const double dt_s : steps_s) filter.predict(dt_s);
  return filter;
}

TEST(KalmanAxis, WhiteAccelerationDensityGivesTheContinuousModel) {
  // q = 2, dt = 0.5: P_pp = 0.01 + 0.25 + 2 * 0.125 / 3, P_pv = 0.5 + 2 * 0.25 / 2 = 0.75,
  // P_vv = 1 + 2 * 0.5 = 2.
  const KalmanAxis once = predicted(ProcessNoise::kWhiteAccelerationDensity, 2.0, {0.5});
  EXPECT_NEAR(once.covariance()(0, 0), 0.26 + 0.25 / 3.0, 1e-15);
  EXPECT_NEAR(once.covariance()(0, 1), 0.75, 1e-15);
  EXPECT_NEAR(once.covariance()(1, 0), 0.75, 1e-15);
  EXPECT_NEAR(once.covariance()(1, 1), 2.0, 1e-15);
  // The continuous model does not care how a gap is split.
  const KalmanAxis twice = predicted(ProcessNoise::kWhiteAccelerationDensity, 2.0, {0.25, 0.25});
  EXPECT_TRUE(twice.covariance().isApprox(once.covariance(), 1e-14));
}

TEST(KalmanAxis, PiecewiseAccelerationSigmaGivesTheDiscreteModel) {
  // sigma = 2 (q = 4), dt = 0.5: Q = 4 [1/64, 1/16; 1/16, 1/4],
  // P_pp = 0.01 + 0.25 + 0.0625 = 0.3225, P_pv = 0.5 + 0.25 = 0.75, P_vv = 1 + 1 = 2.
  const KalmanAxis once = predicted(ProcessNoise::kPiecewiseAccelerationSigma, 2.0, {0.5});
  EXPECT_NEAR(once.covariance()(0, 0), 0.3225, 1e-15);
  EXPECT_NEAR(once.covariance()(0, 1), 0.75, 1e-15);
  EXPECT_NEAR(once.covariance()(1, 1), 2.0, 1e-15);
  EXPECT_DOUBLE_EQ(once.value(), 1.0);  // at rest
  // Two 0.25 s steps each hold their own acceleration: P_vv = 1 + 2 * 4 * 0.0625 = 1.5.
  const KalmanAxis twice = predicted(ProcessNoise::kPiecewiseAccelerationSigma, 2.0, {0.25, 0.25});
  EXPECT_NEAR(twice.covariance()(1, 1), 1.5, 1e-15);
  EXPECT_NEAR(twice.covariance()(0, 1), 0.625, 1e-15);
}

TEST(KalmanAxis, WrappedInnovationCrossesPi) {
  KalmanAxis filter(axis(ProcessNoise::kWhiteAccelerationDensity, 1.0, 0.01, 1.0, true));
  filter.initialise(M_PI - 0.05);
  // Measured just across +pi: the innovation is +0.1, not -2 pi + 0.1.
  EXPECT_NEAR(filter.innovation(-M_PI + 0.05), 0.1, 1e-12);
  filter.correct(-M_PI + 0.05);
  EXPECT_GT(std::abs(filter.value()), M_PI - 0.06);
  EXPECT_LE(filter.value(), M_PI);
  // Not wrapped: the same numbers are 2 pi apart.
  KalmanAxis plain(axis(ProcessNoise::kWhiteAccelerationDensity, 1.0, 0.01, 1.0));
  plain.initialise(M_PI - 0.05);
  EXPECT_NEAR(plain.innovation(-M_PI + 0.05), -2.0 * M_PI + 0.1, 1e-12);
}

TEST(KalmanTrack, TwoAxesMatchTheHandComputedGainAndStayUncorrelated) {
  KalmanTrackParams params;
  params.position = axis(ProcessNoise::kWhiteAccelerationDensity, 0.0, 0.1, 1.0);
  KalmanTrack track(params);
  EXPECT_EQ(track.update(0.0, Vec2(0.0, 0.0)), TrackUpdate::kInitialised);
  // [x, y, vx, vy] layout of the prior
  Eigen::Matrix4d prior = Eigen::Matrix4d::Zero();
  prior.diagonal() << 0.01, 0.01, 1.0, 1.0;
  EXPECT_TRUE(track.positionVelocityCovariance().isApprox(prior, 1e-15));
  EXPECT_EQ(track.update(0.1, Vec2(0.3, -0.3)), TrackUpdate::kCorrected);
  EXPECT_NEAR(track.positionAt(0.1).x(), 0.2, 1e-12);
  EXPECT_NEAR(track.positionAt(0.1).y(), -0.2, 1e-12);
  EXPECT_NEAR(track.velocity().x(), 1.0, 1e-12);
  EXPECT_NEAR(track.velocity().y(), -1.0, 1e-12);
  const Eigen::Matrix4d p = track.positionVelocityCovariance();
  EXPECT_NEAR(p(0, 0), 0.01 * 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(p(1, 1), 0.01 * 2.0 / 3.0, 1e-15);
  EXPECT_EQ(p(0, 1), 0.0);
  EXPECT_EQ(p(0, 3), 0.0);
  // P_pv' = (1 - K_p) P_pv = 0.1 / 3
  EXPECT_NEAR(p(0, 2), 0.1 / 3.0, 1e-15);
  EXPECT_NEAR(p(2, 0), 0.1 / 3.0, 1e-15);
  // extrapolation at constant velocity, forwards and backwards
  EXPECT_NEAR(track.positionAt(0.6).x(), 0.7, 1e-12);
  EXPECT_NEAR(track.positionAt(0.0).y(), -0.1, 1e-12);
}

TEST(KalmanTrack, IgnoresOutOfOrderAndNonFiniteInputAndFusesAnEqualTime) {
  KalmanTrack track(robotParams());
  EXPECT_EQ(track.update(1.0, Vec2(0.0, 0.0), 0.0), TrackUpdate::kInitialised);
  EXPECT_EQ(track.update(1.1, Vec2(0.1, 0.0), 0.0), TrackUpdate::kCorrected);
  const Vec2 position_before_m = track.positionAt(1.1);
  const Vec2 velocity_before_mps = track.velocity();
  EXPECT_EQ(track.update(1.05, Vec2(5.0, 5.0), 1.0), TrackUpdate::kOutOfOrder);
  EXPECT_EQ(track.update(1.2, Vec2(NAN, 0.0), 0.0), TrackUpdate::kNonFinite);
  EXPECT_EQ(track.update(1.2, Vec2(0.2, 0.0), INFINITY), TrackUpdate::kNonFinite);
  EXPECT_EQ(track.update(NAN, Vec2(0.2, 0.0), 0.0), TrackUpdate::kNonFinite);
  EXPECT_EQ(track.positionAt(1.1), position_before_m);
  EXPECT_EQ(track.velocity(), velocity_before_mps);
  EXPECT_DOUBLE_EQ(track.lastUpdateTime(), 1.1);
  EXPECT_EQ(track.update(1.1, Vec2(0.1, 0.0), 0.0), TrackUpdate::kCorrected);
  EXPECT_FALSE(accepted(TrackUpdate::kOutOfOrder));
  EXPECT_TRUE(accepted(TrackUpdate::kReinitialised));
}

TEST(KalmanTrack, IsLostAfterMaxCoastAndRestartsAtRest) {
  KalmanTrack track(robotParams());
  EXPECT_TRUE(track.lostAt(0.0));
  for (int k = 0; k <= 10; ++k) track.update(0.1 * k, Vec2(0.1 * k, 0.0), 0.0);
  EXPECT_FALSE(track.lostAt(1.0 + 0.5));
  EXPECT_TRUE(track.lostAt(1.0 + 0.501));
  EXPECT_GT(track.velocity().x(), 0.9);
  EXPECT_EQ(track.update(1.6, Vec2(3.0, 3.0), 1.0), TrackUpdate::kReinitialised);
  EXPECT_EQ(track.velocity(), Vec2::Zero());
  EXPECT_EQ(track.positionAt(1.6), Vec2(3.0, 3.0));
  EXPECT_DOUBLE_EQ(track.headingAt(1.6), 1.0);
  track.reset();
  EXPECT_FALSE(track.initialised());
  EXPECT_EQ(track.update(0.0, Vec2(0.0, 0.0), 0.0), TrackUpdate::kInitialised);
}

TEST(KalmanTrack, GatedJumpsRestartAndAHeadingJumpRestartsOnlyTheHeading) {
  KalmanTrack track(robotParams());
  for (int k = 0; k < 30; ++k) track.update(0.02 * k, Vec2(0.02 * k, 0.0), 0.0);
  // 2 m off the prediction: far and many sigmas, a teleport.
  EXPECT_EQ(track.update(0.6, Vec2(2.0, 0.0), 0.0), TrackUpdate::kReinitialised);
  EXPECT_EQ(track.positionAt(0.6), Vec2(2.0, 0.0));
  EXPECT_EQ(track.velocity(), Vec2::Zero());
  for (int k = 31; k < 60; ++k) track.update(0.02 * k, Vec2(2.0 + 0.02 * (k - 30), 0.0), 0.0);
  const double speed_mps = track.velocity().x();
  EXPECT_GT(speed_mps, 0.9);
  // The heading flips by 2 rad alone: the heading restarts, the position is corrected.
  EXPECT_EQ(track.update(1.2, Vec2(2.6, 0.0), 2.0), TrackUpdate::kReinitialised);
  EXPECT_DOUBLE_EQ(track.headingAt(1.2), 2.0);
  EXPECT_DOUBLE_EQ(track.yawRate(), 0.0);
  EXPECT_NEAR(track.velocity().x(), speed_mps, 0.05);
  EXPECT_EQ(track.update(1.22, Vec2(2.62, 0.0), 2.0), TrackUpdate::kCorrected);
}

TEST(KalmanTrack, WithoutAGateAJumpIsCorrected) {
  KalmanTrackParams params = robotParams();
  params.reinit_distance_m = kInf;
  params.reinit_heading_rad = kInf;
  KalmanTrack track(params);
  for (int k = 0; k < 30; ++k) track.update(0.02 * k, Vec2::Zero(), 0.0);
  EXPECT_EQ(track.update(0.6, Vec2(2.0, 0.0), 2.0), TrackUpdate::kCorrected);
  EXPECT_GT(track.velocity().x(), 0.0);  // pulled towards it, not restarted
  EXPECT_LT(track.positionAt(0.6).x(), 2.0);
}

TEST(KalmanTrack, APositionOnlyTrackIgnoresHeadings) {
  KalmanTrackParams params;
  params.position = axis(ProcessNoise::kPiecewiseAccelerationSigma, 10.0, 0.002, 3.0);
  params.max_coast_s = 0.1;
  KalmanTrack track(params);
  EXPECT_EQ(track.update(0.0, Vec2(1.0, 2.0), NAN), TrackUpdate::kInitialised);
  EXPECT_EQ(track.update(0.1, Vec2(1.1, 2.0)), TrackUpdate::kCorrected);
  EXPECT_EQ(track.headingAt(0.1), 0.0);
  EXPECT_EQ(track.yawRate(), 0.0);
  EXPECT_EQ(track.headingCovariance(), Eigen::Matrix2d::Zero());
}

TEST(KalmanTrack, BadParamsThrowNamingTheField) {
  const auto message = [](const KalmanTrackParams& params) {
    try {
      KalmanTrack track(params);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  KalmanTrackParams bad = robotParams();
  bad.position.measurement_sigma = 0.0;
  EXPECT_EQ(message(bad),
            "kalman track: position measurement_sigma must be finite and > 0, got 0.000000");
  bad = robotParams();
  bad.heading->process_noise = -1.0;
  EXPECT_NE(message(bad).find("heading process_noise"), std::string::npos);
  bad = robotParams();
  bad.max_coast_s = NAN;
  EXPECT_NE(message(bad).find("max_coast_s"), std::string::npos);
  bad = robotParams();
  bad.reinit_distance_m = NAN;
  EXPECT_NE(message(bad).find("reinit_distance_m"), std::string::npos);
  bad = robotParams();
  bad.gate_sigmas = 0.0;
  EXPECT_NE(message(bad).find("gate_sigmas"), std::string::npos);
  // An infinite gate distance is valid: the gate is off.
  bad = robotParams();
  bad.reinit_distance_m = kInf;
  EXPECT_NO_THROW(validate(bad));
}

}  // namespace
}  // namespace navbench
