#pragma once
// The scenario file as it is written (scenarios/README.md, "The format"), declared once
// with the parameter mechanism. These are the parts that do not map 1:1 onto the Scenario
// the coach plays: defaults that come from another field (a task's timeout from
// task_timeout_s), sections whose presence depends on `others`, and different shapes (a
// swap pair). resolveScenario() checks what the declarations cannot and builds the
// Scenario. Private to navbench_coach.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "navbench/coach/scenario.hpp"

namespace navbench::coach {

inline constexpr const char* kScenarioFormat = "navbench-scenario/1";

struct FieldSection {
  std::string division;
  template <class V>
  void declare(V& v) {
    v.text("division", division, "SSL field division: A or B (common/field.hpp geometry)",
           params::kRequired);
  }
};

struct TaskEntry {
  Vec2 start_m = Vec2::Zero();
  Pose target;
  std::optional<double> timeout_s;
  std::optional<bool> avoid_defense_areas;
  std::vector<TargetChange> changes;

  template <class V>
  void declare(V& v) {
    v.value("start", start_m, positionCodec(),
            "where the robot is before the task: its placement, then the previous task's "
            "last target (checked to 1 mm)",
            params::kRequired);
    v.value("target", target, poseCodec(), "[x, y] or [x, y, theta]", params::kRequired);
    v.value("timeout_s", timeout_s, optionalSecondsCodec(), "overrides task_timeout_s [s]");
    v.value("avoid_defense_areas", avoid_defense_areas, optionalFlagCodec(),
            "overrides avoid_defense_areas");
    v.list("changes", changes, "target changes, by time");
  }
};

struct MeasuredEntry {
  RobotKey robot;
  std::vector<TaskEntry> tasks;
  template <class V>
  void declare(V& v) {
    v.value("robot", robot, robotCodec(), "a placed robot", params::kRequired);
    v.list("tasks", tasks, "its tasks, played in order", params::kRequired);
  }
};

struct SwapEntry {
  double after_s = 0.0;
  std::pair<RobotKey, RobotKey> swap;
  template <class V>
  void declare(V& v) {
    v.number("after_s", after_s, "s", params::atLeast(0.0), "since the previous swap",
             params::kRequired);
    v.value("swap", swap, robotPairCodec(), "two obstacle robots, like [blue 2, yellow 4]",
            params::kRequired);
  }
};

struct SwapsSection {
  bool repeat = true;
  std::vector<SwapEntry> schedule;
  template <class V>
  void declare(V& v) {
    v.flag("repeat", repeat, "start over when the list is used up");
    v.list("schedule", schedule, "the swaps, in order (at least one)", params::kRequired);
  }
};

struct MarkingSection {
  std::vector<RobotKey> defenders;
  std::vector<RobotKey> attackers;
  double mark_distance_m = 0.3;
  double risk_inner_m = 0.3;
  double risk_outer_m = 1.2;
  double retarget_threshold_m = 0.02;
  std::optional<double> task_timeout_s;
  std::vector<std::vector<Vec2>> waves;

  template <class V>
  void declare(V& v) {
    v.value("defenders", defenders, robotListCodec(), "the measured robots (blue)",
            params::kRequired);
    v.value("attackers", attackers, robotListCodec(),
            "the obstacle robots (yellow), at least as many as defenders", params::kRequired);
    v.number("mark_distance_m", mark_distance_m, "m", params::above(0.0),
             "from the attacker to its marking point, on the line to the blue goal centre");
    v.number("risk_inner_m", risk_inner_m, "m", params::atLeast(0.0),
             "the risk zone the generator drew the points from: inner distance from the "
             "defense area");
    v.number("risk_outer_m", risk_outer_m, "m", params::above(0.0),
             "outer distance (> risk_inner_m)");
    v.number("retarget_threshold_m", retarget_threshold_m, "m", params::atLeast(0.0),
             "a defender's target is re-sent when its marking point moved more than this");
    v.value("task_timeout_s", task_timeout_s, optionalSecondsCodec(),
            "a defender's task timeout [s] (default: task_timeout_s, else 10)");
    v.value("waves", waves, pointListsCodec(), "per wave, one point per attacker [[x, y], ...]",
            params::kRequired);
  }
};

struct ScenarioFile {
  std::string format = kScenarioFormat;
  std::string name;
  std::string description;
  long long seed = 0;
  FieldSection field;
  std::string realism = "realistic";
  RobotLimits robot_limits;
  std::optional<double> task_timeout_s;
  bool avoid_defense_areas = true;
  Vec2 ball_m = Vec2::Zero();
  std::vector<RobotPlacement> robots;
  OthersBehaviour others = OthersBehaviour::kStatic;
  std::vector<MeasuredEntry> measured;
  SwapsSection swaps;
  MarkingSection marking;
  std::vector<RefereeEntry> referee;

  template <class V>
  void declare(V& v) {
    v.text("format", format, "exactly navbench-scenario/1", params::kRequired);
    v.text("name", name, "copied into every TASK_EVENT", params::kRequired);
    v.text("description", description, "free text");
    v.integer("seed", seed, "", params::any(), "the generator's seed (and the sim's --seed)",
              params::kRequired);
    v.section("field", field, "the field", params::kRequired);
    v.value("realism", realism, realismCodec(), "vision preset sent to the simulator");
    v.section("robot_limits", robot_limits, "the robots' limits");
    v.value("task_timeout_s", task_timeout_s, optionalSecondsCodec(),
            "default timeout of every task [s]");
    v.flag("avoid_defense_areas", avoid_defense_areas, "default for every task");
    v.value("ball", ball_m, positionCodec(), "where the ball is placed [x, y]");
    v.list("robots", robots, "every robot on the field, both teams", params::kRequired);
    v.choice("others", others, othersBehaviourNames(), "what the robots that are not measured do",
             params::kRequired);
    v.list("measured", measured, "the measured robots and their tasks (not with marking)");
    v.section("swaps", swaps, "only with others: swap");
    v.section("marking", marking, "only with others: marking");
    v.list("referee", referee, "scripted referee commands");
  }
};

/// Checks what the declarations cannot express and builds the Scenario. `tree` is what
/// `file` was read from: it gives the file and line of each error and says which optional
/// sections are present. Throws ScenarioError ("FILE:LINE: KEY: WHAT").
Scenario resolveScenario(const ScenarioFile& file, const params::Node& tree,
                         const std::string& source);

}  // namespace navbench::coach
