#include "scenario_resolver.hpp"

#include <set>
#include <sstream>

namespace navbench::coach {

std::string formatForMessage(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string formatForMessage(const Vec2& p) {
  return "(" + formatForMessage(p.x()) + ", " + formatForMessage(p.y()) + ")";
}

namespace {

std::string fmt(double value) { return formatForMessage(value); }
std::string fmt(const Vec2& p) { return formatForMessage(p); }

// One step of a key path: "tasks[1][0]" is the key "tasks", then items 1 and 0. Returns
// the deepest node reached (`node` itself when the key is missing) and whether the whole
// step was found.
std::pair<const params::Node*, bool> step(const params::Node& node, const std::string& segment) {
  const auto bracket = segment.find('[');
  const params::Node* at = &node;
  if (bracket != 0) {
    at = node.find(segment.substr(0, bracket));
    if (at == nullptr) return {&node, false};
  }
  for (std::size_t pos = bracket; pos != std::string::npos; pos = segment.find('[', pos + 1)) {
    const auto close = segment.find(']', pos);
    const std::size_t i = std::stoul(segment.substr(pos + 1, close - pos - 1));
    if (!at->isList() || i >= at->items.size()) return {at, false};
    at = &at->items[i];
  }
  return {at, true};
}

}  // namespace

const params::Node& nodeAt(const params::Node& root, const std::string& path) {
  const params::Node* at = &root;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const auto [next, found] = step(*at, path.substr(start, dot - start));
    at = next;
    if (!found || dot == std::string::npos) return *at;
    start = dot + 1;
  }
}

ScenarioResolver::ScenarioResolver(const ScenarioFile& file, const params::Node& tree,
                                   std::string source)
    : file_(file), tree_(tree), source_(std::move(source)) {}

void ScenarioResolver::fail(const std::string& path, const std::string& what,
                            const std::string& at) const {
  const std::string& where = nodeAt(tree_, at.empty() ? path : at).where;
  throw ScenarioError((where.empty() ? source_ : where) + ": " + path + ": " + what);
}

Scenario ScenarioResolver::resolve() {
  resolveHeader();
  for (std::size_t i = 0; i < file_.robots.size(); ++i) {
    resolvePlacement(file_.robots[i], "robots[" + std::to_string(i) + "]");
  }
  checkOthers();
  resolveMeasured();
  resolveSwaps();
  resolveMarking();
  resolveReferee();
  if (s_.taskCount() == 0) fail("(top level)", "the scenario has no measured task");
  return s_;
}

void ScenarioResolver::resolveHeader() {
  if (file_.format != kScenarioFormat) {
    fail("format",
         "unknown format '" + file_.format + "' (this coach reads " + kScenarioFormat + ")");
  }
  if (file_.name.empty()) fail("name", "must not be empty");
  s_.source = source_;
  s_.config_hash = params::configHash(file_);
  s_.name = file_.name;
  s_.description = file_.description;
  s_.seed = file_.seed;
  try {
    s_.field = FieldGeometry::byDivision(file_.field.division);
  } catch (const std::invalid_argument& error) {
    fail("field.division", error.what());
  }
  s_.realism = file_.realism;
  s_.limits = file_.robot_limits;
  s_.ball_m = file_.ball_m;
  inField("ball", s_.ball_m);
  s_.others = file_.others;
}

void ScenarioResolver::resolvePlacement(const RobotPlacement& placement, const std::string& path) {
  const FieldGeometry& f = s_.field;
  if (placement.robot.id >= f.max_robots_per_team) {
    fail(path + ".robot", "id " + std::to_string(placement.robot.id) + " is out of range 0.." +
                              std::to_string(f.max_robots_per_team - 1));
  }
  const Vec2& p = placement.pose.position_m;
  inField(path + ".at", p);
  for (std::size_t j = 0; j < s_.robots.size(); ++j) {
    const RobotPlacement& other = s_.robots[j];
    if (other.robot == placement.robot) {
      fail(path + ".robot", robotRefName(placement.robot) + " is placed twice (also robots[" +
                                std::to_string(j) + "])");
    }
    const double gap = (other.pose.position_m - p).norm();
    if (gap < 2.0 * f.robot_radius_m) {
      fail(path + ".at", robotRefName(placement.robot) + " at " + fmt(p) + " overlaps " +
                             robotRefName(other.robot) + " at " + fmt(other.pose.position_m) +
                             " (centres " + fmt(gap) + " m apart, need " +
                             fmt(2.0 * f.robot_radius_m) + ")");
    }
  }
  s_.robots.push_back(placement);
}

void ScenarioResolver::checkOthers() const {
  const bool swap = file_.others == OthersBehaviour::kSwap;
  const bool marking = file_.others == OthersBehaviour::kMarking;
  if (swap != present("swaps")) {
    fail("swaps",
         swap ? "missing: others: swap needs a swaps section" : "only allowed with others: swap",
         swap ? "others" : "swaps");
  }
  if (marking != present("marking")) {
    fail("marking",
         marking ? "missing: others: marking needs a marking section"
                 : "only allowed with others: marking",
         marking ? "others" : "marking");
  }
  if (marking && present("measured")) {
    fail("measured", "not allowed with others: marking (the defenders are the measured robots)");
  }
  if (!marking && !present("measured")) {
    fail("measured", "missing (required unless others: marking)");
  }
}

void ScenarioResolver::resolveMeasured() {
  std::set<RobotKey> seen;
  for (std::size_t i = 0; i < file_.measured.size(); ++i) {
    const MeasuredEntry& entry = file_.measured[i];
    const std::string path = "measured[" + std::to_string(i) + "]";
    if (!seen.insert(entry.robot).second) {
      fail(path + ".robot", robotRefName(entry.robot) + " is measured twice");
    }
    placed(path + ".robot", entry.robot);
    MeasuredRobot measured;
    measured.robot = entry.robot;
    Vec2 expected_start = s_.placementOf(entry.robot)->pose.position_m;
    for (std::size_t t = 0; t < entry.tasks.size(); ++t) {
      const std::string task_path = path + ".tasks[" + std::to_string(t) + "]";
      measured.tasks.push_back(resolveTask(entry.tasks[t], task_path, expected_start));
      const Task& task = measured.tasks.back();
      expected_start =
          task.changes.empty() ? task.target.position_m : task.changes.back().target.position_m;
    }
    s_.measured.push_back(std::move(measured));
  }
}

Task ScenarioResolver::resolveTask(const TaskEntry& entry, const std::string& path,
                                   const Vec2& expected_start) {
  Task task;
  task.start_m = entry.start_m;
  if ((task.start_m - expected_start).norm() > 1e-3) {
    fail(path + ".start", fmt(task.start_m) + " is not where the robot is before this task " +
                              fmt(expected_start) +
                              " (its placement or the previous task's last target)");
  }
  task.avoid_defense_areas = entry.avoid_defense_areas.value_or(file_.avoid_defense_areas);
  task.target = target(path + ".target", entry.target, task.avoid_defense_areas);
  for (std::size_t c = 0; c < entry.changes.size(); ++c) {
    TargetChange change = entry.changes[c];
    const std::string change_path = path + ".changes[" + std::to_string(c) + "].target";
    change.target = target(change_path, change.target, task.avoid_defense_areas);
    task.changes.push_back(change);
  }
  if (!entry.timeout_s && !file_.task_timeout_s) {
    fail(path + ".timeout_s", "missing (no task_timeout_s default at the top level)");
  }
  task.timeout_s = entry.timeout_s ? *entry.timeout_s : *file_.task_timeout_s;
  return task;
}

void ScenarioResolver::resolveReferee() {
  double last_s = 0.0;
  for (std::size_t i = 0; i < file_.referee.size(); ++i) {
    const RefereeEntry& entry = file_.referee[i];
    if (entry.at_s < last_s) {
      fail("referee[" + std::to_string(i) + "].at_s", "the schedule must be in time order");
    }
    last_s = entry.at_s;
    s_.referee.push_back(entry);
  }
  if (!s_.referee.empty() && s_.referee.back().command == RefereeCommand::kHalt) {
    fail("referee[" + std::to_string(s_.referee.size() - 1) + "]",
         "the schedule ends in HALT, so the remaining tasks could never run; add a START");
  }
}

void ScenarioResolver::inField(const std::string& path, const Vec2& p) const {
  const FieldGeometry& f = s_.field;
  if (!f.insideField(p)) {
    fail(path, fmt(p) + " is outside the field (division " + f.division +
                   ": |x| <= " + fmt(f.halfLength()) + ", |y| <= " + fmt(f.halfWidth()) + ")");
  }
}

// A robot centred at p must keep its body out of both defense areas.
void ScenarioResolver::outsideDefenseAreas(const std::string& path, const Vec2& p) const {
  const FieldGeometry& f = s_.field;
  for (Team team : {Team::kBlue, Team::kYellow}) {
    const double depth = f.defenseAreaSignedDistance(team, p) + f.robot_radius_m;
    if (depth > 0.0) {
      fail(path, fmt(p) + " is inside the " + teamName(team) +
                     " defense area (a robot there reaches " + fmt(depth) +
                     " m into it) and this task avoids defense areas");
    }
  }
}

void ScenarioResolver::placed(const std::string& path, const RobotKey& robot) const {
  if (s_.placementOf(robot) == nullptr) {
    fail(path, robotRefName(robot) + " is not placed in robots");
  }
}

void ScenarioResolver::notMeasured(const std::string& path, const RobotKey& robot) const {
  for (const auto& measured : s_.measured) {
    if (measured.robot == robot) {
      fail(path, robotRefName(robot) + " is a measured robot, not an obstacle");
    }
  }
}

Pose ScenarioResolver::target(const std::string& path, const Pose& pose, bool avoid) const {
  inField(path, pose.position_m);
  if (avoid) outsideDefenseAreas(path, pose.position_m);
  return pose;
}

}  // namespace navbench::coach
