#pragma once
// Four-wheel omni kinematics, for MoveWheelVelocity (docs/ssl_protocols.md, "Wheel
// velocities").
//
// Convention: wheel i sits at angle a_i, counter-clockwise from the robot's front, at
// distance d from the centre, and drives along the tangent t_i = (-sin a_i, cos a_i). Its
// rim speed for a body velocity (vx, vy) in the robot frame (x forward, y left) and yaw
// rate w (counter-clockwise) is
//     s_i = -sin(a_i) vx + cos(a_i) vy + d w
// so a positive speed turns the robot counter-clockwise (navbench-sim's convention, and
// WheelConfig::positive_counterclockwise = true; false negates every s_i). Four wheels
// over-determine three body speeds: the inverse is the least-squares solution
//     (vx, vy, w) = (J^T J)^-1 J^T s,   J = rows (-sin a_i, cos a_i, d),
// exact when the four speeds are consistent, the best fit when a wheel would slip.

#include <Eigen/Core>

#include "navbench/ssl/config.hpp"
#include "navbench/ssl/types.hpp"

namespace navbench::ssl {

/// Rim speeds in the order of the protocol's fields, m/s.
struct WheelSpeeds {
  double front_right_mps = 0.0;
  double back_right_mps = 0.0;
  double back_left_mps = 0.0;
  double front_left_mps = 0.0;
};

struct BodyVelocity {
  Vec2 velocity_mps = Vec2::Zero();  // robot frame: x forward, y left
  double omega_radps = 0.0;          // counter-clockwise
};

class WheelKinematics {
 public:
  /// Throws std::invalid_argument when the wheels cannot drive all three axes.
  explicit WheelKinematics(const WheelConfig& config);

  BodyVelocity bodyVelocity(const WheelSpeeds& wheels) const;
  WheelSpeeds wheelSpeeds(const BodyVelocity& body) const;

 private:
  // rows: front_right, back_right, back_left, front_left
  Eigen::Matrix<double, 4, 3> body_to_wheels_;
  Eigen::Matrix<double, 3, 4> wheels_to_body_;
};

}  // namespace navbench::ssl
