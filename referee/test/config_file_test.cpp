#include "navbench/referee/config_file.hpp"

#include <gtest/gtest.h>

#include <string>

namespace navbench::referee {
namespace {

TEST(ConfigFile, EmptyTextGivesTheDefaults) {
  const RefereeSettings s = parseRefereeSettings("", "test.yaml");
  EXPECT_DOUBLE_EQ(s.referee.contact_distance_m, kContactDistance_m);
  EXPECT_TRUE(s.referee.rules.bot_crash.enabled);
  EXPECT_FALSE(s.referee.rules.defense_area_invasion.keeper_id_blue.has_value());
  EXPECT_DOUBLE_EQ(s.vision_filter.acceleration_sigma_mps2, 10.0);
}

TEST(ConfigFile, EveryKindOfKeyIsRead) {
  const RefereeSettings s = parseRefereeSettings(R"(
contact_distance_m: 0.2
initial_phase: HALT
reducer: {fouls_per_yellow_card: 4, invasion_is_foul: true}
rules:
  bot_crash: {crash_speed_mps: 1.2, include_same_team: false}
  defense_area_invasion: {areas: own, keeper_id_blue: 0, keeper_id_yellow: ~, tolerance_m: 0.02}
  halt_motion: {enabled: false}
vision_filter: {acceleration_sigma_mps2: 20}
)", "test.yaml", FieldGeometry::divisionA());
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

// A typo must fail loudly, naming the key and the file, never fall back to a default.
TEST(ConfigFile, MistakesThrowNamingTheKeyAndTheFile) {
  const auto message = [](const std::string& text) {
    try {
      parseRefereeSettings(text, "my.yaml");
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("rules: {bot_crash: {crash_sped_mps: 1}}").find(
                "my.yaml: rules.bot_crash.crash_sped_mps: unknown key"),
            std::string::npos);
  EXPECT_NE(message("contact_distance_m: fast")
                .find("my.yaml: contact_distance_m: bad value 'fast'"),
            std::string::npos);
  EXPECT_NE(message("initial_phase: PLAY").find("initial_phase: expected HALT, STOP or RUNNING"),
            std::string::npos);
  EXPECT_NE(message("rules: {bot_crash: {cooldown_s: -1}}").find("my.yaml: referee rule config: "
                                                                "bot_crash.cooldown_s"),
            std::string::npos);
  EXPECT_NE(message("rules: [1, 2]").find("my.yaml: rules: must be a mapping"), std::string::npos);
  EXPECT_NE(message("a: [").find("my.yaml: not valid YAML"), std::string::npos);
  EXPECT_THROW(loadRefereeSettings("/nonexistent/referee.yaml"), std::invalid_argument);
}

}  // namespace
}  // namespace navbench::referee
