// navbench-sim's command line: shorthands set their declared field, the order preset <
// --params < shorthands < --set, the help shows the declaration's default, and a bad
// value is one line naming the option and the key.

#include "sim_options.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "navbench/sim/config.hpp"

namespace navbench::simnode {
namespace {

struct Parsed {
  node::Args args{"navbench-sim", "test"};
  explicit Parsed(std::vector<std::string> words) {
    declareSimOptions(args);
    words.insert(words.begin(), "navbench-sim");
    std::vector<char*> argv;
    for (auto& word : words) argv.push_back(word.data());
    EXPECT_TRUE(args.parse(static_cast<int>(argv.size()), argv.data()));
  }
  sim::SimConfig config() const {
    return sim::configureSim(runSettings(args).realism_preset, simOverrides(args));
  }
};

std::string errorOf(const std::vector<std::string>& words) {
  try {
    Parsed parsed(words);
    parsed.config();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(SimOptionsTest, WithoutOptionsTheRealisticPresetAndTheDefaults) {
  const sim::SimConfig config = Parsed({}).config();
  EXPECT_EQ(params::configHash(config.world), params::configHash(sim::WorldConfig{}));
  EXPECT_EQ(params::configHash(config.vision), params::configHash(sim::realismPreset("realistic")));
}

TEST(SimOptionsTest, EachShorthandSetsItsDeclaredField) {
  const sim::SimConfig config =
      Parsed({"--vmax", "2.5", "--accel", "2", "--brake", "4", "--division", "A", "--seed", "9",
              "--actuation-delay-s", "0.05", "--substeps", "8", "--drive", "omni", "--realism",
              "none"})
          .config();
  EXPECT_EQ(config.world.limits.vmax_mps, 2.5);
  EXPECT_EQ(config.world.limits.accel_mps2, 2.0);
  EXPECT_EQ(config.world.limits.brake_mps2, 4.0);
  EXPECT_EQ(config.world.field.division, "A");
  EXPECT_EQ(config.world.seed, 9u);
  EXPECT_EQ(config.world.actuation_delay_s, 0.05);
  EXPECT_EQ(config.world.substeps_per_frame, 8);
  EXPECT_EQ(config.world.drive, sim::DriveModel::kOmniWheels);
  EXPECT_EQ(config.vision.robot_position_sigma_m, 0.0);
}

TEST(SimOptionsTest, HelpShowsTheDeclaredDefaultAndKey) {
  Parsed parsed({});
  const std::string help = parsed.args.help();
  EXPECT_NE(help.find("speed limit, m/s (sets world.limits.vmax_mps) (default: 3.0)"),
            std::string::npos)
      << help;
  EXPECT_NE(help.find("(sets world.actuation_delay_s) (default: 0.03)"), std::string::npos);
  EXPECT_NE(help.find("--print-defaults"), std::string::npos);
}

TEST(SimOptionsTest, PresetThenFileThenShorthandsThenSet) {
  const std::string path = ::testing::TempDir() + "sim_options_test_params.yaml";
  std::ofstream(path) << "world:\n  limits: {vmax_mps: 2.0, accel_mps2: 2.0}\n"
                         "vision:\n  latency_s: 0.04\n";
  const sim::SimConfig file_only = Parsed({"--params", path}).config();
  EXPECT_EQ(file_only.world.limits.vmax_mps, 2.0);
  EXPECT_EQ(file_only.vision.latency_s, 0.04);                 // the file beats the preset
  EXPECT_EQ(file_only.vision.robot_position_sigma_m, 0.0013);  // the rest is the preset's
  const sim::SimConfig all = Parsed({"--set", "world.limits.accel_mps2=1.5", "--accel", "2.5",
                                     "--params", path, "--vmax", "2.5"})
                                 .config();
  EXPECT_EQ(all.world.limits.vmax_mps, 2.5);    // the shorthand beats the file
  EXPECT_EQ(all.world.limits.accel_mps2, 1.5);  // --set beats the shorthand
  std::remove(path.c_str());
}

TEST(SimOptionsTest, ABadValueNamesTheOptionAndTheKey) {
  EXPECT_EQ(errorOf({"--vmax", "-1"}),
            "--vmax -1: world.limits.vmax_mps: must be in (0, 10] m/s, got -1");
  // beyond what a robot can do (common/physical_limits.hpp): refused, not clamped
  EXPECT_EQ(errorOf({"--vmax", "1e9"}),
            "--vmax 1e9: world.limits.vmax_mps: must be in (0, 10] m/s, got 1e9");
  EXPECT_EQ(errorOf({"--set", "world.limits.brake_mps2=300"}),
            "--set world.limits.brake_mps2=300: world.limits.brake_mps2: must be in (0, 20] "
            "m/s^2, got 300");
  EXPECT_EQ(errorOf({"--set", "vision.latency_s=fast"}),
            "--set vision.latency_s=fast: vision.latency_s: expected a number, got 'fast'");
  EXPECT_EQ(errorOf({"--drive", "tank"}),
            "--drive tank: world.drive: expected one of force, omni, got 'tank'");
  EXPECT_EQ(errorOf({"--realism", "perfect"}),
            "unknown realism preset 'perfect' (expected none or realistic)");
}

TEST(SimOptionsTest, RunSettings) {
  Parsed parsed({"--participants", "coach,planner-blue", "--deadline-ms", "250",
                 "--ready-timeout-s", "1.5", "--duration-s", "3", "--summary-json", "s.json"});
  const RunSettings run = runSettings(parsed.args);
  EXPECT_TRUE(run.lockstep);
  EXPECT_EQ(run.participants, (std::vector<std::string>{"coach", "planner-blue"}));
  EXPECT_EQ(run.deadline.count(), 250);
  EXPECT_EQ(run.ready_timeout.count(), 1500);
  EXPECT_EQ(run.duration_s, 3.0);
  EXPECT_EQ(run.summary_path, "s.json");
  EXPECT_EQ(run.realism_preset, "realistic");
  EXPECT_FALSE(runSettings(Parsed({"--realtime"}).args).lockstep);
  EXPECT_THROW(runSettings(Parsed({"--deadline-ms", "0"}).args), std::invalid_argument);
}

}  // namespace
}  // namespace navbench::simnode
