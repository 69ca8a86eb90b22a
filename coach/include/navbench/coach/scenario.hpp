#pragma once
// A scenario: one test case of the coach, loaded from YAML (format: scenarios/README.md).
// The loader is the one schema authority: every file the generator writes and every file
// a person edits goes through loadScenario, which either returns a complete Scenario or
// throws ScenarioError naming the file, the line, the key and what is wrong.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/common/types.hpp"

namespace navbench::coach {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Pose {
  Vec2 position_m = Vec2::Zero();
  double theta_rad = 0.0;
};

struct RobotPlacement {
  RobotKey robot;
  Pose pose;
};

// A target change, `after_s` after the previous target (or the task's start) was issued.
struct TargetChange {
  double after_s = 0.0;
  Pose target;
};

struct Task {
  // where the robot is expected to be when the task starts (the previous task's last
  // target, or its placement): informational, used by the statistics
  Vec2 start_m = Vec2::Zero();
  Pose target;
  std::vector<TargetChange> changes;
  double timeout_s = 0.0;
  bool avoid_defense_areas = true;
};

struct MeasuredRobot {
  RobotKey robot;
  std::vector<Task> tasks;
};

enum class OthersBehaviour { kStatic, kSwap, kMarking };
const char* othersBehaviourName(OthersBehaviour behaviour);

// Two obstacle robots exchange places, `after_s` after the previous swap (or the start).
struct Swap {
  double after_s = 0.0;
  RobotKey a;
  RobotKey b;
};

struct SwapSchedule {
  // start over from the first swap when the list is used up
  bool repeat = true;
  std::vector<Swap> swaps;
};

struct MarkingSetup {
  std::vector<RobotKey> defenders;  // measured (blue)
  std::vector<RobotKey> attackers;  // obstacles (yellow)
  // distance from the attacker to the marking point, along the line to the goal centre
  double mark_distance_m = 0.3;
  // the risk zone: points this far (between inner and outer) from the defense area
  double risk_inner_m = 0.3;
  double risk_outer_m = 1.2;
  // a defender's target is re-sent only when the marking point moved this much
  double retarget_threshold_m = 0.02;
  // per wave, one point per attacker (in attackers' order)
  std::vector<std::vector<Vec2>> waves;
  double task_timeout_s = 10.0;
};

enum class RefereeCommand { kHalt, kStop, kStart };
const char* refereeCommandName(RefereeCommand command);

struct RefereeEntry {
  // seconds after the start of the run (the end of setup)
  double at_s = 0.0;
  RefereeCommand command = RefereeCommand::kHalt;
};

struct RobotLimits {
  double vmax_mps = 3.0;
  double accel_mps2 = 3.0;
  double brake_mps2 = 3.0;
};

struct Scenario {
  std::string source;  // file it came from
  std::string name;
  std::string description;
  long long seed = 0;
  FieldGeometry field;
  std::string realism = "realistic";
  RobotLimits limits;
  std::vector<RobotPlacement> robots;
  Vec2 ball_m = Vec2::Zero();
  OthersBehaviour others = OthersBehaviour::kStatic;
  std::vector<MeasuredRobot> measured;
  SwapSchedule swaps;
  std::optional<MarkingSetup> marking;
  std::vector<RefereeEntry> referee;

  // Number of measured navigation tasks (marking: waves x defenders).
  int taskCount() const;
  const RobotPlacement* placementOf(const RobotKey& robot) const;
};

// Parses `text`; `source` names it in error messages. Throws ScenarioError.
Scenario parseScenario(const std::string& text, const std::string& source);
// Reads and parses a file. Throws ScenarioError (also when the file cannot be read).
Scenario loadScenario(const std::string& path);

// "blue 3" -> RobotKey; throws std::invalid_argument.
RobotKey parseRobotRef(const std::string& text);
std::string robotRefName(const RobotKey& robot);

}  // namespace navbench::coach
