// The loader is the schema authority: each error case names the line, the key and what is
// wrong, and nothing is half-loaded (a failed load throws; there is no partial Scenario).

#include "navbench/coach/scenario.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace navbench::coach {
namespace {

// A valid two-task scenario; tests replace one line to break it.
const std::string kValid = R"(format: navbench-scenario/1
name: tiny
seed: 7
field: {division: B}
realism: none
task_timeout_s: 12
ball: [0.0, 0.0]
robots:
  - {robot: blue 0, at: [-1.0, 0.0, 0.0]}
  - {robot: yellow 1, at: [1.0, 1.0, 3.14]}
others: static
measured:
  - robot: blue 0
    tasks:
      - {start: [-1.0, 0.0], target: [0.0, 0.5]}
      - start: [0.0, 0.5]
        target: [1.0, -1.0, 1.57]
        timeout_s: 4
        changes:
          - {after_s: 0.2, target: [2.0, -1.0]}
referee:
  - {at_s: 1.0, command: HALT}
  - {at_s: 2.0, command: START}
)";

std::string replacedIn(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  return text.replace(at, from.size(), to);
}

std::string replaced(const std::string& from, const std::string& to) {
  return replacedIn(kValid, from, to);
}

std::string errorOf(const std::string& text) {
  try {
    parseScenario(text, "test.yaml");
  } catch (const ScenarioError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(ScenarioLoad, ValidScenarioLoadsCompletely) {
  const Scenario s = parseScenario(kValid, "test.yaml");
  EXPECT_EQ(s.name, "tiny");
  EXPECT_EQ(s.seed, 7);
  EXPECT_EQ(s.realism, "none");
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[1].robot, (RobotKey{Team::kYellow, 1}));
  EXPECT_DOUBLE_EQ(s.robots[1].pose.theta_rad, 3.14);
  ASSERT_EQ(s.measured.size(), 1u);
  ASSERT_EQ(s.measured[0].tasks.size(), 2u);
  const Task& second = s.measured[0].tasks[1];
  EXPECT_DOUBLE_EQ(s.measured[0].tasks[0].timeout_s, 12.0);
  EXPECT_DOUBLE_EQ(second.timeout_s, 4.0);
  EXPECT_DOUBLE_EQ(second.target.theta_rad, 1.57);
  ASSERT_EQ(second.changes.size(), 1u);
  EXPECT_DOUBLE_EQ(second.changes[0].after_s, 0.2);
  EXPECT_DOUBLE_EQ(second.changes[0].target.position_m.x(), 2.0);
  ASSERT_EQ(s.referee.size(), 2u);
  EXPECT_EQ(s.referee[0].command, RefereeCommand::kHalt);
  EXPECT_EQ(s.taskCount(), 2);
}

struct ErrorCase {
  const char* name;
  std::string text;
  std::string expected;  // substring of the message, including file:line
};

class ScenarioErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ScenarioErrors, NamesFileLineKeyAndProblem) {
  const std::string message = errorOf(GetParam().text);
  EXPECT_NE(message.find(GetParam().expected), std::string::npos)
      << "message: " << message << "\nexpected to contain: " << GetParam().expected;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ScenarioErrors,
    ::testing::Values(
        ErrorCase{"unknown_top_key", replaced("seed: 7", "seed: 7\nsede: 8"),
                  "test.yaml:4: sede: unknown key"},
        ErrorCase{"unknown_task_key",
                  replaced("{start: [-1.0, 0.0], target: [0.0, 0.5]}",
                           "{start: [-1.0, 0.0], target: [0.0, 0.5], speed: 2}"),
                  "test.yaml:15: measured[0].tasks[0].speed: unknown key"},
        ErrorCase{"wrong_type_number", replaced("task_timeout_s: 12", "task_timeout_s: soon"),
                  "test.yaml:6: task_timeout_s: expected a number, got 'soon'"},
        ErrorCase{"wrong_type_list", replaced("target: [0.0, 0.5]}", "target: 0.5}"),
                  "test.yaml:15: measured[0].tasks[0].target: expected a position"},
        ErrorCase{"wrong_type_robot", replaced("robot: blue 0\n", "robot: purple 0\n"),
                  "test.yaml:13: measured[0].robot: unknown team"},
        ErrorCase{"missing_key", replaced("seed: 7\n", ""), "test.yaml:1: seed: missing"},
        ErrorCase{"target_outside_field", replaced("target: [0.0, 0.5]}", "target: [4.7, 0.5]}"),
                  "test.yaml:15: measured[0].tasks[0].target: (4.7, 0.5) is outside the field"},
        ErrorCase{"placement_outside_field", replaced("[1.0, 1.0, 3.14]", "[1.0, 3.2, 3.14]"),
                  "test.yaml:10: robots[1].at: (1, 3.2) is outside the field"},
        ErrorCase{"target_in_defense_area", replaced("target: [0.0, 0.5]}", "target: [-4.0, 0.5]}"),
                  "test.yaml:15: measured[0].tasks[0].target: (-4, 0.5) is inside the blue "
                  "defense area"},
        ErrorCase{"target_touching_defense_area",
                  replaced("target: [0.0, 0.5]}", "target: [3.45, 0.0]}"),
                  "is inside the yellow defense area (a robot there reaches 0.04 m into it)"},
        ErrorCase{"overlapping_robots", replaced("[1.0, 1.0, 3.14]", "[-0.9, 0.05, 3.14]"),
                  "test.yaml:10: robots[1].at: yellow 1 at (-0.9, 0.05) overlaps blue 0"},
        ErrorCase{"robot_placed_twice", replaced("robot: yellow 1", "robot: blue 0"),
                  "test.yaml:10: robots[1].robot: blue 0 is placed twice"},
        ErrorCase{"measured_not_placed",
                  replaced("robot: blue 0\n    tasks", "robot: blue 4\n    tasks"),
                  "test.yaml:13: measured[0].robot: blue 4 is not placed"},
        ErrorCase{"start_not_chained", replaced("start: [0.0, 0.5]", "start: [0.0, 0.6]"),
                  "test.yaml:16: measured[0].tasks[1].start: (0, 0.6) is not where the robot is"},
        ErrorCase{"negative_change_time", replaced("after_s: 0.2", "after_s: -0.2"),
                  "test.yaml:20: measured[0].tasks[1].changes[0].after_s: must be >= 0"},
        ErrorCase{"nan_value", replaced("after_s: 0.2", "after_s: .nan"),
                  "test.yaml:20: measured[0].tasks[1].changes[0].after_s: must be finite"},
        ErrorCase{"infinite_value", replaced("[1.0, -1.0, 1.57]", "[1.0, -1.0, .inf]"),
                  "test.yaml:17: measured[0].tasks[1].target: [2]: must be finite"},
        ErrorCase{"wrong_type_map", replaced("field: {division: B}", "field: B"),
                  "test.yaml:4: field: expected a map of key: value, got 'B'"},
        ErrorCase{"wrong_type_flag",
                  replaced("timeout_s: 4", "timeout_s: 4\n        avoid_defense_areas: maybe"),
                  "test.yaml:19: measured[0].tasks[1].avoid_defense_areas: expected true or false"},
        ErrorCase{
            "speed_no_robot_has",
            replaced("task_timeout_s: 12", "task_timeout_s: 12\nrobot_limits: {vmax_mps: 1e9}"),
            "test.yaml:7: robot_limits.vmax_mps: must be in (0, 10] m/s, got 1e9"},
        ErrorCase{
            "braking_no_robot_has",
            replaced("task_timeout_s: 12", "task_timeout_s: 12\nrobot_limits: {brake_mps2: 300}"),
            "test.yaml:7: robot_limits.brake_mps2: must be in (0, 20] m/s^2, got 300"},
        ErrorCase{"not_positive_timeout", replaced("timeout_s: 4", "timeout_s: 0"),
                  "test.yaml:18: measured[0].tasks[1].timeout_s: must be > 0 s, got 0"},
        ErrorCase{"completion_out_of_range",
                  replaced("{after_s: 0.2,", "{after_s: 0.2, completion: 1.5,"),
                  "test.yaml:20: measured[0].tasks[1].changes[0].completion: must be in [0, 1], "
                  "got 1.5"},
        ErrorCase{"unknown_realism", replaced("realism: none", "realism: foggy"),
                  "test.yaml:5: realism: unknown preset 'foggy' (expected none or realistic)"},
        ErrorCase{"not_a_map", "- just\n- a list\n",
                  "test.yaml:1: expected a map of key: value, got a list"},
        ErrorCase{"unknown_behaviour", replaced("others: static", "others: dancing"),
                  "test.yaml:11: others: expected one of static, swap, marking, got 'dancing'"},
        ErrorCase{"swaps_without_swap",
                  replaced("others: static", "others: static\nswaps: {schedule: []}"),
                  "swaps: only allowed with others: swap"},
        ErrorCase{"referee_out_of_order", replaced("at_s: 2.0", "at_s: 0.5"),
                  "test.yaml:23: referee[1].at_s: the schedule must be in time order"},
        ErrorCase{"referee_ends_in_halt", replaced("  - {at_s: 2.0, command: START}\n", ""),
                  "the schedule ends in HALT"},
        ErrorCase{"unknown_referee_command", replaced("command: START", "command: GO"),
                  "test.yaml:23: referee[1].command: expected one of HALT, STOP, START, got 'GO'"},
        ErrorCase{"bad_yaml", replaced("seed: 7", "seed: [7"), "test.yaml:"},
        ErrorCase{"bad_division", replaced("{division: B}", "{division: C}"),
                  "test.yaml:4: field.division: unknown field division 'C'"},
        ErrorCase{"format", replaced("navbench-scenario/1", "navbench-scenario/9"),
                  "test.yaml:1: format: unknown format"}),
    [](const ::testing::TestParamInfo<ErrorCase>& info) { return std::string(info.param.name); });

