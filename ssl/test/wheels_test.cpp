// The four-wheel kinematics with hand-computed numbers (wheels at 60/135/225/300 deg,
// d = 0.078 m; s_i = -sin(a_i) vx + cos(a_i) vy + d w).

#include "navbench/ssl/wheels.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "navbench/sim/config.hpp"

namespace {

using namespace navbench;
using namespace navbench::ssl;

constexpr double kHalfRoot3 = 0.8660254037844386;  // sin 60
constexpr double kHalfRoot2 = 0.7071067811865476;  // sin 45

TEST(Wheels, DefaultsAreNavbenchSims) {
  const sim::OmniWheelConfig sim_wheels;
  const WheelConfig ours;
  EXPECT_DOUBLE_EQ(ours.front_left_deg, sim_wheels.wheel_angles_deg[0]);
  EXPECT_DOUBLE_EQ(ours.back_left_deg, sim_wheels.wheel_angles_deg[1]);
  EXPECT_DOUBLE_EQ(ours.back_right_deg, sim_wheels.wheel_angles_deg[2]);
  EXPECT_DOUBLE_EQ(ours.front_right_deg, sim_wheels.wheel_angles_deg[3]);
  EXPECT_DOUBLE_EQ(ours.distance_m, sim_wheels.wheel_distance_m);
}

TEST(Wheels, ForwardAtOneMetrePerSecond) {
  const WheelKinematics k{WheelConfig{}};
  // vx = 1: s = -sin(a): front_left -0.866, back_left -0.707, back_right +0.707,
  // front_right +0.866.
  const WheelSpeeds s = k.wheelSpeeds({Vec2(1.0, 0.0), 0.0});
  EXPECT_NEAR(s.front_left_mps, -kHalfRoot3, 1e-12);
  EXPECT_NEAR(s.back_left_mps, -kHalfRoot2, 1e-12);
  EXPECT_NEAR(s.back_right_mps, kHalfRoot2, 1e-12);
  EXPECT_NEAR(s.front_right_mps, kHalfRoot3, 1e-12);
  const BodyVelocity b = k.bodyVelocity({kHalfRoot3, kHalfRoot2, -kHalfRoot2, -kHalfRoot3});
  EXPECT_NEAR(b.velocity_mps.x(), 1.0, 1e-12);
  EXPECT_NEAR(b.velocity_mps.y(), 0.0, 1e-12);
  EXPECT_NEAR(b.omega_radps, 0.0, 1e-12);
}

TEST(Wheels, LeftAndTurning) {
  const WheelKinematics k{WheelConfig{}};
  // vy = 1: s = cos(a): fl 0.5, bl -0.707, br -0.707, fr 0.5.
  BodyVelocity b = k.bodyVelocity({0.5, -kHalfRoot2, -kHalfRoot2, 0.5});
  EXPECT_NEAR(b.velocity_mps.x(), 0.0, 1e-12);
  EXPECT_NEAR(b.velocity_mps.y(), 1.0, 1e-12);
  EXPECT_NEAR(b.omega_radps, 0.0, 1e-12);
  // w = 1 rad/s: every wheel runs at d = 0.078 m/s.
  b = k.bodyVelocity({0.078, 0.078, 0.078, 0.078});
  EXPECT_NEAR(b.velocity_mps.norm(), 0.0, 1e-12);
  EXPECT_NEAR(b.omega_radps, 1.0, 1e-12);
}

TEST(Wheels, InconsistentSpeedsGiveTheLeastSquaresFit) {
  // Only the front-left wheel turns, at 1 m/s. J^T J = [[2.5, 0, 0], [0, 1.5, -(sqrt2-1) d],
  // [0, -(sqrt2-1) d, 4 d^2]], J^T s = (-sin 60, cos 60, d), so vx = -0.866/2.5 and, with
  // w' = w d, [[1.5, -(sqrt2-1)], [-(sqrt2-1), 4]] (vy, w') = (0.5, 1): det = 6 - (sqrt2-1)^2
  // = 5.828427, vy = (2 + (sqrt2-1)) / 5.828427 = 0.414214 (= sqrt2 - 1),
  // w' = (1.5 + 0.5 (sqrt2-1)) / 5.828427 = 0.292893 (= 1 - 1/sqrt2), w = w'/0.078.
  const WheelKinematics k{WheelConfig{}};
  const BodyVelocity b = k.bodyVelocity({0.0, 0.0, 0.0, 1.0});
  EXPECT_NEAR(b.velocity_mps.x(), -0.34641016, 1e-8);
  EXPECT_NEAR(b.velocity_mps.y(), std::sqrt(2.0) - 1.0, 1e-8);
  EXPECT_NEAR(b.omega_radps, (1.0 - 1.0 / std::sqrt(2.0)) / 0.078, 1e-7);
}

TEST(Wheels, ClockwiseConventionNegatesEveryWheel) {
  WheelConfig clockwise;
  clockwise.positive_counterclockwise = false;
  const WheelKinematics k{clockwise};
  const BodyVelocity b = k.bodyVelocity({-kHalfRoot3, -kHalfRoot2, kHalfRoot2, kHalfRoot3});
  EXPECT_NEAR(b.velocity_mps.x(), 1.0, 1e-12);
  EXPECT_NEAR(k.bodyVelocity({-0.078, -0.078, -0.078, -0.078}).omega_radps, 1.0, 1e-12);
}

TEST(Wheels, SingularGeometryIsMisuse) {
  WheelConfig flat;
  flat.front_left_deg = 90.0;
  flat.back_left_deg = 90.0;
  flat.back_right_deg = 270.0;
  flat.front_right_deg = 270.0;  // all wheels drive along x: y is not driven
  EXPECT_THROW(WheelKinematics{flat}, std::invalid_argument);
}

}  // namespace
