// The on-board controller: commands take effect after the actuation delay, the velocity
// ramps within the limits from the measured state, and the omni-wheel model limits the
// wrench to what four motors can deliver (docs/simulator.md, "Drive models").

#include <algorithm>
#include <cmath>

#include "world_impl.hpp"

namespace navbench::sim {

using namespace internal;  // the world's private parts (world_impl.hpp)

namespace {

constexpr double kGravityMps2 = 9.81;
// A pending command counts as due at a substep that starts within this of its apply time;
// absorbs rounding in "now + delay" without ever moving a command by a whole substep.
constexpr double kTimeEpsilonS = 1e-9;

// One controller tick toward `target`: the velocity change is capped at brake*dt when it
// opposes the current motion (the speed falls) and at accel*dt otherwise.
Vec2 rampVelocity(const Vec2& velocity, const Vec2& target, double accel_mps2, double brake_mps2,
                  double dt_s) {
  const Vec2 change = target - velocity;
  const double change_norm = change.norm();
  const double limit_mps2 = change.dot(velocity) < 0.0 ? brake_mps2 : accel_mps2;
  const double max_change = limit_mps2 * dt_s;
  if (change_norm <= max_change) return target;
  return velocity + change * (max_change / change_norm);
}

double rampScalar(double value, double target, double max_rate, double dt_s) {
  const double max_change = max_rate * dt_s;
  return value + std::clamp(target - value, -max_change, max_change);
}

}  // namespace

void World::Impl::applyDueCommands(double now_s) {
  for (Robot& r : robots) {
    while (!r.pending.empty() && r.pending.front().apply_time_s <= now_s + kTimeEpsilonS) {
      r.active = r.pending.front().command;
      r.pending.pop_front();
    }
  }
}

void World::Impl::drive(Robot& r, double dt) {
  const RobotLimits& lim = config.limits;
  const double theta = yawOf(r.body);
  const Vec2 velocity = planarVelocity(r.body);
  const double omega = dBodyGetAngularVel(r.body)[2];

  Vec2 target = r.active.frame == CommandFrame::kRobot ? rotate(r.active.velocity_mps, theta)
                                                       : r.active.velocity_mps;
  const double target_speed = target.norm();
  if (target_speed > lim.vmax_mps) target *= lim.vmax_mps / target_speed;
  const double target_omega =
      std::clamp(r.active.omega_radps, -lim.omega_max_radps, lim.omega_max_radps);

  // The setpoint ramp starts from the measured velocity each tick, which is a setpoint
  // ramp that cannot wind up while the robot is blocked by a wall or another robot.
  const Vec2 next_velocity = rampVelocity(velocity, target, lim.accel_mps2, lim.brake_mps2, dt);
  const double next_omega = rampScalar(omega, target_omega, lim.alpha_max_radps2, dt);
  Vec2 force = config.robot_mass_kg * (next_velocity - velocity) / dt;
  double torque = robot_yaw_inertia_kgm2 * (next_omega - omega) / dt;

  if (config.drive == DriveModel::kOmniWheels) {
    wheelLimitedWrench(theta, velocity, omega, force, torque);
  }
  dBodyAddForce(r.body, force.x(), force.y(), 0.0);
  dBodyAddTorque(r.body, 0.0, 0.0, torque);
}

// Replaces the wanted body wrench by what four torque- and traction-limited wheels can
// deliver: split by least squares, clip each wheel, sum back.
void World::Impl::wheelLimitedWrench(double theta, const Vec2& velocity, double omega, Vec2& force,
                                     double& torque) const {
  const OmniWheelConfig& w = config.omni;
  const Vec2 force_robot = rotate(force, -theta);
  const Vec2 velocity_robot = rotate(velocity, -theta);
  const Eigen::Vector4d wanted =
      wrench_to_wheels * Eigen::Vector3d(force_robot.x(), force_robot.y(), torque);
  const double traction_n =
      w.wheel_traction_coefficient * config.robot_mass_kg * kGravityMps2 / 4.0;
  Vec2 total_robot = Vec2::Zero();
  double total_torque = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Vec2 dir = wheel_directions.col(i);
    const double rim_speed_mps = dir.dot(velocity_robot) + w.wheel_distance_m * omega;
    const double wheel_speed_radps = rim_speed_mps / w.wheel_radius_m;
    // A DC motor loses torque linearly with speed while it drives the wheel, and has its
    // full torque available to brake it.
    const bool motoring = wanted[i] * rim_speed_mps > 0.0;
    const double speed_fraction = std::abs(wheel_speed_radps) / w.motor_no_load_speed_radps;
    const double torque_nm = motoring
                                 ? w.motor_stall_torque_nm * std::max(0.0, 1.0 - speed_fraction)
                                 : w.motor_stall_torque_nm;
    const double limit_n = std::min(torque_nm / w.wheel_radius_m, traction_n);
    const double wheel_force_n = std::clamp(wanted[i], -limit_n, limit_n);
    total_robot += wheel_force_n * dir;
    total_torque += wheel_force_n * w.wheel_distance_m;
  }
  force = rotate(total_robot, theta);
  torque = total_torque;
}

}  // namespace navbench::sim
