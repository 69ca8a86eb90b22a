// The simulator's declared configuration (config.hpp): the checks World and VisionModel
// apply, the presets, and reading a parameter tree (what --params and --set feed).

#include "navbench/sim/config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "navbench/sim/vision.hpp"
#include "navbench/sim/world.hpp"

namespace navbench::sim {
namespace {

params::Node overrides(std::initializer_list<const char*> assignments) {
  params::Node tree;
  for (const char* assignment : assignments) params::applyOverride(tree, assignment);
  return tree;
}

std::string errorOf(const std::string& preset, std::initializer_list<const char*> assignments) {
  try {
    configureSim(preset, overrides(assignments));
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(WorldConfigTest, RejectsInconsistentValuesNamingTheField) {
  WorldConfig config;
  config.substeps_per_frame = 0;
  try {
    World world(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("substeps_per_frame"), std::string::npos);
  }
  config = WorldConfig{};
  config.robot_mass_kg = 0.0;
  EXPECT_THROW(World{config}, std::invalid_argument);
  config = WorldConfig{};
  config.limits.brake_mps2 = std::nan("");
  EXPECT_THROW(World{config}, std::invalid_argument);
  config = WorldConfig{};
  config.ball_wall_restitution = 1.5;
  EXPECT_THROW(World{config}, std::invalid_argument);
}

TEST(WorldConfigTest, ParsesDriveModelNames) {
  EXPECT_EQ(parseDriveModel("force"), DriveModel::kForceController);
  EXPECT_EQ(parseDriveModel("omni"), DriveModel::kOmniWheels);
  EXPECT_THROW(parseDriveModel("tank"), std::invalid_argument);
}

TEST(SimConfigTest, NoOverridesGiveThePresetAndTheInClassDefaults) {
  const SimConfig config = configureSim("realistic", params::Node{});
  EXPECT_EQ(params::configHash(config.world), params::configHash(WorldConfig{}));
  EXPECT_EQ(params::configHash(config.vision), params::configHash(realismPreset("realistic")));
  EXPECT_EQ(config.vision.name, "realistic");
}

TEST(SimConfigTest, AnOverrideChangesTheWorld) {
  const SimConfig config = configureSim("none", overrides({"world.actuation_delay_s=0.06"}));
  EXPECT_EQ(config.world.actuation_delay_s, 0.06);
  // The world applies a command 60 ms after it arrives: 3.6 frames, so it still brakes
  // after 3 frames and moves after 4 (at 3 m/s^2 from rest).
  World world(config.world);
  const RobotKey robot{Team::kBlue, 0};
  ASSERT_EQ(world.placeRobot(robot, Vec2(-2.0, 0.0), 0.0), PlaceStatus::kPlaced);
  RobotCommand command;
  command.robot = robot;
  command.velocity_mps = Vec2(1.0, 0.0);
  ASSERT_EQ(world.submitCommand(command), CommandStatus::kAccepted);
  for (int i = 0; i < 3; ++i) world.stepFrame();
  EXPECT_EQ(world.state().robots.at(0).velocity_mps.x(), 0.0);
  world.stepFrame();
  EXPECT_GT(world.state().robots.at(0).velocity_mps.x(), 0.0);
}

TEST(SimConfigTest, VisionOverridesApplyOnTopOfThePreset) {
  const SimConfig config = configureSim(
      "realistic", overrides({"vision.latency_s=0.05", "vision.robot_position_sigma_m=0.002"}));
  EXPECT_EQ(config.vision.latency_s, 0.05);
  EXPECT_EQ(config.vision.robot_position_sigma_m, 0.002);
  EXPECT_EQ(config.vision.robot_missing_probability, 0.02);  // still the preset's
  EXPECT_EQ(config.vision.processing_s, 0.010);
}

TEST(SimConfigTest, NestedSectionsAndChoicesAreReachable) {
  const SimConfig config = configureSim(
      "none", overrides({"world.limits.vmax_mps=2.5", "world.division=A", "world.drive=omni",
                         "world.omni.wheel_angles_deg=[45, 135, 225, 315]", "world.seed=7"}));
  EXPECT_EQ(config.world.limits.vmax_mps, 2.5);
  EXPECT_EQ(config.world.field.division, "A");
  EXPECT_EQ(config.world.field.max_robots_per_team, FieldGeometry::divisionA().max_robots_per_team);
  EXPECT_EQ(config.world.drive, DriveModel::kOmniWheels);
  EXPECT_EQ(config.world.omni.wheel_angles_deg[0], 45.0);
  EXPECT_EQ(config.world.seed, 7u);
}

// The issue-14 sweep sets these with --set; each must be a declared parameter.
TEST(SimConfigTest, TheSweepParametersAreDeclared) {
  const auto fields = params::describe(SimConfig{});
  for (const char* key :
       {"world.actuation_delay_s", "vision.latency_s", "vision.processing_s",
        "vision.robot_position_sigma_m", "vision.robot_angle_sigma_rad",
        "vision.ball_position_sigma_m", "vision.robot_missing_probability",
        "vision.ball_missing_probability", "world.substeps_per_frame", "world.limits.vmax_mps"}) {
    bool found = false;
    for (const auto& field : fields) found = found || field.path == key;
    EXPECT_TRUE(found) << key;
  }
}

TEST(SimConfigTest, ABadValueIsOneLineNamingTheOverrideAndTheKey) {
  EXPECT_EQ(errorOf("none", {"vision.latency_s=-0.01"}),
            "--set vision.latency_s=-0.01: vision.latency_s: must be >= 0 s, got -0.01");
  EXPECT_EQ(errorOf("none", {"world.actuation_delay_s=soon"}),
            "--set world.actuation_delay_s=soon: world.actuation_delay_s: expected a number, "
            "got 'soon'");
  EXPECT_EQ(errorOf("none", {"vision.robot_missing_probability=1.5"}),
            "--set vision.robot_missing_probability=1.5: vision.robot_missing_probability: "
            "must be in [0, 1], got 1.5");
  const std::string unknown = errorOf("none", {"world.actuation_delay=0.05"});
  EXPECT_EQ(
      unknown.rfind("--set world.actuation_delay=0.05: world.actuation_delay: unknown key", 0), 0u)
      << unknown;
  EXPECT_NE(unknown.find("actuation_delay_s"), std::string::npos) << unknown;
  EXPECT_EQ(unknown.find('\n'), std::string::npos);
}

TEST(SimConfigTest, ProcessingBeyondLatencyIsRefused) {
  const std::string error = errorOf("none", {"vision.processing_s=0.05"});
  EXPECT_NE(error.find("vision: processing_s (0.05 s) must not exceed latency_s (0.035 s)"),
            std::string::npos)
      << error;
  EXPECT_EQ(errorOf("none", {"vision.processing_s=0.05", "vision.latency_s=0.06"}), "(no error)");
}

TEST(SimConfigTest, AnUnknownPresetIsRefused) {
  EXPECT_THROW(configureSim("perfect", params::Node{}), std::invalid_argument);
}

TEST(SimConfigTest, PrintedDefaultsReadBackToTheSameConfiguration) {
  SimConfig changed = configureSim("realistic", overrides({"world.limits.brake_mps2=4.5"}));
  SimConfig read_back;
  params::read(read_back, params::parseYaml(params::defaultsYaml(changed), "defaults"));
  EXPECT_EQ(params::configHash(read_back), params::configHash(changed));
  EXPECT_NE(params::configHash(changed), params::configHash(configureSim("realistic", {})));
}

}  // namespace
}  // namespace navbench::sim
