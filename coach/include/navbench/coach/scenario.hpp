#pragma once
// A scenario: one test case of the coach, loaded from YAML (format: scenarios/README.md).
// The loader is the one schema authority: every file the generator writes and every file
// a person edits goes through it, and it either returns a complete Scenario or throws
// ScenarioError naming the file, the line, the key and what is wrong. Every field of the
// format is declared once with the parameter mechanism (the structs below that map onto
// the file 1:1 declare themselves; the rest is in src/scenario_file.hpp); the checks the
// declarations cannot express (positions against the field, robots against each other,
// references, chaining, schedules) are in src/scenario_checks.cpp.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "navbench/coach/scenario_codecs.hpp"
#include "navbench/common/field.hpp"
#include "navbench/common/param_tree.hpp"
#include "navbench/common/params.hpp"
#include "navbench/common/physical_limits.hpp"
#include "navbench/common/types.hpp"

namespace navbench::coach {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RobotPlacement {
  RobotKey robot;
  Pose pose;

  template <class V>
  void declare(V& v) {
    v.value("robot", robot, robotCodec(), "the robot, like blue 3", params::kRequired);
    v.value("at", pose, poseCodec(), "where it is placed: [x, y] or [x, y, theta] (m, rad)",
            params::kRequired);
  }
};

// A target change, `after_s` after the previous target (or the task's start) was issued.
struct TargetChange {
  double after_s = 0.0;
  // informational: the fraction of the way to the current target that the generator
  // assumed the robot had covered when the change comes
  double completion = 0.0;
  Pose target;

  template <class V>
  void declare(V& v) {
    v.number("after_s", after_s, "s", params::atLeast(0.0),
             "since the previous target (the task's start for the first change)",
             params::kRequired);
    v.number("completion", completion, "", params::between(0.0, 1.0),
             "informational: the completion toward the current target the generator assumed");
    v.value("target", target, poseCodec(), "the new target [x, y] or [x, y, theta]",
            params::kRequired);
  }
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
const params::Choices<OthersBehaviour>& othersBehaviourNames();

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
const params::Choices<RefereeCommand>& refereeCommandNames();

struct RefereeEntry {
  double at_s = 0.0;
  RefereeCommand command = RefereeCommand::kHalt;

  template <class V>
  void declare(V& v) {
    v.number("at_s", at_s, "s", params::atLeast(0.0),
             "after the start of the run (the end of setup); in time order", params::kRequired);
    v.choice("command", command, refereeCommandNames(), "the command to send", params::kRequired);
  }
};

// The robots' limits: NAV_TASK's max_speed and the simulator's options (--print-sim-args).
struct RobotLimits {
  double vmax_mps = 3.0;
  double accel_mps2 = 3.0;
  double brake_mps2 = 3.0;

  template <class V>
  void declare(V& v) {
    // a robot's physical ceiling (common/physical_limits.hpp): beyond it, refused
    v.number("vmax_mps", vmax_mps, "m/s", robotSpeedRange(),
             "speed limit (NAV_TASK max_speed, navbench-sim --vmax)");
    v.number("accel_mps2", accel_mps2, "m/s^2", robotAccelRange(),
             "acceleration limit (navbench-sim --accel)");
    v.number("brake_mps2", brake_mps2, "m/s^2", robotAccelRange(),
             "braking limit (navbench-sim --brake)");
  }
};

struct Scenario {
  std::string source;       // file it came from
  std::string config_hash;  // params::configHash of the file's declared fields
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
// The same with `overrides` (navbench-coach's --params, --realism and --set) merged into
// the file's tree first: a map replaces key by key, a list or value as a whole.
Scenario loadScenario(const std::string& path, const params::Node& overrides);
// Reads a parameter tree (a file's, perhaps with --params / --set overrides merged in);
// `source` names it where the tree does not. Throws ScenarioError.
Scenario readScenario(const params::Node& tree, const std::string& source);

// Every field of the format with its doc, unit and range, as YAML (--print-defaults).
std::string scenarioFieldsYaml();

}  // namespace navbench::coach
