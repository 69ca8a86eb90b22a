// The ball on the carpet (ball_model.cpp): sliding then rolling, kick, dribble.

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

// ---- ball ---------------------------------------------------------------------------------

TEST(BallTest, SlidesThenRollsAtTheCarpetDecelerations) {
  WorldConfig config;
  World world(config);
  const double dt = world.frameDurationSeconds();
  const double v0 = 2.0;
  world.placeBall(Vec2(-4.0, 0.0), Vec2(v0, 0.0));  // placed without spin: it slides first
  std::vector<double> speeds{v0};
  for (int i = 0; i < 6 * 60; ++i) {
    world.stepFrame();
    const WorldState s = world.state();
    speeds.push_back(s.ball.velocity_mps.norm());
    EXPECT_NEAR(s.ball.position_m.y(), 0.0, kTol);
    EXPECT_NEAR(s.ball.position_m.z(), config.field.ball_radius_m, kTol);
  }
  // sliding phase: the first 0.1 s
  EXPECT_NEAR((speeds[0] - speeds[6]) / (6 * dt), config.ball_sliding_decel_mps2, 1e-6);
  // a solid sphere starts to roll at 5/7 of its kick speed
  std::size_t transition = 0;
  for (std::size_t i = 1; i < speeds.size(); ++i) {
    if ((speeds[i - 1] - speeds[i]) / dt < 1.0) {
      transition = i;
      break;
    }
  }
  ASSERT_GT(transition, 0u);
  EXPECT_NEAR(speeds[transition], v0 * 5.0 / 7.0, 0.01);
  // rolling phase: from 1 s to 3 s
  EXPECT_NEAR((speeds[60] - speeds[180]) / 2.0, config.ball_rolling_decel_mps2, 1e-6);
  // it stops and stays stopped
  EXPECT_EQ(speeds.back(), 0.0);
}

TEST(BallTest, KickLaunchesTheBallAlongTheHeadingClamped) {
  WorldConfig config = noDelayConfig();
  const double reach = config.field.robot_radius_m + config.field.ball_radius_m + 0.002;
  const double heading = 0.3;
  World world(config);
  world.placeRobot(kBlue0, Vec2::Zero(), heading);
  world.placeBall(reach * Vec2(std::cos(heading + 0.2), std::sin(heading + 0.2)));
  RobotCommand kick = velocityCommand(kBlue0, Vec2::Zero());
  kick.kick_speed_mps = 10.0;
  world.submitCommand(kick);
  world.stepFrame();
  const Vec2 v = world.state().ball.velocity_mps.head<2>();
  // kicked in the first substep, then slides for the whole frame
  const double slide = config.ball_sliding_decel_mps2 * world.frameDurationSeconds();
  EXPECT_NEAR(v.norm(), config.max_kick_speed_mps - slide, 1e-9);
  EXPECT_NEAR(std::atan2(v.y(), v.x()), heading, 1e-12);

  // a ball behind the robot is not kicked
  World behind(config);
  behind.placeRobot(kBlue0, Vec2::Zero(), heading);
  behind.placeBall(-reach * Vec2(std::cos(heading), std::sin(heading)));
  behind.submitCommand(kick);
  for (int i = 0; i < 10; ++i) behind.stepFrame();
  EXPECT_EQ(behind.state().ball.velocity_mps.norm(), 0.0);
}

TEST(BallTest, DribblerPullsATouchingBallAlong) {
  WorldConfig config = noDelayConfig();
  const double reach = config.field.robot_radius_m + config.field.ball_radius_m;
  for (const bool dribble : {true, false}) {
    World world(config);
    world.placeRobot(kBlue0, Vec2(1.0, 1.0), 0.0);
    world.placeBall(Vec2(1.0 + reach + 0.001, 1.0));
    RobotCommand c = velocityCommand(kBlue0, Vec2(-0.5, 0.0));
    c.dribble = dribble;
    world.submitCommand(c);
    for (int i = 0; i < 60; ++i) world.stepFrame();
    const WorldState s = world.state();
    const double gap = (s.ball.position_m.head<2>() - robotIn(s, kBlue0).position_m).norm() - reach;
    if (dribble) {
      EXPECT_LT(gap, config.kick_touch_margin_m);
    } else {
      EXPECT_GT(gap, 0.3);  // backed away 0.4 m and left the ball behind
    }
  }
}

}  // namespace
}  // namespace navbench::sim
