#include "settings_options.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "navbench/node/param_options.hpp"

namespace navbench::referee_node {
namespace {

// The referee's options as navbench-referee declares them, parsed from `argv`.
node::Args parsed(std::vector<std::string> argv) {
  node::Args args("navbench-referee", "test");
  args.option("division", "B", "field division");
  declareSettingsOptions(args);
  argv.insert(argv.begin(), "navbench-referee");
  std::vector<char*> pointers;
  for (std::string& arg : argv) pointers.push_back(arg.data());
  EXPECT_TRUE(args.parse(static_cast<int>(pointers.size()), pointers.data()));
  return args;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SettingsOptions, NothingGivenIsTheDefaultsOnTheDivisionsField) {
  const referee::RefereeSettings s = settingsFromArgs(parsed({"--division", "A"}));
  EXPECT_EQ(s.referee.field.division, "A");
  EXPECT_EQ(params::configHash(s), params::configHash(referee::RefereeSettings{}));
}

TEST(SettingsOptions, ConfigIsParamsUnderItsOldNameAndSetComesAfterEither) {
  const std::string file = writeFile("ref.yaml", "rules:\n  bot_crash:\n    cooldown_s: 1\n");
  for (const char* option : {"--config", "--params"}) {
    SCOPED_TRACE(option);
    const referee::RefereeSettings s =
        settingsFromArgs(parsed({option, file, "--set", "rules.halt_motion.enabled=false", "--set",
                                 "rules.bot_crash.cooldown_s=0.5"}));
    EXPECT_DOUBLE_EQ(s.referee.rules.bot_crash.cooldown_s, 0.5);
    EXPECT_FALSE(s.referee.rules.halt_motion.enabled);
  }
  EXPECT_THROW(settingsFromArgs(parsed({"--config", file, "--params", file})),
               std::invalid_argument);
}

TEST(SettingsOptions, MistakesNameTheFileLineOrOverride) {
  const std::string file = writeFile("typo.yaml", "rules:\n  bot_crash:\n    crash_sped_mps: 1\n");
  try {
    settingsFromArgs(parsed({"--config", file}));
    FAIL() << "no throw";
  } catch (const params::Error& error) {
    const std::string expected = file + ":3: rules.bot_crash.crash_sped_mps: unknown key";
    EXPECT_EQ(std::string(error.what()).rfind(expected, 0), 0u) << error.what();
  }
  try {
    settingsFromArgs(parsed({"--set", "contact_distance_m=-1"}));
    FAIL() << "no throw";
  } catch (const params::Error& error) {
    EXPECT_STREQ(error.what(),
                 "--set contact_distance_m=-1: contact_distance_m: must be > 0 m, got -1");
  }
  EXPECT_THROW(settingsFromArgs(parsed({"--params", "/nonexistent.yaml"})), params::Error);
  EXPECT_THROW(settingsFromArgs(parsed({"--division", "C"})), std::invalid_argument);
}

// --print-defaults prints params::defaultsYaml of the settings in force; fed back as
// --params it gives the same settings, so the same PROCESS_STATUS config hash.
TEST(SettingsOptions, PrintedDefaultsReadBackToTheSameHash) {
  const node::Args args = parsed({"--set", "rules.bot_crash.cooldown_s=0.75", "--print-defaults"});
  EXPECT_TRUE(node::printDefaultsRequested(args));
  const referee::RefereeSettings shown = settingsFromArgs(args);
  const std::string file = writeFile("printed.yaml", params::defaultsYaml(shown));
  const referee::RefereeSettings back = settingsFromArgs(parsed({"--params", file}));
  EXPECT_EQ(params::configHash(back), params::configHash(shown));
  EXPECT_DOUBLE_EQ(back.referee.rules.bot_crash.cooldown_s, 0.75);
  EXPECT_NE(params::configHash(back), params::configHash(referee::RefereeSettings{}));
}

}  // namespace
}  // namespace navbench::referee_node
