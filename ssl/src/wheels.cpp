#include "navbench/ssl/wheels.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace navbench::ssl {

WheelKinematics::WheelKinematics(const WheelConfig& config) {
  const double deg = std::acos(-1.0) / 180.0;
  const double sign = config.positive_counterclockwise ? 1.0 : -1.0;
  const double angles_deg[4] = {config.front_right_deg, config.back_right_deg, config.back_left_deg,
                                config.front_left_deg};
  for (int i = 0; i < 4; ++i) {
    const double a = angles_deg[i] * deg;
    body_to_wheels_.row(i) << -std::sin(a), std::cos(a), config.distance_m;
  }
  body_to_wheels_ *= sign;
  const Eigen::Matrix3d normal = body_to_wheels_.transpose() * body_to_wheels_;
  if (std::abs(normal.determinant()) < 1e-12) {
    throw std::invalid_argument("wheels: these wheel angles cannot drive all three axes");
  }
  wheels_to_body_ = normal.inverse() * body_to_wheels_.transpose();
}

BodyVelocity WheelKinematics::bodyVelocity(const WheelSpeeds& w) const {
  const Eigen::Vector4d s(w.front_right_mps, w.back_right_mps, w.back_left_mps, w.front_left_mps);
  const Eigen::Vector3d body = wheels_to_body_ * s;
  return BodyVelocity{Vec2(body.x(), body.y()), body.z()};
}

WheelSpeeds WheelKinematics::wheelSpeeds(const BodyVelocity& body) const {
  const Eigen::Vector4d s =
      body_to_wheels_ *
      Eigen::Vector3d(body.velocity_mps.x(), body.velocity_mps.y(), body.omega_radps);
  return WheelSpeeds{s[0], s[1], s[2], s[3]};
}

}  // namespace navbench::ssl
