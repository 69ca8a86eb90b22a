#pragma once
// The Smith-predictor state estimate of TBBES (thesis section 3.4.1): replay the commands
// sent within the actuation-delay window on the delayed (filtered) vision state.
//
// Timing. A command stamped t (the vision frame it answered) acts on the motors at
// t + actuation delay, and its effect shows in vision a vision latency later: `delay_s` is
// the sum, measured end to end (thesis: 0.082 s; `./navbench calibrate-delay`). The state
// seen at now_s therefore reflects every command stamped before now_s - delay_s, and the
// commands stamped in [now_s - delay_s, now_s) are in flight. Replaying them for delay_s
// seconds gives the state the robot will have when the command computed now takes effect:
// the "current" state a planner must start from for its first command to fit.

#include <deque>

#include "navbench/planner/motion_limits.hpp"
#include "navbench/planner/strategy.hpp"

namespace navbench::planner {

/// How the robot's on-board controller turns a velocity command into motion: the velocity
/// vector moves straight toward the (speed-clamped) command at `brake_mps2` while the change
/// opposes the current velocity and at `accel_mps2` otherwise; the yaw rate likewise at
/// alpha_max_radps2. This is navbench-sim's force controller (docs/simulator.md).
struct ActuatorModel {
  MotionLimits limits;
  AngularLimits angular;
};

/// The state after applying one constant command for duration_s seconds, integrated exactly
/// (piecewise constant acceleration). Pure. Negative durations are treated as 0.
RobotState applyCommand(const RobotState& state, const Vec2& command_velocity_mps,
                        double command_omega_radps, double duration_s, const ActuatorModel& model);

/// The Smith prediction: `observed` (the filtered state at now_s) advanced over delay_s
/// seconds, during which the commands of `commands` (oldest first) are replayed at their
/// stamps shifted by delay_s. The command in force when the window opens is the last one
/// stamped at or before now_s - delay_s; when the buffer holds none, the robot is taken to
/// hold its observed velocity until the first command of the window. Commands stamped at
/// or after now_s are ignored. delay_s = 0 returns `observed` unchanged.
/// Throws std::invalid_argument on a negative or non-finite delay_s.
RobotState predictState(const RobotState& observed, const std::deque<SentCommand>& commands,
                        double now_s, double delay_s, const ActuatorModel& model);

}  // namespace navbench::planner
