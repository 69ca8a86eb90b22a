// The one list of rules. To add a rule: write its class (one header, one source), add its
// config to RulesConfig, and add one row to kRules below. See docs/referee.md.

#include "navbench/referee/rule_registry.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>

namespace navbench::referee {

namespace {

struct Entry {
  std::string_view name;
  std::function<bool(const RulesConfig&)> enabled;
  std::function<void(RulesConfig&, bool)> set_enabled;
  std::function<std::unique_ptr<Rule>(const RulesConfig&)> make;
};

// One row per rule: its name, its class, and its member of RulesConfig.
template <typename RuleT, typename ConfigT>
Entry row(std::string_view name, ConfigT RulesConfig::*member) {
  return Entry{
      name, [member](const RulesConfig& c) { return (c.*member).enabled; },
      [member](RulesConfig& c, bool on) { (c.*member).enabled = on; },
      [member](const RulesConfig& c) -> std::unique_ptr<Rule> {
        return std::make_unique<RuleT>(c.*member);
      }};
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> kRules = {
      row<BotCrash>("bot_crash", &RulesConfig::bot_crash),
      row<DefenseAreaInvasion>("defense_area_invasion", &RulesConfig::defense_area_invasion),
      row<AttackerTooCloseToDefenseArea>("attacker_too_close_to_defense_area",
                                         &RulesConfig::attacker_too_close_to_defense_area),
      row<BotTooFastInStop>("bot_too_fast_in_stop", &RulesConfig::bot_too_fast_in_stop),
      row<HaltMotion>("halt_motion", &RulesConfig::halt_motion),
  };
  return kRules;
}

const Entry& find(std::string_view name) {
  for (const Entry& entry : entries()) {
    if (entry.name == name) return entry;
  }
  std::string known;
  for (const Entry& entry : entries()) {
    if (!known.empty()) known += ", ";
    known += entry.name;
  }
  throw std::invalid_argument("unknown referee rule '" + std::string(name) +
                              "' (known: " + known + ")");
}

void requireNonNegative(double value, const char* field) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("referee rule config: ") + field +
                                " must be a finite number >= 0, got " + std::to_string(value));
  }
}

}  // namespace

std::vector<std::string> ruleNames() {
  std::vector<std::string> names;
  for (const Entry& entry : entries()) names.emplace_back(entry.name);
  return names;
}

std::unique_ptr<Rule> makeRule(std::string_view name, const RulesConfig& config) {
  return find(name).make(config);
}

bool ruleEnabled(const RulesConfig& config, std::string_view name) {
  return find(name).enabled(config);
}

void setRuleEnabled(RulesConfig& config, std::string_view name, bool enabled) {
  find(name).set_enabled(config, enabled);
}

std::vector<std::unique_ptr<Rule>> makeEnabledRules(const RulesConfig& config) {
  std::vector<std::unique_ptr<Rule>> rules;
  for (const Entry& entry : entries()) {
    if (entry.enabled(config)) rules.push_back(entry.make(config));
  }
  return rules;
}

void validate(const RulesConfig& config) {
  requireNonNegative(config.bot_crash.crash_speed_mps, "bot_crash.crash_speed_mps");
  requireNonNegative(config.bot_crash.drawn_speed_diff_mps, "bot_crash.drawn_speed_diff_mps");
  requireNonNegative(config.bot_crash.cooldown_s, "bot_crash.cooldown_s");
  requireNonNegative(config.defense_area_invasion.recount_period_s,
                     "defense_area_invasion.recount_period_s");
  if (!std::isfinite(config.defense_area_invasion.tolerance_m)) {
    throw std::invalid_argument(
        "referee rule config: defense_area_invasion.tolerance_m must be finite, got " +
        std::to_string(config.defense_area_invasion.tolerance_m));
  }
  requireNonNegative(config.defense_area_invasion.exit_hysteresis_m,
                     "defense_area_invasion.exit_hysteresis_m");
  requireNonNegative(config.attacker_too_close_to_defense_area.margin_m,
                     "attacker_too_close_to_defense_area.margin_m");
  requireNonNegative(config.attacker_too_close_to_defense_area.grace_s,
                     "attacker_too_close_to_defense_area.grace_s");
  requireNonNegative(config.bot_too_fast_in_stop.speed_limit_mps,
                     "bot_too_fast_in_stop.speed_limit_mps");
  requireNonNegative(config.bot_too_fast_in_stop.grace_s, "bot_too_fast_in_stop.grace_s");
  requireNonNegative(config.bot_too_fast_in_stop.persistence_s,
                     "bot_too_fast_in_stop.persistence_s");
  requireNonNegative(config.halt_motion.speed_threshold_mps, "halt_motion.speed_threshold_mps");
  requireNonNegative(config.halt_motion.grace_s, "halt_motion.grace_s");
}

}  // namespace navbench::referee
