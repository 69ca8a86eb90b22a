#include "navbench/referee/config_file.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace navbench::referee {
namespace {

RefereeSettings parse(const std::string& text, const FieldGeometry& field = FieldGeometry{}) {
  return readRefereeSettings(params::parseYaml(text, "my.yaml"), field);
}

std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const params::Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(ConfigFile, NoTreeGivesTheDefaults) {
  const RefereeSettings s = readRefereeSettings(params::Node{});
  EXPECT_DOUBLE_EQ(s.referee.contact_distance_m, kContactDistance_m);
  EXPECT_TRUE(s.referee.rules.bot_crash.enabled);
  EXPECT_DOUBLE_EQ(s.referee.rules.bot_crash.crash_speed_mps, 1.5);
  EXPECT_FALSE(s.referee.rules.defense_area_invasion.keeper_id_blue.has_value());
  EXPECT_EQ(s.referee.reducer.fouls_per_yellow_card, 3);
  EXPECT_DOUBLE_EQ(s.vision_filter.acceleration_sigma_mps2, 10.0);
  EXPECT_EQ(params::configHash(s), params::configHash(parse("")));
}

// The file format of the configs written before the parameter mechanism: same keys, same
// nesting, flow or block style.
TEST(ConfigFile, EveryKindOfKeyIsRead) {
  const RefereeSettings s = parse(R"(
contact_distance_m: 0.2
initial_phase: HALT
reducer: {fouls_per_yellow_card: 4, invasion_is_foul: true}
rules:
  bot_crash: {crash_speed_mps: 1.2, include_same_team: false}
  defense_area_invasion: {areas: own, keeper_id_blue: 0, keeper_id_yellow: ~, tolerance_m: 0.02}
  halt_motion: {enabled: false}
vision_filter: {acceleration_sigma_mps2: 20}
)",
                                  FieldGeometry::divisionA());
  const RefereeConfig& c = s.referee;
  EXPECT_EQ(c.field.division, "A");
  EXPECT_DOUBLE_EQ(c.contact_distance_m, 0.2);
  EXPECT_EQ(c.initial_phase, GamePhase::kHalt);
  EXPECT_EQ(c.reducer.fouls_per_yellow_card, 4);
  EXPECT_TRUE(c.reducer.invasion_is_foul);
  EXPECT_DOUBLE_EQ(c.rules.bot_crash.crash_speed_mps, 1.2);
  EXPECT_FALSE(c.rules.bot_crash.include_same_team);
  EXPECT_EQ(c.rules.defense_area_invasion.areas, InvasionAreas::kOwn);
  EXPECT_EQ(c.rules.defense_area_invasion.keeper_id_blue, 0);
  EXPECT_FALSE(c.rules.defense_area_invasion.keeper_id_yellow.has_value());
  EXPECT_DOUBLE_EQ(c.rules.defense_area_invasion.tolerance_m, 0.02);
  EXPECT_FALSE(c.rules.halt_motion.enabled);
  EXPECT_TRUE(c.rules.bot_too_fast_in_stop.enabled);
  EXPECT_DOUBLE_EQ(s.vision_filter.acceleration_sigma_mps2, 20.0);
}

// A typo must fail loudly, naming the file, the line and the key, never fall back to a
// default. One hand-written message per kind of mistake.
TEST(ConfigFile, AnUnknownKeyNamesFileLineAndTheKnownKeys) {
  EXPECT_EQ(errorOf("rules:\n  bot_crash:\n    crash_sped_mps: 1\n"),
            "my.yaml:3: rules.bot_crash.crash_sped_mps: unknown key (known here: enabled, "
            "crash_speed_mps, drawn_speed_diff_mps, cooldown_s, include_same_team)");
  std::string rules;  // every rule, so that a new one needs no change here
  for (const std::string& name : ruleNames()) rules += (rules.empty() ? "" : ", ") + name;
  EXPECT_EQ(errorOf("rules: {bot_crush: {}}"),
            "my.yaml:1: rules.bot_crush: unknown key (known here: " + rules + ")");
  EXPECT_EQ(errorOf("contact_distance_m: 0.2\nfield: B\n"),
            "my.yaml:2: field: unknown key (known here: contact_distance_m, initial_phase, "
            "reducer, rules, vision_filter)");
}

TEST(ConfigFile, AValueOfTheWrongKindNamesFileLineAndKey) {
  EXPECT_EQ(errorOf("contact_distance_m: fast\n"),
            "my.yaml:1: contact_distance_m: expected a number, got 'fast'");
  EXPECT_EQ(errorOf("rules:\n  halt_motion:\n    enabled: maybe\n"),
            "my.yaml:3: rules.halt_motion.enabled: expected true or false, got 'maybe'");
  EXPECT_EQ(errorOf("reducer:\n  fouls_per_yellow_card: 2.5\n"),
            "my.yaml:2: reducer.fouls_per_yellow_card: expected an integer, got '2.5'");
  EXPECT_EQ(errorOf("initial_phase: PLAY\n"),
            "my.yaml:1: initial_phase: expected one of HALT, STOP, RUNNING, got 'PLAY'");
  EXPECT_EQ(errorOf("rules:\n  defense_area_invasion:\n    areas: [own]\n"),
            "my.yaml:3: rules.defense_area_invasion.areas: expected a word, got a list");
  EXPECT_EQ(errorOf("rules: [1, 2]\n"),
            "my.yaml:1: rules: expected a map of key: value, got a list");
}

