#pragma once
// The one list of rules, by name. Configs switch rules on and off by that name.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "navbench/referee/attacker_too_close_to_defense_area.hpp"
#include "navbench/referee/bot_crash.hpp"
#include "navbench/referee/bot_too_fast_in_stop.hpp"
#include "navbench/referee/defense_area_invasion.hpp"
#include "navbench/referee/halt_motion.hpp"
#include "navbench/referee/rule.hpp"

namespace navbench::referee {

// One member per rule; each carries its own `enabled` flag.
struct RulesConfig {
  BotCrashConfig bot_crash;
  DefenseAreaInvasionConfig defense_area_invasion;
  AttackerTooCloseToDefenseAreaConfig attacker_too_close_to_defense_area;
  BotTooFastInStopConfig bot_too_fast_in_stop;
  HaltMotionConfig halt_motion;
};

// Every rule name, in the order the Referee runs them.
std::vector<std::string> ruleNames();

// Throws std::invalid_argument naming the unknown rule (and listing the known ones).
std::unique_ptr<Rule> makeRule(std::string_view name, const RulesConfig& config = {});
bool ruleEnabled(const RulesConfig& config, std::string_view name);
void setRuleEnabled(RulesConfig& config, std::string_view name, bool enabled);

// The enabled rules, in registry order.
std::vector<std::unique_ptr<Rule>> makeEnabledRules(const RulesConfig& config);

// Throws std::invalid_argument naming the bad field and value (negative times etc.).
void validate(const RulesConfig& config);

}  // namespace navbench::referee
