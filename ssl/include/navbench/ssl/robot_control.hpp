#pragma once
// RobotControl <-> navbench team commands (docs/ssl_protocols.md, "Robot control").
//
// --serve: a team's RobotControl (UDP 10301 blue, 10302 yellow) becomes one COMMANDS
// message with a velocity command per robot, and a RobotControlResponse for the sender:
//   global_velocity  -> field-frame command (x, y, angular)
//   local_velocity   -> robot-frame command (forward, left, angular); the simulator turns it
//                       by the robot's true heading each step (local_velocity_frame = robot),
//                       or the gateway turns it by the last seen heading (= field)
//   wheel_velocity   -> body velocity by the inverse wheel kinematics (wheels.hpp), then as
//                       local_velocity
//   no move_command  -> zero velocity
//   kick_speed       -> flat kick of that speed; kick_angle != 0 is answered with
//                       CHIP_KICK_UNSUPPORTED and kicked flat
//   dribbler_speed   -> dribbler on when non-zero
// Each robot's command is checked alone: a bad one (unknown robot, not finite, too fast,
// duplicate id) is left out, answered with an error, and counted; the others go on.
//
// --client: navbench's COMMANDS become a RobotControl for the external simulator.

#include <cstddef>
#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/ssl/config.hpp"
#include "navbench/ssl/scene.hpp"
#include "navbench/ssl/types.hpp"
#include "navbench/ssl/wheels.hpp"
#include "ssl_simulation_robot_control.pb.h"
#include "ssl_simulation_robot_feedback.pb.h"

namespace navbench::ssl {

/// The answer's error for a problem: code = the kind after its last ':', upper case
/// ("robot_control:too_fast" -> "TOO_FAST"), message = the detail.
sslproto::SimulatorError simulatorError(const Problem& problem);
/// A simulator's error code as a counter key: lower case, at most 40 of [a-z0-9_].
std::string errorCodeKey(const std::string& code);

/// Whether the ball touches the robot's dribbler: within robot radius + ball radius +
/// reach_margin_m of the centre, and within max_bearing_rad of the robot's front.
bool dribblerContact(const RobotSighting& robot, const BallSighting& ball,
                     const FieldGeometry& field, const DribblerContactConfig& config);

struct ControlResult {
  TeamCommands commands;  // the accepted ones (possibly none)
  sslproto::RobotControlResponse response;
  std::vector<Problem> problems;
};

class RobotControlTranslator {
 public:
  /// Throws std::invalid_argument for singular wheel geometry.
  RobotControlTranslator(const ServeConfig& config, FieldGeometry field);

  /// Decodes (strictly, decode.hpp) and translates one datagram of `team`'s control port.
  ControlResult translate(Team team, const void* data, std::size_t size, const Scene& scene) const;
  ControlResult translate(Team team, const sslproto::RobotControl& control,
                          const Scene& scene) const;

 private:
  std::optional<Problem> move(const sslproto::RobotCommand& in, const RobotSighting& seen,
                              VelocityCommand& out) const;
  std::optional<Problem> actuators(const sslproto::RobotCommand& in, VelocityCommand& out,
                                   std::vector<Problem>& unsupported) const;
  std::optional<Problem> checkSpeed(const Vec2& velocity_mps, double omega_radps,
                                    const std::string& what) const;

  ServeConfig config_;
  FieldGeometry field_;
  WheelKinematics wheels_;
};

/// --client: one RobotControl for a team's commands. Field-frame commands become
/// global_velocity, robot-frame ones local_velocity; kick_speed and dribbler_speed are
/// always set (0 = off), the dribbler to `dribbler_speed_rpm` when on.
sslproto::RobotControl robotControlFor(const TeamCommands& commands, double dribbler_speed_rpm);

/// --client: the errors an external simulator answered a RobotControl with, as problems
/// ("simulator:CODE"); an undecodable answer is one problem too.
std::vector<Problem> readRobotControlResponse(const void* data, std::size_t size);

}  // namespace navbench::ssl
