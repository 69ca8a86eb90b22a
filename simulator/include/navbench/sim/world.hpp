#pragma once
// The simulated SSL world: ODE bodies for robots and ball, static walls and goals, an
// on-board controller per robot and an actuation delay line. No LCM here.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "navbench/common/types.hpp"
#include "navbench/sim/config.hpp"

namespace navbench::sim {

enum class CommandFrame { kField, kRobot };

struct RobotCommand {
  RobotKey robot;
  CommandFrame frame = CommandFrame::kField;
  Vec2 velocity_mps = Vec2::Zero();
  double omega_radps = 0.0;
  double kick_speed_mps = 0.0;
  bool dribble = false;
};

struct RobotState {
  RobotKey robot;
  Vec2 position_m = Vec2::Zero();
  double theta_rad = 0.0;
  Vec2 velocity_mps = Vec2::Zero();
  double omega_radps = 0.0;
  // angle between the body's up axis and the world's, rad
  double tilt_rad = 0.0;
};

struct BallState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
};

struct WorldState {
  std::int64_t frame = 0;
  double time_s = 0.0;
  // sorted by (team, id)
  std::vector<RobotState> robots;
  BallState ball;
};

// Why a command was refused. Values, not exceptions: bad input is expected on a bus.
enum class CommandStatus {
  kAccepted,
  kNotFinite,     // NaN or inf in a field
  kUnknownRobot,  // id outside 0..max_robots_per_team-1
  kRobotNotOnField,
};
const char* commandStatusName(CommandStatus status);

enum class PlaceStatus { kPlaced, kUnknownRobot, kNotFinite, kOutsideBoundary };
const char* placeStatusName(PlaceStatus status);

class World {
 public:
  // Throws std::invalid_argument on an inconsistent config, naming the field.
  explicit World(const WorldConfig& config);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const WorldConfig& config() const;

  // Removes every robot, puts the ball at the centre at rest, clears pending commands.
  // Time and frame counters keep running.
  void reset();

  // Checks in this order: unknown robot, non-finite input, centre not inside the boundary
  // walls by at least the body radius. Placing a robot that is present teleports it and
  // keeps its commands; a newly placed robot brakes until its first command applies.
  PlaceStatus placeRobot(const RobotKey& robot, const Vec2& position_m, double theta_rad,
                         const Vec2& velocity_mps = Vec2::Zero());
  void removeRobot(const RobotKey& robot);
  // The ball starts without spin, so a moving ball slides first, like a flat kick.
  PlaceStatus placeBall(const Vec2& position_m, const Vec2& velocity_mps = Vec2::Zero());

  // Checks in this order: unknown robot, non-finite field, robot not on the field.
  // Queues a command that takes effect actuation_delay_s of sim time from now, and
  // replaces whatever that robot was last given. Limits are applied by the on-board
  // controller (clamping), not here.
  CommandStatus submitCommand(const RobotCommand& command);

  // Advances one frame (1 / frame_rate_hz) in substeps_per_frame physics steps.
  void stepFrame();

  WorldState state() const;
  double timeSeconds() const;
  std::int64_t frame() const;
  double frameDurationSeconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace navbench::sim
