// The on-board controller (robot_drive.cpp): speed, acceleration, braking and angular
// limits frame by frame, robot-frame commands, and the omni-wheel model.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "world_fixtures.hpp"

namespace navbench::sim {
namespace {

using namespace test_helpers;  // NOLINT(google-build-using-namespace): shared helpers

// ---- drive limits -------------------------------------------------------------------------

TEST(DriveTest, AccelerationBrakingAndSpeedLimits) {
  WorldConfig config = noDelayConfig();
  config.limits.accel_mps2 = 3.0;
  config.limits.brake_mps2 = 6.0;
  config.limits.vmax_mps = 2.5;
  World world(config);
  const double dt = world.frameDurationSeconds();
  world.placeRobot(kBlue0, Vec2(-3.5, 1.0), 0.0);  // clear of the ball at the centre
  // beyond vmax: clamped by the controller, not refused
  ASSERT_EQ(world.submitCommand(velocityCommand(kBlue0, Vec2(5.0, 0.0))), CommandStatus::kAccepted);
  double speed = 0.0;
  double peak = 0.0;
  for (int i = 0; i < 90; ++i) {
    world.stepFrame();
    const double next = robotIn(world.state(), kBlue0).velocity_mps.norm();
    EXPECT_LE(next - speed, config.limits.accel_mps2 * dt + kTol) << "frame " << i;
    if (speed < 2.0) {
      EXPECT_NEAR(next - speed, config.limits.accel_mps2 * dt, 1e-6);
    }
    peak = std::max(peak, next);
    speed = next;
  }
  EXPECT_LE(peak, config.limits.vmax_mps + kTol);
  EXPECT_NEAR(speed, config.limits.vmax_mps, 1e-9);

  world.submitCommand(velocityCommand(kBlue0, Vec2::Zero()));
  int frames_to_stop = 0;
  while (speed > 1e-9 && frames_to_stop < 100) {
    world.stepFrame();
    ++frames_to_stop;
    const double next = robotIn(world.state(), kBlue0).velocity_mps.norm();
    EXPECT_LE(speed - next, config.limits.brake_mps2 * dt + kTol);
    EXPECT_LE(next, speed + kTol);
    speed = next;
  }
  // 2.5 m/s at 6 m/s^2 takes 25 frames (one more if rounding leaves a sliver)
  EXPECT_NEAR(frames_to_stop, 25, 1);
}

TEST(DriveTest, ReversingCountsAsBraking) {
  WorldConfig config = noDelayConfig();
  config.limits.accel_mps2 = 2.0;
  config.limits.brake_mps2 = 5.0;
  World world(config);
  const double dt = world.frameDurationSeconds();
  world.placeRobot(kBlue0, Vec2(0.0, 1.0), 0.0, Vec2(2.0, 0.0));
  world.submitCommand(velocityCommand(kBlue0, Vec2(-2.0, 0.0)));
  Vec2 v = Vec2(2.0, 0.0);
  for (int i = 0; i < 100; ++i) {
    world.stepFrame();
    const Vec2 next = robotIn(world.state(), kBlue0).velocity_mps;
    EXPECT_LE((next - v).norm(), config.limits.brake_mps2 * dt + kTol);
    // slowing down uses the braking limit, speeding up in reverse the acceleration limit
    if (v.x() > 0.2) {
      EXPECT_NEAR(v.x() - next.x(), config.limits.brake_mps2 * dt, 1e-9);
    }
    if (v.x() < -0.2 && v.x() > -1.8) {
      EXPECT_NEAR(v.x() - next.x(), config.limits.accel_mps2 * dt, 1e-9);
    }
    v = next;
  }
  EXPECT_NEAR(v.x(), -2.0, 1e-9);
}

TEST(DriveTest, AngularLimits) {
  WorldConfig config = noDelayConfig();
  config.limits.omega_max_radps = 10.0;
  config.limits.alpha_max_radps2 = 50.0;
  World world(config);
  const double dt = world.frameDurationSeconds();
  world.placeRobot(kBlue0, Vec2(1.0, 1.0), 3.0);
  world.submitCommand(velocityCommand(kBlue0, Vec2::Zero(), 40.0));
  double omega = 0.0;
  double theta = 3.0;
  double peak = 0.0;
  for (int i = 0; i < 60; ++i) {
    world.stepFrame();
    const RobotState r = robotIn(world.state(), kBlue0);
    EXPECT_LE(std::abs(r.omega_radps - omega), config.limits.alpha_max_radps2 * dt + kTol);
    // the heading advances by about the mean rate of the frame (wrapped through +-pi)
    EXPECT_NEAR(wrapAngle(r.theta_rad - theta), (r.omega_radps + omega) / 2.0 * dt, 0.003);
    peak = std::max(peak, std::abs(r.omega_radps));
    omega = r.omega_radps;
    theta = r.theta_rad;
    EXPECT_LE(r.tilt_rad, kTol);
  }
  EXPECT_LE(peak, config.limits.omega_max_radps + kTol);
  EXPECT_NEAR(omega, config.limits.omega_max_radps, kTol);
  world.submitCommand(velocityCommand(kBlue0, Vec2::Zero(), -40.0));
  for (int i = 0; i < 60; ++i) {
    world.stepFrame();
    const double next = robotIn(world.state(), kBlue0).omega_radps;
    EXPECT_LE(std::abs(next - omega), config.limits.alpha_max_radps2 * dt + kTol);
    EXPECT_GE(next, -config.limits.omega_max_radps - kTol);
    omega = next;
  }
  EXPECT_NEAR(omega, -config.limits.omega_max_radps, kTol);
}

TEST(DriveTest, RobotFrameCommandFollowsTheHeading) {
  World world(noDelayConfig());
  world.placeRobot(kBlue0, Vec2(1.0, 1.0), M_PI / 2.0);
  world.submitCommand(velocityCommand(kBlue0, Vec2(1.0, 0.0), 0.0, CommandFrame::kRobot));
  for (int i = 0; i < 60; ++i) world.stepFrame();
  const RobotState r = robotIn(world.state(), kBlue0);
  EXPECT_NEAR(r.velocity_mps.x(), 0.0, 1e-9);
  EXPECT_NEAR(r.velocity_mps.y(), 1.0, 1e-9);
}

// ---- omni wheels --------------------------------------------------------------------------

WorldConfig omniConfig() {
  WorldConfig config = noDelayConfig();
  config.drive = DriveModel::kOmniWheels;
  return config;
}

TEST(OmniWheelTest, ReachesCommandedSpeedWithinLimits) {
  for (const Vec2& command : {Vec2(2.0, 0.0), Vec2(0.0, 1.5), Vec2(5.0, 5.0)}) {
    WorldConfig config = omniConfig();
    World world(config);
    const double dt = world.frameDurationSeconds();
    // heading chosen so the robot runs along the field's length
    const double heading = 0.2 - std::atan2(command.y(), command.x());
    world.placeRobot(kBlue0, Vec2(-4.0, 0.0), heading);
    world.submitCommand(velocityCommand(kBlue0, command, 0.0, CommandFrame::kRobot));
    double speed = 0.0;
    for (int i = 0; i < 150; ++i) {
      world.stepFrame();
      const RobotState r = robotIn(world.state(), kBlue0);
      const double next = r.velocity_mps.norm();
      EXPECT_LE(next - speed, config.limits.accel_mps2 * dt + kTol);
      EXPECT_LE(next, config.limits.vmax_mps + kTol);
      speed = next;
    }
    const double wanted = std::min(command.norm(), config.limits.vmax_mps);
    const RobotState r = robotIn(world.state(), kBlue0);
    EXPECT_NEAR(speed, wanted, 0.01 * wanted) << command.transpose();
    EXPECT_NEAR(r.theta_rad, heading, 0.01);
    EXPECT_LE(r.tilt_rad, kTol);
  }
}

TEST(OmniWheelTest, WeakMotorsAccelerateBelowTheControllerLimit) {
  WorldConfig config = omniConfig();
  config.omni.motor_stall_torque_nm = 0.02;
  World world(config);
  world.placeRobot(kBlue0, Vec2(-3.0, 1.0), 0.0);
  world.submitCommand(velocityCommand(kBlue0, Vec2(1.0, 0.0)));
  for (int i = 0; i < 30; ++i) world.stepFrame();
  // 4 wheels of 0.74 N at 60/135/225/300 deg push forward with at most ~2.3 N: ~1 m/s^2
  const double speed = robotIn(world.state(), kBlue0).velocity_mps.norm();
  EXPECT_LT(speed, 0.55);
  EXPECT_GT(speed, 0.3);
  for (int i = 0; i < 120; ++i) world.stepFrame();
  EXPECT_NEAR(robotIn(world.state(), kBlue0).velocity_mps.x(), 1.0, 0.01);
}

TEST(OmniWheelTest, MotorCurveCapsTheTopSpeed) {
  WorldConfig config = omniConfig();
  config.omni.motor_no_load_speed_radps = 50.0;  // 1.35 m/s at the rim
  World world(config);
  world.placeRobot(kBlue0, Vec2(-4.0, 1.0), 0.0);
  world.submitCommand(velocityCommand(kBlue0, Vec2(3.0, 0.0)));
  for (int i = 0; i < 180; ++i) world.stepFrame();
  const double speed = robotIn(world.state(), kBlue0).velocity_mps.norm();
  EXPECT_LT(speed, 2.0);
  EXPECT_GT(speed, 1.0);
}

}  // namespace
}  // namespace navbench::sim