TEST(ScenarioLoad, TaskDefaultsComeFromTheTopLevel) {
  std::string text =
      replaced("task_timeout_s: 12", "task_timeout_s: 12\navoid_defense_areas: false");
  text = replacedIn(text, "target: [0.0, 0.5]}", "target: [-4.0, 0.5]}");
  text = replacedIn(text, "start: [0.0, 0.5]", "start: [-4.0, 0.5]");
  const Scenario s = parseScenario(text, "test.yaml");
  EXPECT_FALSE(s.measured[0].tasks[0].avoid_defense_areas);
  EXPECT_FALSE(s.measured[0].tasks[1].avoid_defense_areas);
  EXPECT_DOUBLE_EQ(s.measured[0].tasks[0].timeout_s, 12.0);
}

TEST(ScenarioLoad, OverridesChangeTheFilesFields) {
  const std::string path = ::testing::TempDir() + "scenario_test_overrides.yaml";
  std::ofstream(path) << kValid;
  params::Node overrides;
  params::applyOverride(overrides, "task_timeout_s=20");
  params::applyOverride(overrides, "robot_limits.vmax_mps=2.0");
  params::applyOverride(overrides, "realism=realistic");
  const Scenario s = loadScenario(path, overrides);
  EXPECT_DOUBLE_EQ(s.measured[0].tasks[0].timeout_s, 20.0);
  EXPECT_DOUBLE_EQ(s.measured[0].tasks[1].timeout_s, 4.0);  // the task's own value stays
  EXPECT_DOUBLE_EQ(s.limits.vmax_mps, 2.0);
  EXPECT_DOUBLE_EQ(s.limits.accel_mps2, 3.0);
  EXPECT_EQ(s.realism, "realistic");
  EXPECT_NE(s.config_hash, loadScenario(path).config_hash);
  params::Node bad;
  params::applyOverride(bad, "robot_limits.vmax_mps=-1");
  try {
    loadScenario(path, bad);
    FAIL() << "no error";
  } catch (const ScenarioError& error) {
    EXPECT_STREQ(
        error.what(),
        "--set robot_limits.vmax_mps=-1: robot_limits.vmax_mps: must be in (0, 10] m/s, got "
        "-1");
  }
  std::remove(path.c_str());
}

