#include "navbench/sim/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace navbench::sim {
namespace {

constexpr double kTol = 1e-9;

const RobotKey kBlue0{Team::kBlue, 0};
const RobotKey kBlue1{Team::kBlue, 1};

WorldConfig noDelayConfig() {
  WorldConfig config;
  config.actuation_delay_s = 0.0;
  return config;
}

RobotCommand velocityCommand(const RobotKey& robot, const Vec2& velocity_mps,
                             double omega_radps = 0.0,
                             CommandFrame frame = CommandFrame::kField) {
  RobotCommand c;
  c.robot = robot;
  c.frame = frame;
  c.velocity_mps = velocity_mps;
  c.omega_radps = omega_radps;
  return c;
}

const RobotState& robotIn(const WorldState& state, const RobotKey& key) {
  for (const RobotState& r : state.robots) {
    if (r.robot == key) return r;
  }
  throw std::runtime_error("robot missing from state");
}

// ---- configuration and input validation --------------------------------------------------

TEST(WorldConfigTest, RejectsInconsistentValuesNamingTheField) {
  WorldConfig config;
  config.substeps_per_frame = 0;
  try {
    World world(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("substeps_per_frame"), std::string::npos);
  }
  config = WorldConfig{};
  config.robot_mass_kg = 0.0;
  EXPECT_THROW(World{config}, std::invalid_argument);
  config = WorldConfig{};
  config.limits.brake_mps2 = std::nan("");
  EXPECT_THROW(World{config}, std::invalid_argument);
  config = WorldConfig{};
  config.ball_wall_restitution = 1.5;
  EXPECT_THROW(World{config}, std::invalid_argument);
}

TEST(WorldConfigTest, ParsesDriveModelNames) {
  EXPECT_EQ(parseDriveModel("force"), DriveModel::kForceController);
  EXPECT_EQ(parseDriveModel("omni"), DriveModel::kOmniWheels);
  EXPECT_THROW(parseDriveModel("tank"), std::invalid_argument);
}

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
  EXPECT_EQ(world.placeRobot(kBlue0, Vec2::Zero(), 0.0, Vec2(0.0, NAN)),
            PlaceStatus::kNotFinite);
  EXPECT_EQ(world.placeRobot(kBlue0, Vec2(wall_x + 0.01, 0.0), 0.0),
            PlaceStatus::kOutsideBoundary);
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

TEST(BallTest, FastBallBouncesOffARobot) {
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
  const double limit = config.field.halfWidth() + config.field.boundary_width_m -
                       config.field.robot_radius_m;
  World world(config);
  world.placeRobot(kBlue0, Vec2(1.0, 2.5), 0.0);
  world.submitCommand(velocityCommand(kBlue0, Vec2(0.5, 3.0)));
  for (int i = 0; i < 120; ++i) {
    world.stepFrame();
    ASSERT_LE(robotIn(world.state(), kBlue0).position_m.y(), limit + 0.003) << "frame " << i;
  }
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
