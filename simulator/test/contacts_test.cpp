// Contacts and the substep splitter (contacts.cpp): a 6.5 m/s ball against walls, goal back
// walls and a robot over eight impact phases; head-on robots, a crowd, a robot driving into
// the wall.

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

struct TunnelCase {
  const char* name;
  Vec2 start_m;
  Vec2 velocity_mps;
};

class BallTunnelTest : public ::testing::TestWithParam<TunnelCase> {};

// Walls: the ball's centre must never pass the inner face by more than a few mm, and the
// ball must come back. Several start offsets sweep the substep phase of the impact.
TEST_P(BallTunnelTest, FastBallBouncesOffTheWall) {
  const TunnelCase& tc = GetParam();
  WorldConfig config;
  const FieldGeometry& f = config.field;
  const double wall_x = f.halfLength() + f.boundary_width_m;
  const double wall_y = f.halfWidth() + f.boundary_width_m;
  const double goal_back_x = f.halfLength() + f.goal_depth_m;
  const double r = f.ball_radius_m;
  for (int phase = 0; phase < 8; ++phase) {
    World world(config);
    const double shift = phase * 0.0034;  // an eighth of a substep's travel at 6.5 m/s
    world.placeBall(tc.start_m + shift * tc.velocity_mps.normalized(), tc.velocity_mps);
    bool came_back = false;
    for (int i = 0; i < 60; ++i) {
      world.stepFrame();
      const Eigen::Vector3d p = world.state().ball.position_m;
      const Eigen::Vector3d v = world.state().ball.velocity_mps;
      ASSERT_LE(std::abs(p.x()), wall_x - r + 0.005) << tc.name << " phase " << phase;
      ASSERT_LE(std::abs(p.y()), wall_y - r + 0.005) << tc.name << " phase " << phase;
      if (std::abs(p.y()) < f.goal_width_m / 2.0 - r) {
        ASSERT_LE(std::abs(p.x()), goal_back_x - r + 0.005) << tc.name << " phase " << phase;
      }
      if (v.head<2>().dot(tc.velocity_mps) < 0.0) came_back = true;
    }
    EXPECT_TRUE(came_back) << tc.name << " phase " << phase;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Walls, BallTunnelTest,
    ::testing::Values(TunnelCase{"boundary_x", Vec2(3.5, 1.5), Vec2(6.5, 0.0)},
                      TunnelCase{"boundary_minus_y", Vec2(1.0, -2.0), Vec2(0.0, -6.5)},
                      TunnelCase{"boundary_diagonal", Vec2(3.0, 2.0), Vec2(4.6, 4.6)},
                      TunnelCase{"goal_back", Vec2(3.5, 0.1), Vec2(6.5, 0.0)},
                      TunnelCase{"goal_back_minus_x", Vec2(-3.5, -0.2), Vec2(-6.5, 0.0)}),
    [](const ::testing::TestParamInfo<TunnelCase>& info) { return std::string(info.param.name); });

TEST(TunnelTest, FastBallBouncesOffARobot) {
  WorldConfig config;
  const double contact = config.field.robot_radius_m + config.field.ball_radius_m;
  for (int phase = 0; phase < 8; ++phase) {
    for (const double offset_y : {0.0, 0.05}) {
      World world(config);
      world.placeRobot(kBlue0, Vec2(1.0, 0.0), 0.0);
      world.placeBall(Vec2(0.0 + phase * 0.0034, offset_y), Vec2(6.5, 0.0));
      bool bounced = false;
      for (int i = 0; i < 30; ++i) {
        world.stepFrame();
        const WorldState s = world.state();
        const Vec2 ball = s.ball.position_m.head<2>();
        const Vec2 robot = robotIn(s, kBlue0).position_m;
        ASSERT_GE((ball - robot).norm(), contact - 0.005) << "phase " << phase;
        ASSERT_LT(ball.x(), robot.x()) << "phase " << phase;  // still on its own side
        if (s.ball.velocity_mps.x() < 0.0) bounced = true;
      }
      EXPECT_TRUE(bounced) << "phase " << phase << " offset " << offset_y;
    }
  }
}

// ---- robot contacts -----------------------------------------------------------------------

TEST(CollisionTest, HeadOnRobotsDoNotOverlapAndSeparate) {
  WorldConfig config = noDelayConfig();
  const double two_r = 2.0 * config.field.robot_radius_m;
  World world(config);
  world.placeRobot(kBlue0, Vec2(-1.0, 0.0), 0.0);
  world.placeRobot(kBlue1, Vec2(1.0, 0.01), 0.0);
  world.submitCommand(velocityCommand(kBlue0, Vec2(2.5, 0.0)));
  world.submitCommand(velocityCommand(kBlue1, Vec2(-2.5, 0.0)));
  double closest = 1e9;
  for (int i = 0; i < 120; ++i) {
    world.stepFrame();
    const WorldState s = world.state();
    const double d = (robotIn(s, kBlue0).position_m - robotIn(s, kBlue1).position_m).norm();
    closest = std::min(closest, d);
    ASSERT_GE(d, two_r - 0.003) << "frame " << i;
    EXPECT_LE(robotIn(s, kBlue0).tilt_rad, kTol);
    EXPECT_LE(robotIn(s, kBlue1).tilt_rad, kTol);
  }
  EXPECT_LT(closest, two_r + 0.002);  // they did meet
  world.submitCommand(velocityCommand(kBlue0, Vec2(-1.0, 0.0)));
  world.submitCommand(velocityCommand(kBlue1, Vec2(1.0, 0.0)));
  for (int i = 0; i < 60; ++i) world.stepFrame();
  const WorldState s = world.state();
  EXPECT_GT((robotIn(s, kBlue0).position_m - robotIn(s, kBlue1).position_m).norm(), two_r + 0.5);
}

TEST(CollisionTest, RobotsStayUprightAndApartInACrowd) {
  WorldConfig config = noDelayConfig();
  const FieldGeometry& f = config.field;
  World world(config);
  std::vector<RobotKey> keys;
  for (int i = 0; i < 12; ++i) {
    const RobotKey key{i < 6 ? Team::kBlue : Team::kYellow, i % 6};
    const double a = 2.0 * M_PI * i / 12.0;
    world.placeRobot(key, 0.8 * Vec2(std::cos(a), std::sin(a)), a);
    keys.push_back(key);
  }
  world.placeBall(Vec2(0.02, 0.0));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  for (int i = 0; i < 240; ++i) {
    if (i % 10 == 0) {
      for (const RobotKey& key : keys) {
        const Vec2 p = robotIn(world.state(), key).position_m;
        const Vec2 inward = -3.0 * p.normalized() + Vec2(jitter(rng), jitter(rng));
        world.submitCommand(velocityCommand(key, inward, 8.0 * jitter(rng)));
      }
    }
    world.stepFrame();
    const WorldState s = world.state();
    for (std::size_t a = 0; a < s.robots.size(); ++a) {
      ASSERT_LE(s.robots[a].tilt_rad, kTol);
      const double to_ball = (s.robots[a].position_m - s.ball.position_m.head<2>()).norm();
      ASSERT_GE(to_ball, f.robot_radius_m + f.ball_radius_m - 0.005) << "frame " << i;
      for (std::size_t b = a + 1; b < s.robots.size(); ++b) {
        const double d = (s.robots[a].position_m - s.robots[b].position_m).norm();
        ASSERT_GE(d, 2.0 * f.robot_radius_m - 0.005) << "frame " << i;
      }
    }
  }
}

TEST(CollisionTest, RobotDrivingIntoTheWallStaysInside) {
  WorldConfig config = noDelayConfig();
  const double limit =
      config.field.halfWidth() + config.field.boundary_width_m - config.field.robot_radius_m;
  World world(config);
  world.placeRobot(kBlue0, Vec2(1.0, 2.5), 0.0);
  world.submitCommand(velocityCommand(kBlue0, Vec2(0.5, 3.0)));
  for (int i = 0; i < 120; ++i) {
    world.stepFrame();
    ASSERT_LE(robotIn(world.state(), kBlue0).position_m.y(), limit + 0.003) << "frame " << i;
  }
}

}  // namespace
}  // namespace navbench::sim
