// World: input statuses, divisions, state, reset, the actuation delay line, determinism.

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

TEST(WorldTest, CommandStatusesForBadInput) {
  World world(WorldConfig{});
  ASSERT_EQ(world.placeRobot(kBlue0, Vec2(0.5, 0.5), 0.0), PlaceStatus::kPlaced);
  RobotCommand good = velocityCommand(kBlue0, Vec2(1.0, 0.0));
  EXPECT_EQ(world.submitCommand(good), CommandStatus::kAccepted);

  RobotCommand nan_velocity = good;
  nan_velocity.velocity_mps.y() = std::nan("");
  EXPECT_EQ(world.submitCommand(nan_velocity), CommandStatus::kNotFinite);
  RobotCommand inf_omega = good;
  inf_omega.omega_radps = INFINITY;
  EXPECT_EQ(world.submitCommand(inf_omega), CommandStatus::kNotFinite);
  RobotCommand nan_kick = good;
  nan_kick.kick_speed_mps = std::nan("");
  EXPECT_EQ(world.submitCommand(nan_kick), CommandStatus::kNotFinite);

  RobotCommand unknown = good;
  unknown.robot.id = world.config().field.max_robots_per_team;
  EXPECT_EQ(world.submitCommand(unknown), CommandStatus::kUnknownRobot);
  unknown.robot.id = -1;
  EXPECT_EQ(world.submitCommand(unknown), CommandStatus::kUnknownRobot);

  RobotCommand absent = good;
  absent.robot = RobotKey{Team::kYellow, 0};
  EXPECT_EQ(world.submitCommand(absent), CommandStatus::kRobotNotOnField);
  EXPECT_STREQ(commandStatusName(CommandStatus::kRobotNotOnField), "robot_not_on_field");
}

TEST(WorldTest, PlaceStatusesForBadInput) {
  World world(WorldConfig{});
  const FieldGeometry& f = world.config().field;
  const double wall_x = f.halfLength() + f.boundary_width_m;
  EXPECT_EQ(world.placeRobot(RobotKey{Team::kBlue, 11}, Vec2::Zero(), 0.0),
            PlaceStatus::kUnknownRobot);
  EXPECT_EQ(world.placeRobot(kBlue0, Vec2(std::nan(""), 0.0), 0.0), PlaceStatus::kNotFinite);
  EXPECT_EQ(world.placeRobot(kBlue0, Vec2::Zero(), INFINITY), PlaceStatus::kNotFinite);
  EXPECT_EQ(world.placeRobot(kBlue0, Vec2::Zero(), 0.0, Vec2(0.0, NAN)), PlaceStatus::kNotFinite);
  EXPECT_EQ(world.placeRobot(kBlue0, Vec2(wall_x + 0.01, 0.0), 0.0), PlaceStatus::kOutsideBoundary);
  // the run-off area is inside the walls
  EXPECT_EQ(world.placeRobot(kBlue0, Vec2(0.0, f.halfWidth() + 0.1), 0.0), PlaceStatus::kPlaced);
  EXPECT_EQ(world.placeBall(Vec2(0.0, -wall_x)), PlaceStatus::kOutsideBoundary);
  EXPECT_EQ(world.placeBall(Vec2(0.0, 0.0), Vec2(INFINITY, 0.0)), PlaceStatus::kNotFinite);
  EXPECT_EQ(world.placeBall(Vec2(1.0, 1.0)), PlaceStatus::kPlaced);
  EXPECT_STREQ(placeStatusName(PlaceStatus::kOutsideBoundary), "outside_boundary");
}

TEST(WorldTest, DivisionAHoldsElevenRobotsPerTeam) {
  WorldConfig config;
  config.field = FieldGeometry::divisionA();
  World world(config);
  for (int id = 0; id < 11; ++id) {
    for (Team team : {Team::kBlue, Team::kYellow}) {
      const double x = (team == Team::kBlue ? -1.0 : 1.0) * (1.0 + 0.3 * id);
      EXPECT_EQ(world.placeRobot(RobotKey{team, id}, Vec2(x, 0.0), 0.0), PlaceStatus::kPlaced);
    }
  }
  EXPECT_EQ(world.placeRobot(RobotKey{Team::kYellow, 11}, Vec2::Zero(), 0.0),
            PlaceStatus::kUnknownRobot);
  // Division A is 12 x 9 m: this spot is outside Division B's walls but inside A's
  EXPECT_EQ(world.placeBall(Vec2(5.8, 4.6)), PlaceStatus::kPlaced);
  world.stepFrame();
  EXPECT_EQ(world.state().robots.size(), 22u);
}

