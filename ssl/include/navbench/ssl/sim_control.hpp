#pragma once
// SimulatorCommand <-> navbench SIM_CONTROL (docs/ssl_protocols.md, "Simulator control").
//
// --serve (UDP 10300): teleports become placements; the SimulatorResponse lists an error
// for everything not done as asked:
//   TeleportRobot  id (team YELLOW/BLUE, id < the division's robots per team), x, y,
//                  orientation (a missing one keeps the robot's last seen value), v_x, v_y,
//                  present=false (taken off the field) are supported.
//                  v_angular != 0: ANGULAR_VELOCITY_UNSUPPORTED (placed without spin);
//                  by_force: BY_FORCE_UNSUPPORTED (teleported instead).
//   TeleportBall   x, y (missing: the last seen ball's), vx, vy are supported.
//                  z or vz != 0: BALL_HEIGHT_UNSUPPORTED (placed on the carpet);
//                  teleport_safely: TELEPORT_SAFELY_UNSUPPORTED (placed exactly there);
//                  roll with a velocity: ROLL_UNSUPPORTED (a moving ball starts sliding);
//                  by_force: BY_FORCE_UNSUPPORTED (teleported instead).
//   simulation_speed != 1: SIMULATION_SPEED_UNSUPPORTED (--serve runs in real time).
//   config (any part): CONFIG_UNSUPPORTED (geometry, robot specs, realism and the vision
//                  port are navbench's own settings).
// A teleport that cannot be done (unknown team or robot, not finite, outside the walls,
// too fast, no position to keep) is left out and answered with its error.
//
// --client: SIM_CONTROL becomes a SimulatorCommand for the external simulator.

#include <cstddef>
#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/ssl/config.hpp"
#include "navbench/ssl/scene.hpp"
#include "navbench/ssl/types.hpp"
#include "ssl_simulation_control.pb.h"

namespace navbench::ssl {

struct SimCommandResult {
  SimControl control;  // what to place (possibly nothing)
  sslproto::SimulatorResponse response;
  std::vector<Problem> problems;
  bool empty() const { return !control.reset && control.robots.empty() && !control.ball; }
};

class SimulatorCommandTranslator {
 public:
  SimulatorCommandTranslator(const ServeConfig& config, FieldGeometry field);

  /// Decodes (strictly, decode.hpp; the config part is not inspected) and translates.
  SimCommandResult translate(const void* data, std::size_t size, const Scene& scene) const;
  SimCommandResult translate(const sslproto::SimulatorCommand& command, const Scene& scene) const;

 private:
  std::optional<Problem> robot(const sslproto::TeleportRobot& in, const Scene& scene,
                               RobotPlacement& out, std::vector<Problem>& unsupported) const;
  std::optional<Problem> ball(const sslproto::TeleportBall& in, const Scene& scene,
                              BallPlacement& out, std::vector<Problem>& unsupported) const;
  std::optional<Problem> inside(const Vec2& position_m, double radius_m,
                                const std::string& what) const;

  ServeConfig config_;
  FieldGeometry field_;
};

/// --client: one SimulatorCommand for a SIM_CONTROL. A reset teleports every robot on the
/// field (per `scene`) off it and the ball to the centre at rest, before the placements.
sslproto::SimulatorCommand simulatorCommandFor(const SimControl& control, const Scene& scene);

/// --client: the errors an external simulator answered a SimulatorCommand with.
std::vector<Problem> readSimulatorResponse(const void* data, std::size_t size);

}  // namespace navbench::ssl
