#pragma once
// The one list of rules, by name. A rule is its class and its config struct (one header,
// one source) and, here, one include, one member of RulesConfig and one row of kRules:
// reading, printing and checking its parameters, making it by name and the contract test
// all follow from that row (docs/referee.md, "Adding a rule").

#include <memory>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "navbench/referee/attacker_too_close_to_defense_area.hpp"
#include "navbench/referee/bot_crash.hpp"
#include "navbench/referee/bot_too_fast_in_stop.hpp"
#include "navbench/referee/defense_area_invasion.hpp"
#include "navbench/referee/halt_motion.hpp"
#include "navbench/referee/rule.hpp"

namespace navbench::referee {

// One member per rule; each carries its own `enabled` flag. Its parameters are the
// section of the rule's name (declare() below, from kRules).
struct RulesConfig {
  BotCrashConfig bot_crash;
  DefenseAreaInvasionConfig defense_area_invasion;
  AttackerTooCloseToDefenseAreaConfig attacker_too_close_to_defense_area;
  BotTooFastInStopConfig bot_too_fast_in_stop;
  HaltMotionConfig halt_motion;

  template <class V>
  void declare(V& v);
};

// A row of the registry: the rule's name (its config section and Rule::name()), its class
// (constructed from its config), its member of RulesConfig and what it judges.
template <class RuleT, class ConfigT>
struct RuleRow {
  const char* name;
  ConfigT RulesConfig::*config;
  const char* doc;
};

template <class RuleT, class ConfigT>
constexpr RuleRow<RuleT, ConfigT> row(const char* name, ConfigT RulesConfig::*config,
                                      const char* doc) {
  return {name, config, doc};
}

// Every rule, in the order the Referee runs them.
inline constexpr auto kRules = std::make_tuple(
    row<BotCrash>("bot_crash", &RulesConfig::bot_crash,
                  "two robots touching with a high relative speed (SSL rules, Crashing)"),
    row<DefenseAreaInvasion>("defense_area_invasion", &RulesConfig::defense_area_invasion,
                             "each entry into a defense area, and every recount period of a "
                             "stay (the thesis metric)"),
    row<AttackerTooCloseToDefenseArea>(
        "attacker_too_close_to_defense_area", &RulesConfig::attacker_too_close_to_defense_area,
        "in STOP, a robot near the opponent's defense area (SSL rules, Robot Too Close To "
        "Opponent Defense Area)"),
    row<BotTooFastInStop>("bot_too_fast_in_stop", &RulesConfig::bot_too_fast_in_stop,
                          "in STOP, a robot too fast for too long (SSL rules, Stop)"),
    row<HaltMotion>("halt_motion", &RulesConfig::halt_motion,
                    "in HALT, a robot still moving after the grace (our own metric)"));

template <class V>
void RulesConfig::declare(V& v) {
  std::apply(
      [&](const auto&... rule) { (v.section(rule.name, this->*rule.config, rule.doc), ...); },
      kRules);
}

// Every rule name, in the order the Referee runs them.
std::vector<std::string> ruleNames();

// Throws std::invalid_argument naming the unknown rule (and listing the known ones).
std::unique_ptr<Rule> makeRule(std::string_view name, const RulesConfig& config = {});
bool ruleEnabled(const RulesConfig& config, std::string_view name);
void setRuleEnabled(RulesConfig& config, std::string_view name, bool enabled);

// The enabled rules, in registry order.
std::vector<std::unique_ptr<Rule>> makeEnabledRules(const RulesConfig& config);

}  // namespace navbench::referee