TEST(ConfigFile, AValueOutOfRangeNamesFileLineKeyRangeAndUnit) {
  EXPECT_EQ(errorOf("rules:\n  bot_crash:\n    cooldown_s: -1\n"),
            "my.yaml:3: rules.bot_crash.cooldown_s: must be >= 0 s, got -1");
  EXPECT_EQ(errorOf("contact_distance_m: 0\n"),
            "my.yaml:1: contact_distance_m: must be > 0 m, got 0");
  EXPECT_EQ(errorOf("reducer: {fouls_per_yellow_card: 0}\n"),
            "my.yaml:1: reducer.fouls_per_yellow_card: must be >= 1 fouls, got 0");
  EXPECT_EQ(errorOf("rules:\n  defense_area_invasion:\n    keeper_id_blue: -1\n"),
            "my.yaml:3: rules.defense_area_invasion.keeper_id_blue: must be >= 0, got -1");
  EXPECT_EQ(errorOf("\nvision_filter:\n  max_coast_s: 0\n"),
            "my.yaml:3: vision_filter.max_coast_s: must be > 0 s, got 0");
  EXPECT_EQ(errorOf("rules:\n  bot_crash:\n    crash_speed_mps: .inf\n"),
            "my.yaml:3: rules.bot_crash.crash_speed_mps: must be finite, got .inf");
}

TEST(ConfigFile, OverridesAndBadFilesAreNamedToo) {
  params::Node tree = params::parseYaml("rules:\n  bot_crash:\n    cooldown_s: 1\n", "my.yaml");
  params::applyOverride(tree, "rules.bot_crash.cooldown_s=-1");
  try {
    readRefereeSettings(tree);
    FAIL() << "no throw";
  } catch (const params::Error& error) {
    EXPECT_STREQ(error.what(),
                 "--set rules.bot_crash.cooldown_s=-1: rules.bot_crash.cooldown_s: must be >= 0 "
                 "s, got -1");
  }
  const std::string yaml_error = errorOf("a: [");
  EXPECT_EQ(yaml_error.rfind("my.yaml:", 0), 0u) << yaml_error;
  EXPECT_NE(yaml_error.find("not valid YAML"), std::string::npos) << yaml_error;
  EXPECT_THROW(params::loadYamlFile("/nonexistent/referee.yaml"), params::Error);
}

// What --print-defaults prints is a valid file that gives the same configuration.
TEST(ConfigFile, TheDocumentedDefaultsReadBackToTheSameHash) {
  const RefereeSettings defaults;
  const std::string yaml = params::defaultsYaml(defaults);
  EXPECT_EQ(params::configHash(parse(yaml)), params::configHash(defaults)) << yaml;
  EXPECT_NE(yaml.find("  bot_crash:  # two robots touching"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("    crash_speed_mps: 1.5  # SSL rules, Crashing:"), std::string::npos)
      << yaml;

  RefereeSettings changed;
  changed.referee.rules.bot_crash.cooldown_s = 1.25;
  changed.referee.rules.defense_area_invasion.areas = InvasionAreas::kOpponent;
  changed.referee.rules.defense_area_invasion.keeper_id_yellow = 0;
  changed.referee.initial_phase = GamePhase::kStop;
  changed.vision_filter.max_coast_s = 0.25;
  ASSERT_NE(params::configHash(changed), params::configHash(defaults));
  const RefereeSettings back = parse(params::defaultsYaml(changed));
  EXPECT_EQ(params::configHash(back), params::configHash(changed));
  EXPECT_DOUBLE_EQ(back.referee.rules.bot_crash.cooldown_s, 1.25);
  EXPECT_EQ(back.referee.rules.defense_area_invasion.keeper_id_yellow, 0);
  EXPECT_EQ(back.referee.initial_phase, GamePhase::kStop);
}

// Every parameter says what it is in: a unit, or none by design (a flag, a choice, a
// section, a robot id). And every one has a doc.
TEST(ConfigFile, EveryFieldHasAUnitOrIsDimensionlessByDesignAndADoc) {
  const std::set<std::string> kinds_without_unit = {"flag", "choice", "section"};
  const std::set<std::string> ids = {"rules.defense_area_invasion.keeper_id_blue",
                                     "rules.defense_area_invasion.keeper_id_yellow"};
  const auto fields = params::describe(RefereeSettings{});
  EXPECT_GT(fields.size(), 30u);
  for (const params::FieldInfo& field : fields) {
    SCOPED_TRACE(field.path);
    EXPECT_FALSE(field.doc.empty());
    const bool dimensionless =
        kinds_without_unit.count(field.kind) > 0 || ids.count(field.path) > 0;
    EXPECT_NE(field.unit.empty(), !dimensionless) << "unit '" << field.unit << "'";
  }
}

}  // namespace
}  // namespace navbench::referee
