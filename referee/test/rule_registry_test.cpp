// The contract every rule must meet, run over every name in the registry.

#include "navbench/referee/rule_registry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "test_util.hpp"

namespace navbench::referee {
namespace {

using test::blue;
using test::facts;
using test::yellow;

constexpr GamePhase kPhases[] = {GamePhase::kHalt, GamePhase::kStop, GamePhase::kRunning};

// Everything wrong at once: a hard crash, a robot in its own area, one hugging the
// opponent's area, all fast.
std::vector<RobotObservation> provocative() {
  return {blue(1, test::atBlueAreaE(0.0), {0, 2}), blue(2, test::atYellowAreaE(-0.25), {2, 0}),
          yellow(3, test::atYellowAreaE(-0.25) + Vec2(0.15, 0), {-2, 0})};
}

// A quiet frame: robots standing apart, far from both areas.
std::vector<RobotObservation> quiet() {
  return {blue(1, {-1, 0}), blue(2, {0, 1}), yellow(1, {1, 0}), yellow(2, {0, -1})};
}

std::vector<GameEvent> runPhase(Rule& rule, GamePhase phase,
                                const std::vector<RobotObservation>& robots) {
  return test::run(
      rule, 0.0, 6.0, 30.0, [&](double) { return robots; }, phase, 0.0);
}

class RuleContract : public ::testing::TestWithParam<std::string> {};

TEST_P(RuleContract, NameMatchesTheRegistry) {
  EXPECT_EQ(makeRule(GetParam())->name(), GetParam());
}

TEST_P(RuleContract, IsActiveInSomePhase) {
  const auto rule = makeRule(GetParam());
  EXPECT_TRUE(std::any_of(std::begin(kPhases), std::end(kPhases),
                          [&](GamePhase p) { return rule->activeIn(p); }));
}

TEST_P(RuleContract, EmptyAndQuietFramesGiveNoEvents) {
  for (GamePhase phase : kPhases) {
    SCOPED_TRACE(gamePhaseName(phase));
    const auto rule = makeRule(GetParam());
    EXPECT_TRUE(runPhase(*rule, phase, {}).empty());
    EXPECT_TRUE(runPhase(*rule, phase, quiet()).empty());
  }
}

TEST_P(RuleContract, FindsSomethingInAProvocativeFrameWhereActive) {
  const auto rule = makeRule(GetParam());
  std::size_t found = 0;
  for (GamePhase phase : kPhases) {
    if (!rule->activeIn(phase)) continue;
    rule->reset();
    const auto events = runPhase(*rule, phase, provocative());
    found += events.size();
    for (const GameEvent& e : events) {
      EXPECT_TRUE(e.violator.has_value()) << describe(e);
      EXPECT_GE(e.time_s, 0.0);
      EXPECT_LE(e.time_s, 6.0 + 1e-9);
    }
  }
  EXPECT_GT(found, 0u);
}

TEST_P(RuleContract, ResetReplaysIdentically) {
  const auto rule = makeRule(GetParam());
  for (GamePhase phase : kPhases) {
    if (!rule->activeIn(phase)) continue;
    rule->reset();  // each phase's run starts again at t = 0
    const auto first = runPhase(*rule, phase, provocative());
    rule->reset();
    const auto second = runPhase(*rule, phase, provocative());
    ASSERT_EQ(first.size(), second.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ(describe(first[i]), describe(second[i]));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryRule, RuleContract, ::testing::ValuesIn(ruleNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

// A new rule is appended without touching this test: the five of the thesis keep their
// order, and every name is there once.
TEST(RuleRegistry, ListsTheRulesOnceInRunOrder) {
  const std::vector<std::string> thesis = {"bot_crash", "defense_area_invasion",
                                           "attacker_too_close_to_defense_area",
                                           "bot_too_fast_in_stop", "halt_motion"};
  const std::vector<std::string> names = ruleNames();
  ASSERT_GE(names.size(), thesis.size());
  EXPECT_TRUE(std::equal(thesis.begin(), thesis.end(), names.begin()));
  for (const std::string& name : names) {
    EXPECT_EQ(std::count(names.begin(), names.end(), name), 1) << name;
  }
}

TEST(RuleRegistry, UnknownNameThrowsNamingIt) {
  try {
    makeRule("bot_crush");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bot_crush"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("bot_crash"), std::string::npos) << "lists the known";
  }
  RulesConfig config;
  EXPECT_THROW(setRuleEnabled(config, "nope", false), std::invalid_argument);
}

std::vector<std::string> namesOf(const std::vector<std::unique_ptr<Rule>>& rules) {
  std::vector<std::string> names;
  for (const auto& rule : rules) names.emplace_back(rule->name());
  return names;
}

// The five rules of the thesis are on by default; a new rule may start off (so that it
// changes no study's results until switched on), so the rest is not pinned here.
TEST(RuleRegistry, RulesSwitchOnAndOffByName) {
  RulesConfig config;
  std::vector<std::string> enabled;
  for (const std::string& name : ruleNames()) {
    if (ruleEnabled(config, name)) enabled.push_back(name);
  }
  EXPECT_EQ(namesOf(makeEnabledRules(config)), enabled) << "the enabled ones, in registry order";
  for (const char* name :
       {"bot_crash", "defense_area_invasion", "attacker_too_close_to_defense_area",
        "bot_too_fast_in_stop", "halt_motion"}) {
    EXPECT_TRUE(ruleEnabled(config, name)) << name;
  }
  setRuleEnabled(config, "defense_area_invasion", false);
  EXPECT_FALSE(config.defense_area_invasion.enabled);
  EXPECT_FALSE(ruleEnabled(config, "defense_area_invasion"));
  EXPECT_TRUE(ruleEnabled(config, "bot_crash"));
  enabled.erase(std::find(enabled.begin(), enabled.end(), "defense_area_invasion"));
  EXPECT_EQ(namesOf(makeEnabledRules(config)), enabled);
}

TEST(RuleRegistry, ConfigIsPassedToTheRule) {
  RulesConfig config;
  config.halt_motion.speed_threshold_mps = 5.0;
  const auto rule = makeRule("halt_motion", config);
  EXPECT_TRUE(rule->update(facts(3.0, {blue(1, {0, 0}, {2, 0})}, GamePhase::kHalt, 0.0)).empty());
}

TEST(RuleRegistry, BadNumbersAreRejected) {
  RulesConfig config;
  config.bot_too_fast_in_stop.grace_s = -1.0;
  try {
    params::check(config, "rules");
    FAIL() << "no throw";
  } catch (const params::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bot_too_fast_in_stop.grace_s: must be >= 0 s, got -1"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(params::check(RulesConfig{}, "rules"));
}

// Each row of kRules is the section of its rule's name, in registry order.
TEST(RuleRegistry, EveryRuleIsASectionOfItsName) {
  std::vector<std::string> sections;
  for (const params::FieldInfo& field : params::describe(RulesConfig{})) {
    if (field.kind == "section") sections.push_back(field.path);
  }
  EXPECT_EQ(sections, ruleNames());
}

}  // namespace
}  // namespace navbench::referee
