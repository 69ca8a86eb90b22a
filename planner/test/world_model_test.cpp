#include "navbench/planner/world_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "navbench/sim/vision.hpp"
#include "navbench/sim/world.hpp"

namespace navbench::planner {
namespace {

constexpr double kFrame_s = 1.0 / 60.0;
const RobotKey kBlue3{Team::kBlue, 3};
const RobotKey kBlue5{Team::kBlue, 5};
const RobotKey kYellow1{Team::kYellow, 1};

RobotObservation at(const RobotKey& key, double x, double y, double heading = 0.0,
                    double confidence = 1.0) {
  return {key, Vec2(x, y), heading, confidence};
}

TEST(WorldModel, EmptyBeforeTheFirstFrame) {
  const WorldModel world;
  EXPECT_EQ(world.robot(kBlue3), nullptr);
  EXPECT_TRUE(world.robots().empty());
  EXPECT_FALSE(world.ball().has_value());
  EXPECT_DOUBLE_EQ(world.latestCaptureTime(), 0.0);
}

TEST(WorldModel, VisionVelocityIsTheFiniteDifferenceOfTheLastTwoDetections) {
  WorldModel world;
  const UpdateReport first = world.update(0.0, {at(kBlue3, 0.0, 0.0, 3.1)}, {});
  EXPECT_EQ(first.robots_used, 1U);
  ASSERT_EQ(first.tracks_started.size(), 1U);
  EXPECT_EQ(first.tracks_started[0], kBlue3);
  ASSERT_NE(world.robot(kBlue3), nullptr);
  EXPECT_EQ(world.robot(kBlue3)->vision.velocity_mps, Vec2::Zero());

  world.update(0.1, {at(kBlue3, 0.1, 0.05, -3.1)}, {});
  const TrackedRobot* r = world.robot(kBlue3);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->vision.position_m.isApprox(Vec2(0.1, 0.05)));
  EXPECT_NEAR(r->vision.velocity_mps.x(), 1.0, 1e-12);
  EXPECT_NEAR(r->vision.velocity_mps.y(), 0.5, 1e-12);
  // 3.1 -> -3.1 is +0.0832 rad across pi, not -6.2 rad.
  EXPECT_NEAR(r->vision.yaw_rate_radps, (2.0 * M_PI - 6.2) / 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(r->last_seen_s, 0.1);
  EXPECT_DOUBLE_EQ(r->first_seen_s, 0.0);
  // The filtered state is at the detection's time, between prior (rest) and measurement.
  EXPECT_GT(r->filtered.velocity_mps.x(), 0.9);
  EXPECT_LT(r->filtered.velocity_mps.x(), 1.01);
  EXPECT_GT(r->covariance(2, 2), 0.0);
  EXPECT_GT(r->heading_covariance(0, 0), 0.0);
  const RobotState later = r->filteredAt(0.3);
  EXPECT_TRUE(later.position_m.isApprox(r->filtered.position_m + 0.2 * r->filtered.velocity_mps));
}

TEST(WorldModel, RejectsNanObservationsWithAReasonAndKeepsWorking) {
  WorldModel world;
  const UpdateReport report = world.update(
      0.0, {at(kBlue3, NAN, 0.0), at(kBlue5, 1.0, 1.0), at(kYellow1, 0.0, 0.0, INFINITY)},
      {{Vec2(NAN, 0.0), 1.0}});
  EXPECT_FALSE(report.frame_ignored);
  EXPECT_EQ(report.robots_used, 1U);
  EXPECT_FALSE(report.ball_used);
  ASSERT_EQ(report.rejected.size(), 3U);
  EXPECT_EQ(report.badInputCount(), 3U);
  EXPECT_EQ(report.rejected[0].reason, RejectReason::kNonFinite);
  EXPECT_EQ(report.rejected[0].index, 0U);
  EXPECT_EQ(report.rejected[0].robot, kBlue3);
  EXPECT_NE(report.rejected[0].message.find("robot blue 3"), std::string::npos)
      << report.rejected[0].message;
  EXPECT_NE(report.rejected[0].message.find("nan"), std::string::npos)
      << report.rejected[0].message;
  EXPECT_EQ(report.rejected[1].robot, kYellow1);
  EXPECT_TRUE(report.rejected[2].is_ball);
  EXPECT_EQ(report.rejected[2].message.find('\n'), std::string::npos);
  EXPECT_EQ(world.robot(kBlue3), nullptr);
  EXPECT_NE(world.robot(kBlue5), nullptr);

  // The next good frame is used as if nothing happened.
  const UpdateReport next =
      world.update(kFrame_s, {at(kBlue3, 0.0, 0.0), at(kBlue5, 1.0, 1.0)}, {{Vec2(0.2, 0.0), 1.0}});
  EXPECT_TRUE(next.rejected.empty());
  EXPECT_EQ(next.robots_used, 2U);
  EXPECT_TRUE(next.ball_used);
  EXPECT_NE(world.robot(kBlue3), nullptr);
  EXPECT_EQ(world.robots().size(), 2U);
}

TEST(WorldModel, IgnoresFramesWithABadOrOlderCaptureTime) {
  WorldModel world;
  world.update(1.0, {at(kBlue3, 0.0, 0.0)}, {});
  const UpdateReport nan_time = world.update(NAN, {at(kBlue3, 1.0, 0.0)}, {{Vec2::Zero(), 1.0}});
  EXPECT_TRUE(nan_time.frame_ignored);
  ASSERT_EQ(nan_time.rejected.size(), 2U);
  EXPECT_EQ(nan_time.rejected[0].reason, RejectReason::kNonFiniteTime);
  const UpdateReport old = world.update(0.5, {at(kBlue3, 1.0, 0.0)}, {});
  EXPECT_TRUE(old.frame_ignored);
  ASSERT_EQ(old.rejected.size(), 1U);
  EXPECT_EQ(old.rejected[0].reason, RejectReason::kOutOfOrderFrame);
  EXPECT_NE(old.rejected[0].message.find("older"), std::string::npos);
  EXPECT_DOUBLE_EQ(world.latestCaptureTime(), 1.0);
  EXPECT_TRUE(world.robot(kBlue3)->vision.position_m.isZero());
}

TEST(WorldModel, LowConfidenceBadIdsAndDuplicates) {
  WorldModel world;
  const UpdateReport report =
      world.update(0.0,
                   {at(kBlue3, 0.0, 0.0, 0.0, 0.05), at({Team::kBlue, 16}, 0.0, 0.0),
                    at({Team::kBlue, -1}, 0.0, 0.0), at(kBlue5, 1.0, 0.0, 0.0, 0.5),
                    at(kBlue5, 2.0, 0.0, 0.0, 0.9)},
                   {});
  ASSERT_EQ(report.rejected.size(), 4U);
  EXPECT_EQ(report.rejected[0].reason, RejectReason::kLowConfidence);
  EXPECT_EQ(report.rejected[1].reason, RejectReason::kBadRobotId);
  EXPECT_EQ(report.rejected[2].reason, RejectReason::kBadRobotId);
  EXPECT_EQ(report.rejected[3].reason, RejectReason::kDuplicate);
  EXPECT_EQ(report.rejected[3].index, 3U);  // the less confident one
  EXPECT_EQ(report.badInputCount(), 2U);
  EXPECT_EQ(world.robot(kBlue3), nullptr);
  ASSERT_NE(world.robot(kBlue5), nullptr);
  EXPECT_TRUE(world.robot(kBlue5)->vision.position_m.isApprox(Vec2(2.0, 0.0)));
}

TEST(WorldModel, RobotsAreSortedByKey) {
  WorldModel world;
  world.update(0.0, {at(kYellow1, 0, 0), at(kBlue5, 1, 0), at(kBlue3, 2, 0)}, {});
  const auto robots = world.robots();
  ASSERT_EQ(robots.size(), 3U);
  EXPECT_EQ(robots[0].robot, kBlue3);
  EXPECT_EQ(robots[1].robot, kBlue5);
  EXPECT_EQ(robots[2].robot, kYellow1);
}

TEST(WorldModel, LosesATrackAfterMaxCoastAndRestartsIt) {
  WorldModel world;
  int frame = 0;
  for (; frame < 30; ++frame) {
    const double t = frame * kFrame_s;
    world.update(t, {at(kBlue3, t, 0.0), at(kBlue5, 0.0, 1.0)}, {});
  }
  // Blue 3 vanishes; blue 5 keeps the frames coming.
  const double last_seen = (frame - 1) * kFrame_s;
  bool lost_reported = false;
  for (; frame < 70; ++frame) {
    const double t = frame * kFrame_s;
    const UpdateReport report = world.update(t, {at(kBlue5, 0.0, 1.0)}, {});
    const bool coasting = t - last_seen <= world.params().filter.max_coast_s;
    EXPECT_EQ(world.robot(kBlue3) != nullptr, coasting) << "t " << t;
    for (const auto& key : report.tracks_lost) lost_reported |= key == kBlue3;
  }
  EXPECT_TRUE(lost_reported);
  EXPECT_EQ(world.robots().size(), 1U);
  const UpdateReport back = world.update(frame * kFrame_s, {at(kBlue3, 3.0, 0.0)}, {});
  ASSERT_EQ(back.tracks_started.size(), 1U);
  EXPECT_EQ(back.tracks_started[0], kBlue3);
  EXPECT_EQ(world.robot(kBlue3)->vision.velocity_mps, Vec2::Zero());
  EXPECT_EQ(world.robot(kBlue3)->filtered.velocity_mps, Vec2::Zero());
}

TEST(WorldModel, TracksTheBallNearestItsPrediction) {
  WorldModel world;
  for (int frame = 0; frame < 30; ++frame) {
    const double t = frame * kFrame_s;
    world.update(t, {}, {{Vec2(1.0 * t, 0.0), 0.8}});
  }
  auto ball = world.ball();
  ASSERT_TRUE(ball.has_value());
  EXPECT_NEAR(ball->velocity_mps.x(), 1.0, 0.05);
  // A more confident reflection far away does not steal the track.
  const double t = 30 * kFrame_s;
  world.update(t, {}, {{Vec2(-2.0, 2.0), 1.0}, {Vec2(t, 0.0), 0.5}});
  ball = world.ball();
  ASSERT_TRUE(ball.has_value());
  EXPECT_NEAR(ball->position_m.x(), t, 0.005);
  EXPECT_DOUBLE_EQ(ball->last_seen_s, t);
  EXPECT_NEAR(ball->positionAt(t + 0.1).x(), t + 0.1, 0.01);
  // No ball for more than max_coast_s: gone.
  world.update(t + 0.6, {}, {});
  EXPECT_FALSE(world.ball().has_value());
}

TEST(WorldModel, ResetForgetsEverything) {
  WorldModel world;
  world.update(5.0, {at(kBlue3, 0, 0)}, {{Vec2::Zero(), 1.0}});
  world.reset();
  EXPECT_TRUE(world.robots().empty());
  EXPECT_FALSE(world.ball().has_value());
  // An earlier time is fine after a reset (a new run).
  EXPECT_FALSE(world.update(0.0, {at(kBlue3, 0, 0)}, {}).frame_ignored);
}

TEST(WorldModel, RejectsInvalidParameters) {
  WorldModelParams params;
  params.min_confidence = 2.0;
  EXPECT_THROW(WorldModel{params}, std::invalid_argument);
  params = {};
  params.filter.heading_sigma_rad = -1.0;
  EXPECT_THROW(WorldModel{params}, std::invalid_argument);
  params = {};
  params.ball_filter.max_coast_s = 0.0;
  EXPECT_THROW(WorldModel{params}, std::invalid_argument);
}

// The whole chain on real physics: the simulator's robot driven through velocity steps, seen
// by its "realistic" vision model (noise, dropouts, latency). The filtered velocity is
// compared with the true one at the instant each frame shows.
TEST(WorldModelWithSimulator, FilterBeatsRawVisionOnASimulatedRobot) {
  sim::World world(sim::WorldConfig{});
  sim::VisionModel vision(sim::realismPreset("realistic"), 11);
  const RobotKey robot{Team::kBlue, 0};
  ASSERT_EQ(world.placeRobot(robot, Vec2(-2.0, 0.0), 0.0), sim::PlaceStatus::kPlaced);
  WorldModel model;
  std::vector<sim::WorldState> history;
  const Vec2 steps[] = {Vec2(1.5, 0.0), Vec2(0.0, 1.0), Vec2(-1.0, -1.0), Vec2(0.5, 0.5)};
  double filter_sq = 0.0;
  double vision_sq = 0.0;
  int samples = 0;
  for (int frame = 0; frame < 4 * 90; ++frame) {
    sim::RobotCommand command;
    command.robot = robot;
    command.velocity_mps = steps[frame / 90];
    command.omega_radps = 1.0;
    world.submitCommand(command);
    world.stepFrame();
    history.push_back(world.state());
    const auto seen = vision.observe(history.back());
    if (!seen) continue;
    std::vector<RobotObservation> robots;
    for (const auto& d : seen->robots) {
      robots.push_back({d.robot, d.position_m, d.theta_rad, d.confidence});
    }
    model.update(seen->stamped_capture_time_s, robots, {});
    const TrackedRobot* tracked = model.robot(robot);
    if (tracked == nullptr || frame < 60 || tracked->last_seen_s != seen->stamped_capture_time_s) {
      continue;
    }
    // True velocity at the shown instant, interpolated between the recorded frames.
    const double t = seen->true_capture_time_s;
    std::size_t k = 1;
    while (k + 1 < history.size() && history[k].time_s < t) ++k;
    const sim::WorldState& a = history[k - 1];
    const sim::WorldState& b = history[k];
    const double u = std::clamp((t - a.time_s) / (b.time_s - a.time_s), 0.0, 1.0);
    const Vec2 truth = (1.0 - u) * a.robots[0].velocity_mps + u * b.robots[0].velocity_mps;
    filter_sq += (tracked->filtered.velocity_mps - truth).squaredNorm();
    vision_sq += (tracked->vision.velocity_mps - truth).squaredNorm();
    ++samples;
  }
  ASSERT_GT(samples, 250);
  const double filter_rms = std::sqrt(filter_sq / samples);
  const double vision_rms = std::sqrt(vision_sq / samples);
  std::printf("simulated robot, velocity RMS error: filter %.4f m/s, finite difference %.4f m/s\n",
              filter_rms, vision_rms);
  EXPECT_LT(filter_rms, vision_rms / 2.0);
}

}  // namespace
}  // namespace navbench::planner