TEST(WorldTest, StateIsSortedAndTimed) {
  World world(WorldConfig{});
  world.placeRobot(RobotKey{Team::kYellow, 3}, Vec2(1.0, 1.0), 0.0);
  world.placeRobot(RobotKey{Team::kBlue, 5}, Vec2(-1.0, 1.0), 0.0);
  world.placeRobot(RobotKey{Team::kYellow, 0}, Vec2(1.0, -1.0), 0.0);
  world.placeRobot(RobotKey{Team::kBlue, 1}, Vec2(-1.0, -1.0), 0.0);
  for (int i = 0; i < 7; ++i) world.stepFrame();
  const WorldState s = world.state();
  ASSERT_EQ(s.robots.size(), 4u);
  EXPECT_EQ(s.robots[0].robot, (RobotKey{Team::kBlue, 1}));
  EXPECT_EQ(s.robots[1].robot, (RobotKey{Team::kBlue, 5}));
  EXPECT_EQ(s.robots[2].robot, (RobotKey{Team::kYellow, 0}));
  EXPECT_EQ(s.robots[3].robot, (RobotKey{Team::kYellow, 3}));
  EXPECT_EQ(s.frame, 7);
  EXPECT_EQ(s.time_s, 7.0 / 60.0);
  EXPECT_EQ(world.timeSeconds(), 7.0 / 60.0);
  EXPECT_DOUBLE_EQ(world.frameDurationSeconds(), 1.0 / 60.0);
}

TEST(WorldTest, ResetRemovesRobotsAndCentresTheBall) {
  World world(noDelayConfig());
  world.placeRobot(kBlue0, Vec2(1.0, 1.0), 0.0);
  world.placeBall(Vec2(2.0, 1.0), Vec2(1.0, 0.0));
  world.submitCommand(velocityCommand(kBlue0, Vec2(1.0, 0.0)));
  world.stepFrame();
  world.reset();
  EXPECT_EQ(world.submitCommand(velocityCommand(kBlue0, Vec2(1.0, 0.0))),
            CommandStatus::kRobotNotOnField);
  world.stepFrame();
  const WorldState s = world.state();
  EXPECT_TRUE(s.robots.empty());
  EXPECT_EQ(s.ball.position_m.head<2>(), Vec2::Zero());
  EXPECT_EQ(s.ball.velocity_mps.norm(), 0.0);
  EXPECT_EQ(s.frame, 2);  // time keeps running across a reset
  // a placed robot starts without the old command
  world.placeRobot(kBlue0, Vec2(1.0, 1.0), 0.0);
  for (int i = 0; i < 10; ++i) world.stepFrame();
  EXPECT_EQ(robotIn(world.state(), kBlue0).velocity_mps.norm(), 0.0);
}

// ---- actuation delay ----------------------------------------------------------------------

class ActuationDelayTest : public ::testing::TestWithParam<double> {};

