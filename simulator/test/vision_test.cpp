#include "navbench/sim/vision.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace navbench::sim {
namespace {

constexpr double kFrameRateHz = 60.0;

// A synthetic truth: robot i moves at constant velocity and spins through +-pi, the ball
// rolls; everything is an exact function of time so the delayed view is known.
Vec2 robotPosition(int i, double t) { return Vec2(-1.0 + 0.3 * i + 0.7 * t, 0.5 - 0.4 * t); }
double robotTheta(int i, double t) { return wrapAngle(3.0 + 0.2 * i + 4.0 * t); }
Eigen::Vector3d ballPosition(double t) { return Eigen::Vector3d(2.0 - 1.5 * t, 0.1 * t, 0.0215); }

WorldState truthAt(std::int64_t frame, int robots = 3) {
  WorldState s;
  s.frame = frame;
  s.time_s = static_cast<double>(frame) / kFrameRateHz;
  for (int i = 0; i < robots; ++i) {
    RobotState r;
    r.robot = RobotKey{i % 2 == 0 ? Team::kBlue : Team::kYellow, i};
    r.position_m = robotPosition(i, s.time_s);
    r.theta_rad = robotTheta(i, s.time_s);
    s.robots.push_back(r);
  }
  std::sort(s.robots.begin(), s.robots.end(),
            [](const RobotState& a, const RobotState& b) { return a.robot < b.robot; });
  s.ball.position_m = ballPosition(s.time_s);
  return s;
}

TEST(RealismPresetTest, PresetsCarryTheDocumentedValues) {
  const RealismConfig none = realismPreset("none");
  EXPECT_EQ(none.robot_position_sigma_m, 0.0);
  EXPECT_EQ(none.robot_angle_sigma_rad, 0.0);
  EXPECT_EQ(none.ball_position_sigma_m, 0.0);
  EXPECT_EQ(none.robot_missing_probability, 0.0);
  EXPECT_EQ(none.ball_missing_probability, 0.0);
  EXPECT_EQ(none.latency_s, 0.035);
  EXPECT_EQ(none.processing_s, 0.005);
  const RealismConfig real = realismPreset("realistic");
  EXPECT_EQ(real.name, "realistic");
  EXPECT_EQ(real.robot_position_sigma_m, 0.0013);
  EXPECT_EQ(real.robot_angle_sigma_rad, 0.01);
  EXPECT_EQ(real.ball_position_sigma_m, 0.0014);
  EXPECT_EQ(real.robot_missing_probability, 0.02);
  EXPECT_EQ(real.ball_missing_probability, 0.05);
  EXPECT_EQ(real.latency_s, 0.035);
  EXPECT_EQ(real.processing_s, 0.010);
  EXPECT_THROW(realismPreset("perfect"), std::invalid_argument);
}

TEST(VisionModelTest, RejectsInconsistentRealism) {
  RealismConfig bad = realismPreset("none");
  bad.robot_position_sigma_m = -0.001;
  EXPECT_THROW(VisionModel(bad, 1), std::invalid_argument);
  bad = realismPreset("none");
  bad.ball_missing_probability = 1.5;
  EXPECT_THROW(VisionModel(bad, 1), std::invalid_argument);
  bad = realismPreset("none");
  bad.processing_s = 0.05;  // would claim a capture after the real one
  VisionModel vision(realismPreset("none"), 1);
  EXPECT_THROW(vision.setRealism(bad), std::invalid_argument);
  EXPECT_EQ(vision.realism().processing_s, 0.005);  // unchanged after the refusal
}

TEST(VisionModelTest, EmptyUntilLatencyOfHistoryExists) {
  VisionModel vision(realismPreset("none"), 1);
  // 0.035 s is 2.1 frames: frames 0..2 cannot be shown yet, frame 3 can
  EXPECT_FALSE(vision.observe(truthAt(0)).has_value());
  EXPECT_FALSE(vision.observe(truthAt(1)).has_value());
  EXPECT_FALSE(vision.observe(truthAt(2)).has_value());
  EXPECT_TRUE(vision.observe(truthAt(3)).has_value());
  vision.clearHistory();
  EXPECT_FALSE(vision.observe(truthAt(4)).has_value());
}

TEST(VisionModelTest, NoneShowsTheTruthExactlyLatencyAgo) {
  VisionModel vision(realismPreset("none"), 1);
  const double latency = vision.realism().latency_s;
  std::int64_t expected_number = 0;
  for (std::int64_t f = 0; f < 240; ++f) {
    const auto frame = vision.observe(truthAt(f));
    if (!frame) continue;
    const double sent = static_cast<double>(f) / kFrameRateHz;
    const double capture = sent - latency;
    EXPECT_EQ(frame->frame_number, expected_number++);
    EXPECT_EQ(frame->sent_time_s, sent);
    EXPECT_DOUBLE_EQ(frame->stamped_capture_time_s, sent - 0.005);
    EXPECT_DOUBLE_EQ(frame->true_capture_time_s, capture);
    ASSERT_EQ(frame->robots.size(), 3u);
    for (const RobotDetection& d : frame->robots) {
      EXPECT_LT((d.position_m - robotPosition(d.robot.id, capture)).norm(), 1e-12);
      // interpolated through the +-pi wrap, never the long way round
      EXPECT_NEAR(wrapAngle(d.theta_rad - robotTheta(d.robot.id, capture)), 0.0, 1e-12);
      EXPECT_EQ(d.confidence, 1.0);
    }
    ASSERT_EQ(frame->balls.size(), 1u);
    EXPECT_LT((frame->balls[0].position_m - ballPosition(capture)).norm(), 1e-12);
  }
  EXPECT_EQ(expected_number, 240 - 3);
}

TEST(VisionModelTest, StampHidesTheConfiguredPartOfTheLatency) {
  RealismConfig realism = realismPreset("realistic");
  realism.latency_s = 0.050;
  realism.processing_s = 0.020;
  VisionModel vision(realism, 3);
  for (std::int64_t f = 0; f < 20; ++f) {
    const auto frame = vision.observe(truthAt(f));
    if (!frame) continue;
    EXPECT_NEAR(frame->sent_time_s - frame->stamped_capture_time_s, 0.020, 1e-12);
    EXPECT_NEAR(frame->sent_time_s - frame->true_capture_time_s, 0.050, 1e-12);
  }
}

TEST(VisionModelTest, RobotAppearingMidHistoryShowsOnlyOnceItWasThere) {
  VisionModel vision(realismPreset("none"), 1);
  for (std::int64_t f = 0; f < 10; ++f) vision.observe(truthAt(f, 1));
  // robots 1 and 2 appear at frame 10; they show once the delayed view reaches them
  int frames_with_three = 0;
  for (std::int64_t f = 10; f < 14; ++f) {
    const auto frame = vision.observe(truthAt(f, 3));
    ASSERT_TRUE(frame);
    if (frame->robots.size() == 3u) ++frames_with_three;
    if (f == 10) {
      EXPECT_EQ(frame->robots.size(), 1u);
    }
  }
  EXPECT_EQ(frames_with_three, 2);  // frames 12 and 13 show t = 0.165 and 0.182 s
}

// Thousands of samples of a world that stands still, so every deviation is noise.
struct NoiseSamples {
  std::vector<double> robot_dx, robot_dy, robot_dtheta, ball_dx, ball_dy;
  int robot_seen = 0, robot_slots = 0, ball_seen = 0, ball_slots = 0;
};

NoiseSamples sampleNoise(const RealismConfig& realism, std::uint64_t seed, int frames) {
  VisionModel vision(realism, seed);
  const WorldState still = truthAt(0, 6);
  NoiseSamples out;
  for (int f = 0; f < frames; ++f) {
    WorldState s = still;
    s.frame = f;
    s.time_s = f / kFrameRateHz;
    const auto frame = vision.observe(s);
    if (!frame) continue;
    out.robot_slots += 6;
    out.ball_slots += 1;
    out.robot_seen += static_cast<int>(frame->robots.size());
    out.ball_seen += static_cast<int>(frame->balls.size());
    for (const RobotDetection& d : frame->robots) {
      const RobotState* truth = nullptr;
      for (const RobotState& r : still.robots) {
        if (r.robot == d.robot) truth = &r;
      }
      out.robot_dx.push_back(d.position_m.x() - truth->position_m.x());
      out.robot_dy.push_back(d.position_m.y() - truth->position_m.y());
      out.robot_dtheta.push_back(wrapAngle(d.theta_rad - truth->theta_rad));
    }
    for (const BallDetection& d : frame->balls) {
      out.ball_dx.push_back(d.position_m.x() - still.ball.position_m.x());
      out.ball_dy.push_back(d.position_m.y() - still.ball.position_m.y());
      EXPECT_EQ(d.position_m.z(), still.ball.position_m.z());
    }
  }
  return out;
}

void expectGaussian(const std::vector<double>& samples, double sigma, const char* what) {
  ASSERT_GT(samples.size(), 1000u) << what;
  double sum = 0.0, sum_sq = 0.0;
  for (double x : samples) {
    sum += x;
    sum_sq += x * x;
  }
  const double n = static_cast<double>(samples.size());
  const double mean = sum / n;
  const double std_dev = std::sqrt(sum_sq / n - mean * mean);
  // 5 standard errors: the sample std has a relative error of 1/sqrt(2n)
  EXPECT_NEAR(mean, 0.0, 5.0 * sigma / std::sqrt(n)) << what;
  EXPECT_NEAR(std_dev, sigma, 5.0 * sigma / std::sqrt(2.0 * n)) << what;
}

TEST(VisionModelTest, NoiseMatchesTheConfiguredSigmas) {
  const RealismConfig realism = realismPreset("realistic");
  const NoiseSamples s = sampleNoise(realism, 11, 3000);
  expectGaussian(s.robot_dx, realism.robot_position_sigma_m, "robot x");
  expectGaussian(s.robot_dy, realism.robot_position_sigma_m, "robot y");
  expectGaussian(s.robot_dtheta, realism.robot_angle_sigma_rad, "robot theta");
  expectGaussian(s.ball_dx, realism.ball_position_sigma_m, "ball x");
  expectGaussian(s.ball_dy, realism.ball_position_sigma_m, "ball y");
}

TEST(VisionModelTest, DropoutRatesMatchTheConfiguredProbabilities) {
  const RealismConfig realism = realismPreset("realistic");
  const NoiseSamples s = sampleNoise(realism, 12, 6000);
  const auto expect_rate = [](int seen, int slots, double p_missing, const char* what) {
    const double n = slots;
    const double missing = (slots - seen) / n;
    EXPECT_NEAR(missing, p_missing, 5.0 * std::sqrt(p_missing * (1.0 - p_missing) / n)) << what;
  };
  expect_rate(s.robot_seen, s.robot_slots, realism.robot_missing_probability, "robots");
  expect_rate(s.ball_seen, s.ball_slots, realism.ball_missing_probability, "ball");
  // "none" never drops anything
  const NoiseSamples none = sampleNoise(realismPreset("none"), 12, 200);
  EXPECT_EQ(none.robot_seen, none.robot_slots);
  EXPECT_EQ(none.ball_seen, none.ball_slots);
}

TEST(VisionModelTest, SeedDeterminesTheNoise) {
  const RealismConfig realism = realismPreset("realistic");
  const NoiseSamples a = sampleNoise(realism, 5, 100);
  const NoiseSamples b = sampleNoise(realism, 5, 100);
  const NoiseSamples c = sampleNoise(realism, 6, 100);
  EXPECT_EQ(a.robot_dx, b.robot_dx);
  EXPECT_EQ(a.ball_dy, b.ball_dy);
  EXPECT_NE(a.robot_dx, c.robot_dx);
}

}  // namespace
}  // namespace navbench::sim