TEST(ScenarioLoad, FieldsYamlDocumentsTheFormatAndReadsBack) {
  const std::string yaml = scenarioFieldsYaml();
  for (const char* line :
       {"format: navbench-scenario/1  # exactly navbench-scenario/1 (required)",
        "task_timeout_s: null  # default timeout of every task [s]", "others: static  #",
        "  # robot: blue 0  # the robot, like blue 3 (required)",
        "    # start: [0.0, 0.0]  # where the robot is before the task",
        "  mark_distance_m: 0.3  #"}) {
    EXPECT_NE(yaml.find(line), std::string::npos) << line << "\n" << yaml;
  }
  // the printed defaults are valid YAML of the right shape: only the missing values fail
  EXPECT_NE(errorOf(yaml).find("name: must not be empty"), std::string::npos) << errorOf(yaml);
}

TEST(ScenarioLoad, DefenseAreaTargetAllowedWhenTheTaskSaysSo) {
  std::string text = replaced("{start: [-1.0, 0.0], target: [0.0, 0.5]}",
                              "{start: [-1.0, 0.0], target: [-4.0, 0.5], "
                              "avoid_defense_areas: false}");
  text = replacedIn(text, "start: [0.0, 0.5]", "start: [-4.0, 0.5]");
  const Scenario s = parseScenario(text, "test.yaml");
  EXPECT_FALSE(s.measured[0].tasks[0].avoid_defense_areas);
  EXPECT_TRUE(s.measured[0].tasks[1].avoid_defense_areas);
}

