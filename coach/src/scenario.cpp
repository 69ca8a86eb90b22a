#include "navbench/coach/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace navbench::coach {

const char* othersBehaviourName(OthersBehaviour behaviour) {
  switch (behaviour) {
    case OthersBehaviour::kStatic: return "static";
    case OthersBehaviour::kSwap: return "swap";
    case OthersBehaviour::kMarking: return "marking";
  }
  return "?";
}

const char* refereeCommandName(RefereeCommand command) {
  switch (command) {
    case RefereeCommand::kHalt: return "HALT";
    case RefereeCommand::kStop: return "STOP";
    case RefereeCommand::kStart: return "START";
  }
  return "?";
}

RobotKey parseRobotRef(const std::string& text) {
  std::istringstream in(text);
  std::string team;
  int id = -1;
  std::string rest;
  if (!(in >> team >> id) || (in >> rest) || id < 0) {
    throw std::invalid_argument("'" + text + "' is not a robot reference like 'blue 3'");
  }
  return RobotKey{parseTeam(team), id};
}

std::string robotRefName(const RobotKey& robot) {
  return std::string(teamName(robot.team)) + " " + std::to_string(robot.id);
}

int Scenario::taskCount() const {
  if (marking) return static_cast<int>(marking->waves.size() * marking->defenders.size());
  int count = 0;
  for (const auto& robot : measured) count += static_cast<int>(robot.tasks.size());
  return count;
}

const RobotPlacement* Scenario::placementOf(const RobotKey& robot) const {
  for (const auto& placement : robots) {
    if (placement.robot == robot) return &placement;
  }
  return nullptr;
}

namespace {

std::string fmt(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string fmt(const Vec2& p) { return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ")"; }

// Walks the YAML tree; every failure names the file, the line and the key path.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& what) const {
    std::string where = source_;
    if (node.IsDefined() && node.Mark().line >= 0) {
      where += ":" + std::to_string(node.Mark().line + 1);
    }
    throw ScenarioError(where + ": " + path + ": " + what);
  }

