#include "navbench/planner/state_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace navbench::planner {
namespace {

// Advances position and velocity toward `command` by a straight-line velocity ramp.
// Along the ramp direction u the velocity component v.u grows linearly, so the change
// "opposes the motion" (v . u < 0, braking limit) at most once, at the start.
void rampLinear(Vec2& position, Vec2& velocity, const Vec2& command, double duration_s,
                const MotionLimits& limits) {
  double left_s = duration_s;
  for (int phase = 0; phase < 3 && left_s > 0.0; ++phase) {
    const Vec2 change = command - velocity;
    const double change_norm = change.norm();
    if (change_norm < 1e-12) break;
    const Vec2 u = change / change_norm;
    const double along = velocity.dot(u);
    const bool braking = along < 0.0;
    const double a = braking ? limits.brake_mps2 : limits.accel_mps2;
    double phase_s = std::min(left_s, change_norm / a);
    // The braking phase ends where v . u crosses zero; from there the limit is accel.
    if (braking) phase_s = std::min(phase_s, -along / a);
    const Vec2 accel = u * a;
    position += velocity * phase_s + 0.5 * accel * phase_s * phase_s;
    velocity += accel * phase_s;
    left_s -= phase_s;
    if (phase_s == change_norm / a) velocity = command;  // land exactly, no drift
  }
  position += velocity * left_s;
}

void rampAngular(double& heading, double& rate, double command, double duration_s, double alpha) {
  const double change = command - rate;
  const double ramp_s = std::min(duration_s, std::abs(change) / alpha);
  const double a = change >= 0.0 ? alpha : -alpha;
  heading += rate * ramp_s + 0.5 * a * ramp_s * ramp_s;
  rate = ramp_s * alpha >= std::abs(change) ? command : rate + a * ramp_s;
  heading += rate * (duration_s - ramp_s);
}

}  // namespace

RobotState applyCommand(const RobotState& state, const Vec2& command_velocity_mps,
                        double command_omega_radps, double duration_s, const ActuatorModel& model) {
  RobotState next = state;
  if (!(duration_s > 0.0)) return next;
  // The on-board controller clamps before it ramps (docs/simulator.md).
  Vec2 command = command_velocity_mps;
  const double speed = command.norm();
  if (speed > model.limits.vmax_mps) command *= model.limits.vmax_mps / speed;
  const double omega = std::clamp(command_omega_radps, -model.angular.omega_max_radps,
                                  model.angular.omega_max_radps);
  rampLinear(next.position_m, next.velocity_mps, command, duration_s, model.limits);
  rampAngular(next.heading_rad, next.yaw_rate_radps, omega, duration_s,
              model.angular.alpha_max_radps2);
  next.heading_rad = wrapAngle(next.heading_rad);
  return next;
}

RobotState predictState(const RobotState& observed, const std::deque<SentCommand>& commands,
                        double now_s, double delay_s, const ActuatorModel& model) {
  if (!std::isfinite(delay_s) || delay_s < 0.0) {
    throw std::invalid_argument("predictState: delay_s must be finite and >= 0, got " +
                                std::to_string(delay_s));
  }
  validate(model.limits);
  if (!(model.angular.alpha_max_radps2 > 0.0) || !(model.angular.omega_max_radps > 0.0)) {
    throw std::invalid_argument("predictState: angular limits must be > 0");
  }
  RobotState state = observed;
  if (delay_s == 0.0) return state;
  const double window_start_s = now_s - delay_s;

  // The command in force when the window opens.
  Vec2 velocity = observed.velocity_mps;
  double omega = observed.yaw_rate_radps;
  std::size_t i = 0;
  for (; i < commands.size() && commands[i].t_s <= window_start_s; ++i) {
    velocity = commands[i].velocity_mps;
    omega = commands[i].omega_radps;
  }
  double t_s = window_start_s;
  for (; i < commands.size() && commands[i].t_s < now_s; ++i) {
    state = applyCommand(state, velocity, omega, commands[i].t_s - t_s, model);
    t_s = std::max(t_s, commands[i].t_s);
    velocity = commands[i].velocity_mps;
    omega = commands[i].omega_radps;
  }
  return applyCommand(state, velocity, omega, now_s - t_s, model);
}

}  // namespace navbench::planner
