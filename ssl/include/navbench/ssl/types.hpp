#pragma once
// navbench's side of the SSL gateway: plain value types the translators take and give,
// with sim time in integer microseconds as on the bus and SI units everywhere (the
// league's millimetres exist only inside the protobuf messages). Nothing here knows LCM;
// the gateway node converts these to and from its bus messages.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "navbench/common/types.hpp"

namespace navbench::ssl {

/// One rejected input: `kind` is a stable counter key ("robot_control:not_finite"),
/// `detail` says what and where, for the one message printed per kind.
struct Problem {
  std::string kind;
  std::string detail;
};

/// Rejected inputs counted by kind (what the node publishes in PROCESS_STATUS).
class Rejections {
 public:
  void add(const Problem& problem) { ++counts_[problem.kind]; }
  void add(const std::vector<Problem>& problems) {
    for (const Problem& p : problems) add(p);
  }
  std::int64_t count(const std::string& kind) const {
    const auto it = counts_.find(kind);
    return it == counts_.end() ? 0 : it->second;
  }
  std::int64_t total() const {
    std::int64_t sum = 0;
    for (const auto& entry : counts_) sum += entry.second;
    return sum;
  }
  const std::map<std::string, std::int64_t>& counts() const { return counts_; }

 private:
  std::map<std::string, std::int64_t> counts_;
};

struct RobotSighting {
  Team team = Team::kBlue;
  int id = 0;
  Vec2 position_m = Vec2::Zero();  // field frame
  double theta_rad = 0.0;
  double confidence = 1.0;  // 0..1
};

struct BallSighting {
  Vec2 position_m = Vec2::Zero();  // field frame
  double z_m = 0.0;                // above the carpet
  double confidence = 1.0;         // 0..1
};

/// One navbench vision frame (the VISION channel): published at sent_utime, showing the
/// world as it was at capture_utime, both sim time in us.
struct VisionFrame {
  std::int64_t frame_number = 0;
  std::int64_t sent_utime = 0;
  std::int64_t capture_utime = 0;
  std::vector<RobotSighting> robots;
  std::vector<BallSighting> balls;
};

/// The frame a velocity command is expressed in (robot_command_t FRAME_FIELD / FRAME_ROBOT):
/// a robot-frame command is turned by the robot's current heading in the simulator itself.
enum class VelocityFrame { kField, kRobot };

struct VelocityCommand {
  int id = 0;
  VelocityFrame frame = VelocityFrame::kField;
  Vec2 velocity_mps = Vec2::Zero();  // robot frame: x forward, y left
  double omega_radps = 0.0;          // counter-clockwise
  double kick_speed_mps = 0.0;       // flat kick; 0 = none
  bool dribble = false;
};

struct TeamCommands {
  Team team = Team::kBlue;
  std::vector<VelocityCommand> commands;
};

struct RobotPlacement {
  RobotKey robot;
  bool present = true;  // false takes the robot off the field
  Vec2 position_m = Vec2::Zero();
  double theta_rad = 0.0;
  Vec2 velocity_mps = Vec2::Zero();
};

struct BallPlacement {
  Vec2 position_m = Vec2::Zero();
  Vec2 velocity_mps = Vec2::Zero();
};

/// What SIM_CONTROL can say: a reset, robot placements, a ball placement (applied in that
/// order by the simulator).
struct SimControl {
  bool reset = false;
  std::vector<RobotPlacement> robots;
  std::optional<BallPlacement> ball;
};

/// The game states navbench's referee knows (REFEREE_COMMAND's COMMAND_*).
enum class GameCommand { kHalt, kStop, kStart };

inline const char* gameCommandName(GameCommand command) {
  switch (command) {
    case GameCommand::kHalt:
      return "HALT";
    case GameCommand::kStop:
      return "STOP";
    case GameCommand::kStart:
      return "START";
  }
  return "?";
}

}  // namespace navbench::ssl
