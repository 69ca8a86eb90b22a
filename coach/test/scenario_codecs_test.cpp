// The scenario format's value codecs: what each reads, how it writes back, what it refuses.

#include "navbench/coach/scenario_codecs.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace navbench::coach {
namespace {

params::Node yaml(const std::string& text) { return params::parseYaml(text, "t"); }

template <class T>
std::string errorOf(const params::Codec<T>& codec, const std::string& text) {
  try {
    codec.parse(yaml(text));
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(ScenarioCodecsTest, Position) {
  EXPECT_EQ(positionCodec().parse(yaml("[-1.5, 2]")), Vec2(-1.5, 2.0));
  EXPECT_EQ(positionCodec().format(Vec2(-1.5, 2.0)), "[-1.5, 2.0]");
  EXPECT_EQ(errorOf(positionCodec(), "[1, 2, 3]"), "expected a position [x, y], got a list");
  EXPECT_EQ(errorOf(positionCodec(), "3"), "expected a position [x, y], got '3'");
  EXPECT_EQ(errorOf(positionCodec(), "[1, x]"), "[1]: expected a number, got 'x'");
  EXPECT_EQ(errorOf(positionCodec(), "[.nan, 1]"), "[0]: must be finite, got .nan");
}

TEST(ScenarioCodecsTest, PoseWithAndWithoutTheta) {
  const Pose flat = poseCodec().parse(yaml("[1, 2]"));
  EXPECT_EQ(flat.position_m, Vec2(1.0, 2.0));
  EXPECT_EQ(flat.theta_rad, 0.0);
  const Pose turned = poseCodec().parse(yaml("[1, 2, 1.57]"));
  EXPECT_EQ(turned.theta_rad, 1.57);
  EXPECT_EQ(poseCodec().format(turned), "[1.0, 2.0, 1.57]");
  EXPECT_EQ(errorOf(poseCodec(), "[1]"), "expected a position [x, y] or [x, y, theta], got a list");
  EXPECT_EQ(errorOf(poseCodec(), "{x: 1}"),
            "expected a position [x, y] or [x, y, theta], got a map");
}

TEST(ScenarioCodecsTest, RobotReferences) {
  EXPECT_EQ(robotCodec().parse(yaml("yellow 7")), (RobotKey{Team::kYellow, 7}));
  EXPECT_EQ(robotCodec().format(RobotKey{Team::kBlue, 3}), "blue 3");
  EXPECT_EQ(errorOf(robotCodec(), "blue"), "'blue' is not a robot reference like 'blue 3'");
  EXPECT_EQ(errorOf(robotCodec(), "blue -1"), "'blue -1' is not a robot reference like 'blue 3'");
  EXPECT_EQ(errorOf(robotCodec(), "blue 1 2"), "'blue 1 2' is not a robot reference like 'blue 3'");
  EXPECT_EQ(errorOf(robotCodec(), "purple 0"), "unknown team 'purple' (expected blue or yellow)");
  EXPECT_EQ(errorOf(robotCodec(), "[blue 0]"), "expected a robot like 'blue 3', got a list");
}

TEST(ScenarioCodecsTest, RobotListsAndPairs) {
  const auto robots = robotListCodec().parse(yaml("[blue 0, yellow 2]"));
  ASSERT_EQ(robots.size(), 2u);
  EXPECT_EQ(robots[1], (RobotKey{Team::kYellow, 2}));
  EXPECT_EQ(robotListCodec().format(robots), "[blue 0, yellow 2]");
  EXPECT_EQ(robotListCodec().format({}), "[]");
  EXPECT_EQ(errorOf(robotListCodec(), "blue 0"), "expected a list of robots, got 'blue 0'");
  const auto pair = robotPairCodec().parse(yaml("[blue 2, yellow 4]"));
  EXPECT_EQ(pair.first, (RobotKey{Team::kBlue, 2}));
  EXPECT_EQ(pair.second, (RobotKey{Team::kYellow, 4}));
  EXPECT_EQ(robotPairCodec().format(pair), "[blue 2, yellow 4]");
  EXPECT_EQ(errorOf(robotPairCodec(), "[blue 2]"),
            "expected two robots, like [blue 1, yellow 2], got a list");
}

TEST(ScenarioCodecsTest, PointLists) {
  const auto waves = pointListsCodec().parse(yaml("[[[-2.8, 0.5], [-3, -1.4]], [[1, 1]]]"));
  ASSERT_EQ(waves.size(), 2u);
  ASSERT_EQ(waves[0].size(), 2u);
  EXPECT_EQ(waves[0][1], Vec2(-3.0, -1.4));
  EXPECT_EQ(pointListsCodec().format(waves), "[[[-2.8, 0.5], [-3.0, -1.4]], [[1.0, 1.0]]]");
  EXPECT_EQ(errorOf(pointListsCodec(), "[[1, 2]]"), "expected a position [x, y], got '1'");
  EXPECT_EQ(errorOf(pointListsCodec(), "[3]"), "expected a list of positions, got '3'");
}

TEST(ScenarioCodecsTest, OptionalValuesAndRealism) {
  EXPECT_EQ(optionalSecondsCodec().parse(yaml("2.5")), 2.5);
  EXPECT_FALSE(optionalSecondsCodec().parse(yaml("null")).has_value());
  EXPECT_EQ(optionalSecondsCodec().format(std::nullopt), "null");
  EXPECT_EQ(optionalSecondsCodec().format(12.0), "12.0");
  EXPECT_EQ(errorOf(optionalSecondsCodec(), "-1"), "must be > 0 s, got -1");
  EXPECT_EQ(optionalFlagCodec().parse(yaml("false")), false);
  EXPECT_FALSE(optionalFlagCodec().parse(yaml("~")).has_value());
  EXPECT_EQ(optionalFlagCodec().format(true), "true");
  EXPECT_EQ(realismCodec().parse(yaml("none")), "none");
  EXPECT_EQ(errorOf(realismCodec(), "foggy"),
            "unknown preset 'foggy' (expected none or realistic)");
}

}  // namespace
}  // namespace navbench::coach