TEST(ScenarioLoad, EveryCommittedScenarioLoads) {
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(NAVBENCH_SCENARIO_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    Scenario s;
    EXPECT_NO_THROW(s = loadScenario(entry.path().string())) << entry.path();
    if (entry.path().parent_path().filename() == "thesis") {
      EXPECT_EQ(s.taskCount(), 100) << entry.path();
    }
  }
  EXPECT_GE(files, 15);
}

TEST(ScenarioLoad, MissingFileIsAClearError) {
  try {
    loadScenario("/nonexistent/dir/x.yaml");
    FAIL() << "no error";
  } catch (const ScenarioError& error) {
    EXPECT_STREQ(error.what(), "/nonexistent/dir/x.yaml: cannot read the file");
  }
}

TEST(ScenarioLoad, MarkingSection) {
  const std::string text = R"(format: navbench-scenario/1
name: mark
seed: 1
field: {division: B}
robots:
  - {robot: blue 0, at: [-3.0, 1.5]}
  - {robot: yellow 0, at: [-2.5, 0.0]}
others: marking
marking:
  defenders: [blue 0]
  attackers: [yellow 0]
  mark_distance_m: 0.25
  waves:
    - [[-2.8, 0.5]]
    - [[-4.0, 0.0]]
)";
  EXPECT_NE(errorOf(text).find("test.yaml:15: marking.waves[1][0]: (-4, 0) is inside the blue "
                               "defense area"),
            std::string::npos)
      << errorOf(text);
  const std::string ok = text.substr(0, text.find("    - [[-4.0"));
  const Scenario s = parseScenario(ok, "test.yaml");
  ASSERT_TRUE(s.marking.has_value());
  EXPECT_DOUBLE_EQ(s.marking->mark_distance_m, 0.25);
  EXPECT_EQ(s.taskCount(), 1);
  const std::string wrong_team = replacedIn(ok, "defenders: [blue 0]", "defenders: [yellow 0]");
  EXPECT_NE(errorOf(wrong_team).find("marking.defenders[0]: defenders must be blue robots"),
            std::string::npos)
      << errorOf(wrong_team);
}

}  // namespace
}  // namespace navbench::coach
