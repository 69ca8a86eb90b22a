// navbench-coach's command line: --print-sim-args (parsed by the runner), the overrides
// of the scenario's fields, and --check.

#include "coach_cli.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace navbench::coachnode {
namespace {

const std::string kE2e = std::string(NAVBENCH_SCENARIO_DIR) + "/e2e/three_tasks.yaml";

struct Parsed {
  node::Args args{"navbench-coach", "test"};
  explicit Parsed(std::vector<std::string> words) {
    declareCoachOptions(args);
    words.insert(words.begin(), "navbench-coach");
    std::vector<char*> argv;
    for (auto& word : words) argv.push_back(word.data());
    EXPECT_TRUE(args.parse(static_cast<int>(argv.size()), argv.data()));
  }
};

TEST(CoachCliTest, SimArgsKeepTheirFormat) {
  const coach::Scenario s = scenarioFrom(Parsed({"--scenario", kE2e}).args);
  EXPECT_EQ(simArgs(s), "--division B --realism none --seed 3001 --vmax 3 --accel 3 --brake 3");
}

TEST(CoachCliTest, RealismParamsAndSetOverrideTheScenario) {
  const coach::Scenario s =
      scenarioFrom(Parsed({"--scenario", kE2e, "--realism", "realistic", "--set",
                           "robot_limits.vmax_mps=2.5", "--set", "task_timeout_s=30"})
                       .args);
  EXPECT_EQ(simArgs(s),
            "--division B --realism realistic --seed 3001 --vmax 2.5 --accel 3 "
            "--brake 3");
  // --set comes after --realism
  const coach::Scenario later = scenarioFrom(
      Parsed({"--scenario", kE2e, "--realism", "realistic", "--set", "realism=none"}).args);
  EXPECT_EQ(later.realism, "none");
}

TEST(CoachCliTest, BadOverridesAreOneLine) {
  try {
    scenarioFrom(Parsed({"--scenario", kE2e, "--realism", "foggy"}).args);
    FAIL() << "no error";
  } catch (const std::exception& error) {
    EXPECT_STREQ(error.what(),
                 "--realism foggy: realism: unknown preset 'foggy' (expected none or realistic)");
  }
  EXPECT_THROW(scenarioFrom(Parsed({}).args), std::invalid_argument);
}

TEST(CoachCliTest, CheckReportsEachFile) {
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(checkFiles({kE2e}, out, err), 0);
  EXPECT_EQ(out.str(), kE2e + ": ok: e2e_three_tasks, 3 tasks, others static\n");
  EXPECT_EQ(err.str(), "");
  std::ostringstream out2;
  std::ostringstream err2;
  EXPECT_EQ(checkFiles({kE2e, "/nonexistent.yaml"}, out2, err2), 1);
  EXPECT_EQ(err2.str(), "/nonexistent.yaml: cannot read the file\n");
  std::ostringstream none;
  EXPECT_EQ(checkFiles({}, none, none), 1);
}

}  // namespace
}  // namespace navbench::coachnode
