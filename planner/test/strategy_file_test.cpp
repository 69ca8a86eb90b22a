#include "navbench/planner/strategy_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "navbench/planner/strategy_registry.hpp"

namespace navbench::planner {
namespace {

params::Node yaml(const std::string& text) { return params::parseYaml(text, "p.yaml"); }

TEST(StrategySection, SectionsPerStrategyOrOneBareSection) {
  const params::Node sections = yaml("tbb:\n  delay_margin: false\ntbbes:\n  delay_s: 0.07\n");
  const params::Node tbb = strategySection(sections, "tbb");
  ASSERT_TRUE(tbb.isMap());
  ASSERT_NE(tbb.find("delay_margin"), nullptr);
  EXPECT_EQ(tbb.find("delay_margin")->scalar, "false");
  EXPECT_EQ(tbb.find("delay_margin")->where, "p.yaml:2");
  // A strategy without a section: its defaults.
  const params::Node vg = strategySection(sections, "vg");
  EXPECT_TRUE(vg.isMap());
  EXPECT_TRUE(vg.fields.empty());
  // A bare section is the chosen strategy's, whichever it is.
  const params::Node bare = strategySection(yaml("delay_margin: false\n"), "tbb");
  EXPECT_EQ(bare.find("delay_margin")->scalar, "false");
  EXPECT_TRUE(strategySection(params::Node{}, "tbb").isNull());
}

TEST(StrategySection, MixedOrMalformedFilesAreErrorsWithTheirLine) {
  try {
    strategySection(yaml("tbb:\n  delay_margin: false\ntbx:\n  delay_s: 1\n"), "tbb");
    FAIL();
  } catch (const params::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("p.yaml:4"), std::string::npos) << what;
    EXPECT_NE(what.find("'tbx' is not a strategy name"), std::string::npos) << what;
  }
  EXPECT_THROW(strategySection(yaml("[1, 2]"), "tbb"), params::Error);
}

TEST(StrategySection, TheThesisTbbFileStillConfiguresTbb) {
  const params::Node file =
      params::loadYamlFile(std::string(NAVBENCH_PLANNER_PARAMS_DIR) + "/tbb_thesis.yaml");
  const params::Node section = strategySection(file, "tbb");
  EXPECT_NO_THROW(makeStrategy("tbb", section, 1));
  bool off = false;
  for (const auto& f : strategyParameters("tbb", section)) {
    if (f.path == "delay_margin") off = f.default_text == "false";
  }
  EXPECT_TRUE(off);
}

}  // namespace
}  // namespace navbench::planner