  // Checks that `node` is a map with only `allowed` keys and every `required` key.
  void map(const YAML::Node& node, const std::string& path, const std::set<std::string>& allowed,
           const std::set<std::string>& required = {}) const {
    if (!node.IsMap()) fail(node, path, "expected a map of keys, got " + kind(node));
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& name : allowed) list += (list.empty() ? "" : ", ") + name;
        fail(it->first, join(path, key), "unknown key (allowed here: " + list + ")");
      }
    }
    for (const auto& key : required) {
      if (!node[key]) fail(node, join(path, key), "missing (required)");
    }
  }

  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a number, got " + kind(node));
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, path, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(value)) fail(node, path, "must be finite, got " + node.Scalar());
    return value;
  }

  double positive(const YAML::Node& node, const std::string& path) const {
    const double value = number(node, path);
    if (value <= 0.0) fail(node, path, "must be > 0, got " + node.Scalar());
    return value;
  }

  double nonNegative(const YAML::Node& node, const std::string& path) const {
    const double value = number(node, path);
    if (value < 0.0) fail(node, path, "must be >= 0, got " + node.Scalar());
    return value;
  }

  long long integer(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected an integer, got " + kind(node));
    try {
      return node.as<long long>();
    } catch (const YAML::Exception&) {
      fail(node, path, "expected an integer, got '" + node.Scalar() + "'");
    }
  }

  std::string text(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a string, got " + kind(node));
    return node.Scalar();
  }

  bool boolean(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected true or false, got " + kind(node));
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(node, path, "expected true or false, got '" + node.Scalar() + "'");
    }
  }

  // Reads the optional `key` of `map` into `value` with `check` (positive, nonNegative...).
  template <class Check>
  void optional(const YAML::Node& map, const std::string& key, const std::string& path,
                double& value, Check check) const {
    if (map[key]) value = (this->*check)(map[key], join(path, key));
  }

  YAML::Node sequence(const YAML::Node& node, const std::string& path) const {
    if (!node.IsSequence()) fail(node, path, "expected a list, got " + kind(node));
    return node;
  }

  // [x, y] or [x, y, theta]
  Pose pose(const YAML::Node& node, const std::string& path, bool allow_theta = true) const {
    if (!node.IsSequence() || node.size() < 2 || node.size() > (allow_theta ? 3u : 2u)) {
      fail(node, path,
           std::string("expected a position [x, y]") + (allow_theta ? " or [x, y, theta]" : ""));
    }
    Pose pose;
    pose.position_m = Vec2(number(node[0], path + "[0]"), number(node[1], path + "[1]"));
    if (node.size() == 3) pose.theta_rad = number(node[2], path + "[2]");
    return pose;
  }

  RobotKey robot(const YAML::Node& node, const std::string& path) const {
    const std::string ref = text(node, path);
    try {
      return parseRobotRef(ref);
    } catch (const std::invalid_argument& error) {
      fail(node, path, error.what());
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

 private:
  static std::string kind(const YAML::Node& node) {
    switch (node.Type()) {
      case YAML::NodeType::Map: return "a map";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
      case YAML::NodeType::Null: return "nothing (null)";
      default: return "nothing";
    }
  }

  std::string source_;
};

class ScenarioParser {
 public:
  ScenarioParser(const YAML::Node& root, const std::string& source)
      : root_(root), r_(source) {
    scenario_.source = source;
  }

  Scenario parse() {
    r_.map(root_, "",
           {"format", "name", "description", "seed", "field", "realism", "robot_limits",
            "task_timeout_s", "avoid_defense_areas", "ball", "robots", "others", "measured",
            "swaps", "marking", "referee"},
           {"format", "name", "seed", "field", "robots", "others"});
    const std::string format = r_.text(root_["format"], "format");
    if (format != "navbench-scenario/1") {
      r_.fail(root_["format"], "format", "unknown format '" + format +
                                             "' (this coach reads navbench-scenario/1)");
    }
    scenario_.name = r_.text(root_["name"], "name");
    if (scenario_.name.empty()) r_.fail(root_["name"], "name", "must not be empty");
    if (root_["description"]) scenario_.description = r_.text(root_["description"], "description");
    scenario_.seed = r_.integer(root_["seed"], "seed");
    parseField();
    if (root_["realism"]) {
      scenario_.realism = r_.text(root_["realism"], "realism");
      if (scenario_.realism != "none" && scenario_.realism != "realistic") {
        r_.fail(root_["realism"], "realism",
                "unknown preset '" + scenario_.realism + "' (expected none or realistic)");
      }
    }
    parseLimits();
    if (root_["task_timeout_s"]) {
      default_timeout_s_ = r_.positive(root_["task_timeout_s"], "task_timeout_s");
    }
    if (root_["avoid_defense_areas"]) {
      default_avoid_ = r_.boolean(root_["avoid_defense_areas"], "avoid_defense_areas");
    }
    if (root_["ball"]) {
      scenario_.ball_m = r_.pose(root_["ball"], "ball", false).position_m;
      inField(root_["ball"], "ball", scenario_.ball_m);
    }
    parseRobots();
    parseOthers();
    parseMeasured();
    parseSwaps();
    parseMarking();
    parseReferee();
    if (scenario_.taskCount() == 0) {
      r_.fail(root_, "(top level)", "the scenario has no measured task");
    }
    return scenario_;
  }

 private:
  void parseField() {
    const YAML::Node& node = root_["field"];
    r_.map(node, "field", {"division"}, {"division"});
    const std::string division = r_.text(node["division"], "field.division");
    try {
      scenario_.field = FieldGeometry::byDivision(division);
    } catch (const std::invalid_argument& error) {
      r_.fail(node["division"], "field.division", error.what());
    }
  }

  void parseLimits() {
    if (!root_["robot_limits"]) return;
    const YAML::Node& node = root_["robot_limits"];
    r_.map(node, "robot_limits", {"vmax_mps", "accel_mps2", "brake_mps2"});
    RobotLimits& limits = scenario_.limits;
    r_.optional(node, "vmax_mps", "robot_limits", limits.vmax_mps, &Reader::positive);
    r_.optional(node, "accel_mps2", "robot_limits", limits.accel_mps2, &Reader::positive);
    r_.optional(node, "brake_mps2", "robot_limits", limits.brake_mps2, &Reader::positive);
  }

  void inField(const YAML::Node& node, const std::string& path, const Vec2& p) const {
    const FieldGeometry& f = scenario_.field;
    if (!f.insideField(p)) {
      r_.fail(node, path, fmt(p) + " is outside the field (division " + f.division + ": |x| <= " +
                              fmt(f.halfLength()) + ", |y| <= " + fmt(f.halfWidth()) + ")");
    }
  }

  // A robot centred at p must keep its body out of both defense areas.
  void outsideDefenseAreas(const YAML::Node& node, const std::string& path, const Vec2& p) const {
    const FieldGeometry& f = scenario_.field;
    for (Team team : {Team::kBlue, Team::kYellow}) {
      const double depth = f.defenseAreaSignedDistance(team, p) + f.robot_radius_m;
      if (depth > 0.0) {
        r_.fail(node, path, fmt(p) + " is inside the " + teamName(team) +
                                " defense area (a robot there reaches " + fmt(depth) +
                                " m into it) and this task avoids defense areas");
      }
    }
  }

  void parseRobots() {
    const YAML::Node list = r_.sequence(root_["robots"], "robots");
    const FieldGeometry& f = scenario_.field;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = Reader::index("robots", i);
      const YAML::Node& node = list[i];
      r_.map(node, path, {"robot", "at"}, {"robot", "at"});
      RobotPlacement placement;
      placement.robot = r_.robot(node["robot"], path + ".robot");
      if (placement.robot.id >= f.max_robots_per_team) {
        r_.fail(node["robot"], path + ".robot",
                "id " + std::to_string(placement.robot.id) + " is out of range 0.." +
                    std::to_string(f.max_robots_per_team - 1));
      }
      placement.pose = r_.pose(node["at"], path + ".at");
      inField(node["at"], path + ".at", placement.pose.position_m);
      for (std::size_t j = 0; j < scenario_.robots.size(); ++j) {
        const RobotPlacement& other = scenario_.robots[j];
        if (other.robot == placement.robot) {
          r_.fail(node["robot"], path + ".robot",
                  robotRefName(placement.robot) + " is placed twice (also robots[" +
                      std::to_string(j) + "])");
        }
        const double gap = (other.pose.position_m - placement.pose.position_m).norm();
        if (gap < 2.0 * f.robot_radius_m) {
          r_.fail(node["at"], path + ".at",
                  robotRefName(placement.robot) + " at " + fmt(placement.pose.position_m) +
                      " overlaps " + robotRefName(other.robot) + " at " +
                      fmt(other.pose.position_m) + " (centres " + fmt(gap) + " m apart, need " +
                      fmt(2.0 * f.robot_radius_m) + ")");
        }
      }
      scenario_.robots.push_back(placement);
    }
  }

  void parseOthers() {
    const std::string others = r_.text(root_["others"], "others");
    if (others == "static") {
      scenario_.others = OthersBehaviour::kStatic;
    } else if (others == "swap") {
      scenario_.others = OthersBehaviour::kSwap;
    } else if (others == "marking") {
      scenario_.others = OthersBehaviour::kMarking;
    } else {
      r_.fail(root_["others"], "others",
              "unknown behaviour '" + others + "' (expected static, swap or marking)");
    }
    const bool swap = scenario_.others == OthersBehaviour::kSwap;
    const bool marking = scenario_.others == OthersBehaviour::kMarking;
    if (swap != static_cast<bool>(root_["swaps"])) {
      r_.fail(swap ? root_["others"] : root_["swaps"], "swaps",
              swap ? "missing: others: swap needs a swaps section"
                   : "only allowed with others: swap");
    }
    if (marking != static_cast<bool>(root_["marking"])) {
      r_.fail(marking ? root_["others"] : root_["marking"], "marking",
              marking ? "missing: others: marking needs a marking section"
                      : "only allowed with others: marking");
    }
    if (marking && root_["measured"]) {
      r_.fail(root_["measured"], "measured",
              "not allowed with others: marking (the defenders are the measured robots)");
    }
    if (!marking && !root_["measured"]) {
      r_.fail(root_, "measured", "missing (required unless others: marking)");
    }
  }

  const RobotPlacement& placed(const YAML::Node& node, const std::string& path,
                               const RobotKey& robot) const {
    const RobotPlacement* placement = scenario_.placementOf(robot);
    if (placement == nullptr) {
      r_.fail(node, path, robotRefName(robot) + " is not placed in robots");
    }
    return *placement;
  }

  void parseMeasured() {
    if (!root_["measured"]) return;
    const YAML::Node list = r_.sequence(root_["measured"], "measured");
    std::set<RobotKey> seen;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = Reader::index("measured", i);
      const YAML::Node& node = list[i];
      r_.map(node, path, {"robot", "tasks"}, {"robot", "tasks"});
      MeasuredRobot measured;
      measured.robot = r_.robot(node["robot"], path + ".robot");
      if (!seen.insert(measured.robot).second) {
        r_.fail(node["robot"], path + ".robot",
                robotRefName(measured.robot) + " is measured twice");
      }
      Vec2 expected_start =
          placed(node["robot"], path + ".robot", measured.robot).pose.position_m;
      const YAML::Node tasks = r_.sequence(node["tasks"], path + ".tasks");
      for (std::size_t t = 0; t < tasks.size(); ++t) {
        measured.tasks.push_back(
            parseTask(tasks[t], Reader::index(path + ".tasks", t), expected_start));
        const Task& task = measured.tasks.back();
        expected_start = task.changes.empty() ? task.target.position_m
                                              : task.changes.back().target.position_m;
      }
      scenario_.measured.push_back(std::move(measured));
    }
  }

  Task parseTask(const YAML::Node& node, const std::string& path, const Vec2& expected_start) {
    r_.map(node, path, {"start", "target", "changes", "timeout_s", "avoid_defense_areas"},
           {"start", "target"});
    Task task;
    task.timeout_s = default_timeout_s_;
    task.avoid_defense_areas = default_avoid_;
    task.start_m = r_.pose(node["start"], path + ".start", false).position_m;
    if ((task.start_m - expected_start).norm() > 1e-3) {
      r_.fail(node["start"], path + ".start",
              fmt(task.start_m) + " is not where the robot is before this task " +
                  fmt(expected_start) + " (its placement or the previous task's last target)");
    }
    if (node["timeout_s"]) task.timeout_s = r_.positive(node["timeout_s"], path + ".timeout_s");
    if (node["avoid_defense_areas"]) {
      task.avoid_defense_areas =
          r_.boolean(node["avoid_defense_areas"], path + ".avoid_defense_areas");
    }
    task.target = target(node["target"], path + ".target", task.avoid_defense_areas);
    if (node["changes"]) {
      const YAML::Node changes = r_.sequence(node["changes"], path + ".changes");
      for (std::size_t c = 0; c < changes.size(); ++c) {
        const std::string cpath = Reader::index(path + ".changes", c);
        r_.map(changes[c], cpath, {"after_s", "completion", "target"}, {"after_s", "target"});
        TargetChange change;
        change.after_s = r_.nonNegative(changes[c]["after_s"], cpath + ".after_s");
        if (changes[c]["completion"]) {
          // informational: the completion rate the generator assumed for this change
          const double completion = r_.number(changes[c]["completion"], cpath + ".completion");
          if (completion < 0.0 || completion > 1.0) {
            r_.fail(changes[c]["completion"], cpath + ".completion",
                    "must be between 0 and 1, got " + changes[c]["completion"].Scalar());
          }
        }
        change.target = target(changes[c]["target"], cpath + ".target", task.avoid_defense_areas);
        task.changes.push_back(change);
      }
    }
    if (default_timeout_s_ <= 0.0 && !node["timeout_s"]) {
      r_.fail(node, path + ".timeout_s", "missing (no task_timeout_s default at the top level)");
    }
    return task;
  }

  Pose target(const YAML::Node& node, const std::string& path, bool avoid) const {
    const Pose pose = r_.pose(node, path);
    inField(node, path, pose.position_m);
    if (avoid) outsideDefenseAreas(node, path, pose.position_m);
    return pose;
  }

  void notMeasured(const YAML::Node& node, const std::string& path, const RobotKey& robot) const {
    for (const auto& measured : scenario_.measured) {
      if (measured.robot == robot) {
        r_.fail(node, path, robotRefName(robot) + " is a measured robot, not an obstacle");
      }
    }
  }

  void parseSwaps() {
    if (!root_["swaps"]) return;
    const YAML::Node& node = root_["swaps"];
    r_.map(node, "swaps", {"repeat", "schedule"}, {"schedule"});
    if (node["repeat"]) scenario_.swaps.repeat = r_.boolean(node["repeat"], "swaps.repeat");
    const YAML::Node list = r_.sequence(node["schedule"], "swaps.schedule");
    if (list.size() == 0) r_.fail(list, "swaps.schedule", "must list at least one swap");
    double total_s = 0.0;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = Reader::index("swaps.schedule", i);
      r_.map(list[i], path, {"after_s", "swap"}, {"after_s", "swap"});
      Swap swap;
      swap.after_s = r_.nonNegative(list[i]["after_s"], path + ".after_s");
      total_s += swap.after_s;
      const YAML::Node& pair = list[i]["swap"];
      if (!pair.IsSequence() || pair.size() != 2) {
        r_.fail(pair, path + ".swap", "expected two robots, like [blue 1, yellow 2]");
      }
      swap.a = r_.robot(pair[0], path + ".swap[0]");
      swap.b = r_.robot(pair[1], path + ".swap[1]");
      if (swap.a == swap.b) r_.fail(pair, path + ".swap", "a robot cannot swap with itself");
      for (int k = 0; k < 2; ++k) {
        const RobotKey& robot = k == 0 ? swap.a : swap.b;
        placed(pair[k], Reader::index(path + ".swap", k), robot);
        notMeasured(pair[k], Reader::index(path + ".swap", k), robot);
      }
      scenario_.swaps.swaps.push_back(swap);
    }
    if (scenario_.swaps.repeat && total_s <= 0.0) {
      r_.fail(list, "swaps.schedule", "a repeating schedule needs some after_s > 0");
    }
  }

  void parseMarking() {
    if (!root_["marking"]) return;
    const YAML::Node& node = root_["marking"];
    r_.map(node, "marking",
           {"defenders", "attackers", "mark_distance_m", "risk_inner_m", "risk_outer_m",
            "retarget_threshold_m", "task_timeout_s", "waves"},
           {"defenders", "attackers", "waves"});
    MarkingSetup m;
    std::set<RobotKey> seen;
    for (const char* role : {"defenders", "attackers"}) {
      const YAML::Node list = r_.sequence(node[role], std::string("marking.") + role);
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = Reader::index(std::string("marking.") + role, i);
        const RobotKey robot = r_.robot(list[i], path);
        placed(list[i], path, robot);
        const Team want = std::string(role) == "defenders" ? Team::kBlue : Team::kYellow;
        if (robot.team != want) {
          r_.fail(list[i], path, std::string(role) + " must be " + teamName(want) + " robots");
        }
        if (!seen.insert(robot).second) {
          r_.fail(list[i], path, robotRefName(robot) + " is listed twice");
        }
        (std::string(role) == "defenders" ? m.defenders : m.attackers).push_back(robot);
      }
    }
    if (m.defenders.empty()) r_.fail(node["defenders"], "marking.defenders", "must not be empty");
    if (m.attackers.size() < m.defenders.size()) {
      r_.fail(node["attackers"], "marking.attackers",
              "needs at least as many attackers as defenders (" +
                  std::to_string(m.defenders.size()) + ")");
    }
    r_.optional(node, "mark_distance_m", "marking", m.mark_distance_m, &Reader::positive);
    r_.optional(node, "risk_inner_m", "marking", m.risk_inner_m, &Reader::nonNegative);
    r_.optional(node, "risk_outer_m", "marking", m.risk_outer_m, &Reader::positive);
    if (m.risk_outer_m <= m.risk_inner_m) {
      r_.fail(node, "marking.risk_outer_m", "must be greater than risk_inner_m");
    }
    r_.optional(node, "retarget_threshold_m", "marking", m.retarget_threshold_m,
                &Reader::nonNegative);
    m.task_timeout_s = default_timeout_s_ > 0.0 ? default_timeout_s_ : m.task_timeout_s;
    r_.optional(node, "task_timeout_s", "marking", m.task_timeout_s, &Reader::positive);
    const YAML::Node waves = r_.sequence(node["waves"], "marking.waves");
    if (waves.size() == 0) r_.fail(waves, "marking.waves", "must list at least one wave");
    const FieldGeometry& f = scenario_.field;
    for (std::size_t w = 0; w < waves.size(); ++w) {
      const std::string path = Reader::index("marking.waves", w);
      const YAML::Node points = r_.sequence(waves[w], path);
      if (points.size() != m.attackers.size()) {
        r_.fail(points, path, "expected one point per attacker (" +
                                  std::to_string(m.attackers.size()) + "), got " +
                                  std::to_string(points.size()));
      }
      std::vector<Vec2> wave;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const std::string ppath = Reader::index(path, i);
        const Vec2 p = r_.pose(points[i], ppath, false).position_m;
        inField(points[i], ppath, p);
        outsideDefenseAreas(points[i], ppath, p);
        for (std::size_t j = 0; j < wave.size(); ++j) {
          if ((wave[j] - p).norm() < 2.0 * f.robot_radius_m) {
            r_.fail(points[i], ppath, fmt(p) + " overlaps the point of attacker " +
                                          std::to_string(j) + " " + fmt(wave[j]));
          }
        }
        wave.push_back(p);
      }
      m.waves.push_back(wave);
    }
    scenario_.marking = m;
  }

  void parseReferee() {
    if (!root_["referee"]) return;
    const YAML::Node list = r_.sequence(root_["referee"], "referee");
    double last_s = 0.0;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = Reader::index("referee", i);
      r_.map(list[i], path, {"at_s", "command"}, {"at_s", "command"});
      RefereeEntry entry;
      entry.at_s = r_.nonNegative(list[i]["at_s"], path + ".at_s");
      if (entry.at_s < last_s) {
        r_.fail(list[i]["at_s"], path + ".at_s", "the schedule must be in time order");
      }
      last_s = entry.at_s;
      const std::string command = r_.text(list[i]["command"], path + ".command");
      if (command == "HALT") {
        entry.command = RefereeCommand::kHalt;
      } else if (command == "STOP") {
        entry.command = RefereeCommand::kStop;
      } else if (command == "START") {
        entry.command = RefereeCommand::kStart;
      } else {
        r_.fail(list[i]["command"], path + ".command",
                "unknown command '" + command + "' (expected HALT, STOP or START)");
      }
      scenario_.referee.push_back(entry);
    }
    if (!scenario_.referee.empty() && scenario_.referee.back().command == RefereeCommand::kHalt) {
      r_.fail(list[list.size() - 1], Reader::index("referee", list.size() - 1),
              "the schedule ends in HALT, so the remaining tasks could never run; add a START");
    }
  }

  const YAML::Node& root_;
  Reader r_;
  Scenario scenario_;
  double default_timeout_s_ = 0.0;
  bool default_avoid_ = true;
};

}  // namespace

Scenario parseScenario(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw ScenarioError(source + ":" + std::to_string(error.mark.line + 1) +
                        ": not valid YAML: " + error.msg);
  }
  if (!root.IsMap()) throw ScenarioError(source + ": expected a YAML map at the top level");
  try {
    return ScenarioParser(root, source).parse();
  } catch (const YAML::Exception& error) {
    // A safety net: the parser checks types before it converts, so this means a check
    // is missing; it still must not crash or half-load.
    throw ScenarioError(source + ":" + std::to_string(error.mark.line + 1) + ": " + error.msg);
  }
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot read the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseScenario(buffer.str(), path);
}

}  // namespace navbench::coach
