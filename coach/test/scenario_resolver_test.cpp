// The checks the declarations cannot express (scenario_resolver.cpp, scenario_obstacles.cpp):
// one hand-made case per kind of error, each naming the file, the line, the key and what
// is wrong; and the key-path lookup that finds the line.

#include "scenario_resolver.hpp"

#include <gtest/gtest.h>

#include <string>

namespace navbench::coach {
namespace {

const std::string kSwap = R"(format: navbench-scenario/1
name: swap
seed: 1
field: {division: B}
task_timeout_s: 5
robots:
  - {robot: blue 0, at: [0.0, 0.0]}
  - {robot: blue 1, at: [2.0, 2.0]}
  - {robot: yellow 0, at: [-2.0, -2.0]}
others: swap
measured:
  - robot: blue 0
    tasks:
      - {start: [0.0, 0.0], target: [1.0, 0.0]}
swaps:
  repeat: true
  schedule:
    - {after_s: 0.5, swap: [blue 1, yellow 0]}
)";

const std::string kMarking = R"(format: navbench-scenario/1
name: mark
seed: 1
field: {division: B}
robots:
  - {robot: blue 0, at: [-3.0, 1.5]}
  - {robot: blue 1, at: [-3.0, -1.5]}
  - {robot: yellow 0, at: [-2.5, 0.0]}
  - {robot: yellow 1, at: [-2.0, 1.0]}
others: marking
marking:
  defenders: [blue 0, blue 1]
  attackers: [yellow 0, yellow 1]
  waves:
    - [[-2.8, 0.5], [-2.5, -1.0]]
)";

std::string replacedIn(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  return text.replace(at, from.size(), to);
}

std::string errorOf(const std::string& text) {
  try {
    parseScenario(text, "test.yaml");
  } catch (const ScenarioError& error) {
    return error.what();
  }
  return "(no error)";
}

struct ErrorCase {
  const char* name;
  std::string text;
  std::string expected;  // the whole message, or its start when it ends in "..."
};

class ResolverErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ResolverErrors, NamesFileLineKeyAndProblem) {
  const std::string message = errorOf(GetParam().text);
  std::string expected = GetParam().expected;
  const bool prefix = expected.size() > 3 && expected.substr(expected.size() - 3) == "...";
  if (prefix) expected.resize(expected.size() - 3);
  if (prefix) {
    EXPECT_EQ(message.substr(0, expected.size()), expected) << message;
  } else {
    EXPECT_EQ(message, expected);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ResolverErrors,
    ::testing::Values(
        ErrorCase{"swap_loads", kSwap, "(no error)"},
        ErrorCase{"marking_loads", kMarking, "(no error)"},
        ErrorCase{"empty_name", replacedIn(kSwap, "name: swap", "name: \"\""),
                  "test.yaml:2: name: must not be empty"},
        ErrorCase{"ball_outside",
                  replacedIn(kSwap, "task_timeout_s: 5", "task_timeout_s: 5\nball: [5, 0]"),
                  "test.yaml:6: ball: (5, 0) is outside the field (division B: |x| <= 4.5, "
                  "|y| <= 3)"},
        ErrorCase{"id_out_of_range",
                  replacedIn(kSwap, "robot: yellow 0, at", "robot: yellow 11, at"),
                  "test.yaml:9: robots[2].robot: id 11 is out of range 0..10"},
        ErrorCase{"swap_without_swaps", kSwap.substr(0, kSwap.find("swaps:")),
                  "test.yaml:10: swaps: missing: others: swap needs a swaps section"},
        ErrorCase{
            "marking_without_marking",
            replacedIn(kSwap.substr(0, kSwap.find("swaps:")), "others: swap", "others: marking"),
            "test.yaml:10: marking: missing: others: marking needs a marking section"},
        ErrorCase{"measured_with_marking", kMarking + "measured:\n  - {robot: blue 0, tasks: []}\n",
                  "test.yaml:17: measured: not allowed with others: marking (the defenders are "
                  "the measured robots)"},
        ErrorCase{
            "measured_missing",
            replacedIn(kSwap.substr(0, kSwap.find("measured:")), "others: swap", "others: static"),
            "test.yaml:1: measured: missing (required unless others: marking)"},
        ErrorCase{"measured_twice",
                  replacedIn(kSwap, "swaps:", "  - robot: blue 0\n    tasks: []\nswaps:"),
                  "test.yaml:15: measured[1].robot: blue 0 is measured twice"},
        ErrorCase{"no_timeout", replacedIn(kSwap, "task_timeout_s: 5\n", ""),
                  "test.yaml:13: measured[0].tasks[0].timeout_s: missing (no task_timeout_s "
                  "default at the top level)"},
        ErrorCase{"no_task",
                  replacedIn(kSwap, "    tasks:\n      - {start: [0.0, 0.0], target: [1.0, 0.0]}\n",
                             "    tasks: []\n"),
                  "test.yaml:1: (top level): the scenario has no measured task"},
        ErrorCase{"change_target_in_defense_area",
                  replacedIn(kSwap, "target: [1.0, 0.0]}",
                             "target: [1.0, 0.0], changes: [{after_s: 0.1, target: [4.2, 0]}]}"),
                  "test.yaml:14: measured[0].tasks[0].changes[0].target: (4.2, 0) is inside the "
                  "yellow defense area..."},
        ErrorCase{"swap_with_itself", replacedIn(kSwap, "[blue 1, yellow 0]", "[blue 1, blue 1]"),
                  "test.yaml:18: swaps.schedule[0].swap: a robot cannot swap with itself"},
        ErrorCase{"swap_measured", replacedIn(kSwap, "[blue 1, yellow 0]", "[blue 1, blue 0]"),
                  "test.yaml:18: swaps.schedule[0].swap[1]: blue 0 is a measured robot, not an "
                  "obstacle"},
        ErrorCase{"swap_not_placed", replacedIn(kSwap, "[blue 1, yellow 0]", "[blue 3, yellow 0]"),
                  "test.yaml:18: swaps.schedule[0].swap[0]: blue 3 is not placed in robots"},
        ErrorCase{"swaps_empty",
                  replacedIn(kSwap, "  schedule:\n    - {after_s: 0.5, swap: [blue 1, yellow 0]}\n",
                             "  schedule: []\n"),
                  "test.yaml:17: swaps.schedule: must list at least one swap"},
        ErrorCase{"swaps_repeat_without_time", replacedIn(kSwap, "after_s: 0.5", "after_s: 0"),
                  "test.yaml:18: swaps.schedule: a repeating schedule needs some after_s > 0"},
        ErrorCase{"defender_not_blue",
                  replacedIn(kMarking, "[blue 0, blue 1]", "[blue 0, yellow 1]"),
                  "test.yaml:12: marking.defenders[1]: defenders must be blue robots"},
        ErrorCase{"attacker_not_yellow",
                  replacedIn(kMarking, "[yellow 0, yellow 1]", "[yellow 0, blue 1]"),
                  "test.yaml:13: marking.attackers[1]: attackers must be yellow robots"},
        ErrorCase{"robot_listed_twice",
                  replacedIn(kMarking, "[yellow 0, yellow 1]", "[yellow 0, yellow 0]"),
                  "test.yaml:13: marking.attackers[1]: yellow 0 is listed twice"},
        ErrorCase{"marking_robot_not_placed",
                  replacedIn(kMarking, "[yellow 0, yellow 1]", "[yellow 0, yellow 5]"),
                  "test.yaml:13: marking.attackers[1]: yellow 5 is not placed in robots"},
        ErrorCase{"no_defenders", replacedIn(kMarking, "[blue 0, blue 1]", "[]"),
                  "test.yaml:12: marking.defenders: must not be empty"},
        ErrorCase{"too_few_attackers", replacedIn(kMarking, "[yellow 0, yellow 1]", "[yellow 0]"),
                  "test.yaml:13: marking.attackers: needs at least as many attackers as "
                  "defenders (2)"},
        ErrorCase{
            "risk_zone_inverted",
            replacedIn(kMarking, "  waves:", "  risk_inner_m: 1.0\n  risk_outer_m: 0.5\n  waves:"),
            "test.yaml:12: marking.risk_outer_m: must be greater than risk_inner_m"},
        ErrorCase{"no_waves",
                  replacedIn(kMarking, "    - [[-2.8, 0.5], [-2.5, -1.0]]\n", "    []\n"),
                  "test.yaml:15: marking.waves: must list at least one wave"},
        ErrorCase{"wave_short",
                  replacedIn(kMarking, "[[-2.8, 0.5], [-2.5, -1.0]]", "[[-2.8, 0.5]]"),
                  "test.yaml:15: marking.waves[0]: expected one point per attacker (2), got 1"},
        ErrorCase{"wave_points_overlap", replacedIn(kMarking, "[-2.5, -1.0]]", "[-2.7, 0.5]]"),
                  "test.yaml:15: marking.waves[0][1]: (-2.7, 0.5) overlaps the point of attacker "
                  "0 (-2.8, 0.5)"},
        ErrorCase{"wave_point_outside", replacedIn(kMarking, "[-2.5, -1.0]]", "[-2.5, -3.5]]"),
                  "test.yaml:15: marking.waves[0][1]: (-2.5, -3.5) is outside the field..."}),
    [](const ::testing::TestParamInfo<ErrorCase>& info) { return std::string(info.param.name); });

TEST(ScenarioResolverTest, MarkingTimeoutDefaults) {
  EXPECT_DOUBLE_EQ(parseScenario(kMarking, "t").marking->task_timeout_s, 10.0);
  const std::string top = replacedIn(kMarking, "robots:", "task_timeout_s: 7\nrobots:");
  EXPECT_DOUBLE_EQ(parseScenario(top, "t").marking->task_timeout_s, 7.0);
  const std::string own = replacedIn(top, "  waves:", "  task_timeout_s: 3\n  waves:");
  EXPECT_DOUBLE_EQ(parseScenario(own, "t").marking->task_timeout_s, 3.0);
}

TEST(ScenarioResolverTest, SwapsBecomePairsInOrder) {
  const Scenario s = parseScenario(kSwap, "t");
  ASSERT_EQ(s.swaps.swaps.size(), 1u);
  EXPECT_DOUBLE_EQ(s.swaps.swaps[0].after_s, 0.5);
  EXPECT_EQ(s.swaps.swaps[0].a, (RobotKey{Team::kBlue, 1}));
  EXPECT_EQ(s.swaps.swaps[0].b, (RobotKey{Team::kYellow, 0}));
  EXPECT_TRUE(s.swaps.repeat);
}

TEST(NodeAtTest, FindsKeysAndItemsOrTheNearestEnclosingOne) {
  const params::Node tree =
      params::parseYaml("a:\n  b: [1, [2, 3]]\n  c:\n    - {d: 4}\n", "f.yaml");
  EXPECT_EQ(nodeAt(tree, "a.b").where, "f.yaml:2");
  EXPECT_EQ(nodeAt(tree, "a.b[1][0]").scalar, "2");
  EXPECT_EQ(nodeAt(tree, "a.c[0].d").scalar, "4");
  EXPECT_EQ(nodeAt(tree, "a.c[0].d").where, "f.yaml:4");
  EXPECT_EQ(&nodeAt(tree, "a.c[5].d"), tree.find("a")->find("c"));  // no item 5
  EXPECT_EQ(&nodeAt(tree, "x.y"), &tree);
  EXPECT_EQ(&nodeAt(tree, "(top level)"), &tree);
}

TEST(FormatForMessageTest, ShortNumbers) {
  EXPECT_EQ(formatForMessage(3.0), "3");
  EXPECT_EQ(formatForMessage(-0.25), "-0.25");
  EXPECT_EQ(formatForMessage(Vec2(-4.0, 0.5)), "(-4, 0.5)");
}

}  // namespace
}  // namespace navbench::coach
