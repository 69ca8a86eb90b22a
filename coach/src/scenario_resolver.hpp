#pragma once
// Turns a read ScenarioFile into the Scenario the coach plays, checking what the
// declarations cannot (scenarios/README.md, "What the loader rejects"): positions against
// the field and the defense areas, robots against each other, robot references, task
// chaining and defaults, the swap and marking sections against `others`, the referee
// schedule. Every error names the file, the line, the key path and what is wrong; the line
// comes from the parameter tree the file was read from. Private to navbench_coach; the
// robots, tasks and referee are in scenario_resolver.cpp, swaps and marking in
// scenario_obstacles.cpp.

#include <string>

#include "scenario_file.hpp"

namespace navbench::coach {

class ScenarioResolver {
 public:
  ScenarioResolver(const ScenarioFile& file, const params::Node& tree, std::string source);
  Scenario resolve();

 private:
  // Throws ScenarioError "WHERE: PATH: WHAT", WHERE being where the key `at` (default:
  // `path`), or the nearest enclosing key that exists, was written.
  [[noreturn]] void fail(const std::string& path, const std::string& what,
                         const std::string& at = "") const;
  bool present(const char* key) const { return tree_.find(key) != nullptr; }

  void resolveHeader();
  void resolvePlacement(const RobotPlacement& placement, const std::string& path);
  void checkOthers() const;
  void resolveMeasured();
  Task resolveTask(const TaskEntry& entry, const std::string& path, const Vec2& expected_start);
  void resolveSwaps();
  void resolveMarking();
  void checkMarkingRobots(const MarkingSection& m) const;
  void resolveWaves(MarkingSetup& setup) const;
  void resolveReferee();

  void inField(const std::string& path, const Vec2& p) const;
  void outsideDefenseAreas(const std::string& path, const Vec2& p) const;
  void placed(const std::string& path, const RobotKey& robot) const;
  void notMeasured(const std::string& path, const RobotKey& robot) const;
  Pose target(const std::string& path, const Pose& pose, bool avoid) const;

  const ScenarioFile& file_;
  const params::Node& tree_;
  std::string source_;
  Scenario s_;
};

/// A number as the messages print it ("0.5", "3", "-4").
std::string formatForMessage(double value);
/// "(x, y)".
std::string formatForMessage(const Vec2& p);
/// The node written at a key path ("measured[0].tasks[1].start", "marking.waves[1][0]"),
/// or the nearest enclosing one that exists (the root at worst).
const params::Node& nodeAt(const params::Node& root, const std::string& path);

}  // namespace navbench::coach