TEST_P(ActuationDelayTest, CommandTakesEffectAtTheFirstSubstepAfterTheDelay) {
  WorldConfig config;
  config.actuation_delay_s = GetParam();
  World world(config);
  const double substep_s = 1.0 / (config.frame_rate_hz * config.substeps_per_frame);
  world.placeRobot(kBlue0, Vec2(-2.0, 0.0), 0.0);
  for (int i = 0; i < 5; ++i) world.stepFrame();  // commands are relative to "now"
  const double submit_s = world.timeSeconds();
  world.submitCommand(velocityCommand(kBlue0, Vec2(3.0, 0.0)));
  const double apply_s =
      std::ceil((submit_s + config.actuation_delay_s) / substep_s - 1e-6) * substep_s;
  for (int i = 0; i < 20; ++i) {
    world.stepFrame();
    const double t = world.timeSeconds();
    const double expected = config.limits.accel_mps2 * std::max(0.0, t - apply_s);
    EXPECT_NEAR(robotIn(world.state(), kBlue0).velocity_mps.x(), expected, 1e-9)
        << "delay " << config.actuation_delay_s << " at t " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(Delays, ActuationDelayTest,
                         ::testing::Values(0.0, 0.030, 0.050, 0.082, 0.1 / 3.0));

TEST(ActuationDelayTest, LatestCommandPersistsAndNewerOnesReplaceIt) {
  WorldConfig config;
  config.actuation_delay_s = 0.05;
  World world(config);
  world.placeRobot(kBlue0, Vec2(-3.0, 0.0), 0.0);
  world.submitCommand(velocityCommand(kBlue0, Vec2(1.0, 0.0)));
  for (int i = 0; i < 120; ++i) world.stepFrame();
  EXPECT_NEAR(robotIn(world.state(), kBlue0).velocity_mps.x(), 1.0, kTol);
  world.submitCommand(velocityCommand(kBlue0, Vec2(0.0, 1.0)));
  // still the old command until the delay has passed (3 frames at 60 Hz)
  for (int i = 0; i < 3; ++i) world.stepFrame();
  EXPECT_NEAR(robotIn(world.state(), kBlue0).velocity_mps.x(), 1.0, kTol);
  for (int i = 0; i < 120; ++i) world.stepFrame();
  const Vec2 v = robotIn(world.state(), kBlue0).velocity_mps;
  EXPECT_NEAR(v.x(), 0.0, kTol);
  EXPECT_NEAR(v.y(), 1.0, kTol);
}

// ---- determinism --------------------------------------------------------------------------

void driveScripted(World& world, std::mt19937_64& rng, int frame) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const RobotState& r : world.state().robots) {
    if ((frame + r.robot.id) % 15 != 0) continue;
    RobotCommand c = velocityCommand(r.robot, Vec2(3.0 * u(rng), 3.0 * u(rng)), 6.0 * u(rng));
    c.kick_speed_mps = u(rng) > 0.5 ? 5.0 : 0.0;
    c.dribble = u(rng) > 0.7;
    world.submitCommand(c);
  }
}

void expectIdentical(const WorldState& a, const WorldState& b) {
  ASSERT_EQ(a.robots.size(), b.robots.size());
  EXPECT_EQ(a.time_s, b.time_s);
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].position_m, b.robots[i].position_m);
    EXPECT_EQ(a.robots[i].theta_rad, b.robots[i].theta_rad);
    EXPECT_EQ(a.robots[i].velocity_mps, b.robots[i].velocity_mps);
    EXPECT_EQ(a.robots[i].omega_radps, b.robots[i].omega_radps);
  }
  EXPECT_EQ(a.ball.position_m, b.ball.position_m);
  EXPECT_EQ(a.ball.velocity_mps, b.ball.velocity_mps);
}

TEST(DeterminismTest, SameInputsGiveBitIdenticalStates) {
  WorldConfig config;
  config.seed = 42;
  // Both worlds live side by side and step alternately, which would expose any state
  // shared through ODE's global RNG.
  World a(config);
  World b(config);
  for (World* w : {&a, &b}) {
    for (int i = 0; i < 12; ++i) {
      const RobotKey key{i < 6 ? Team::kBlue : Team::kYellow, i % 6};
      w->placeRobot(key, Vec2(-1.25 + 0.5 * (i % 6), i < 6 ? -0.3 : 0.3), 0.5 * i);
    }
    w->placeBall(Vec2(0.0, 0.0), Vec2(1.0, 0.2));
  }
  std::mt19937_64 rng_a(9);
  std::mt19937_64 rng_b(9);
  for (int frame = 0; frame < 300; ++frame) {
    driveScripted(a, rng_a, frame);
    driveScripted(b, rng_b, frame);
    a.stepFrame();
    b.stepFrame();
    expectIdentical(a.state(), b.state());
    if (HasFailure()) FAIL() << "diverged at frame " << frame;
  }
}

}  // namespace
}  // namespace navbench::sim
