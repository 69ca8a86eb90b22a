// The registry's functions over kRules (rule_registry.hpp): a new rule adds nothing here.

#include "navbench/referee/rule_registry.hpp"

#include <functional>
#include <stdexcept>

namespace navbench::referee {

namespace {

// A row of kRules with its types erased, so that a name picks it at run time.
struct Entry {
  std::string_view name;
  std::function<bool(const RulesConfig&)> enabled;
  std::function<void(RulesConfig&, bool)> set_enabled;
  std::function<std::unique_ptr<Rule>(const RulesConfig&)> make;
};

template <class RuleT, class ConfigT>
Entry entryOf(const RuleRow<RuleT, ConfigT>& row) {
  const auto member = row.config;
  return Entry{row.name, [member](const RulesConfig& c) { return (c.*member).enabled; },
               [member](RulesConfig& c, bool on) { (c.*member).enabled = on; },
               [member](const RulesConfig& c) -> std::unique_ptr<Rule> {
                 return std::make_unique<RuleT>(c.*member);
               }};
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> kEntries =
      std::apply([](const auto&... row) { return std::vector<Entry>{entryOf(row)...}; }, kRules);
  return kEntries;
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
  throw std::invalid_argument("unknown referee rule '" + std::string(name) + "' (known: " + known +
                              ")");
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

}  // namespace navbench::referee
