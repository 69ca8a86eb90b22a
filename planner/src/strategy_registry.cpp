// The one registry of navigation strategies. Adding a strategy is one line here
// (docs/adding_a_strategy.md).
#include "navbench/planner/strategy_registry.hpp"

#include <algorithm>
#include <functional>

#include "navbench/planner/strategies/ompl_strategy.hpp"
#include "navbench/planner/strategies/tbb.hpp"
#include "navbench/planner/strategies/vg.hpp"

namespace navbench::planner {
namespace {

struct Entry {
  std::string name;
  std::function<std::unique_ptr<NavigationStrategy>(const YAML::Node&, std::uint64_t)> make;
  std::function<std::string()> defaults_yaml;
};

Entry tbbEntry(TbbVariant variant) {
  return {tbbVariantName(variant),
          [variant](const YAML::Node& p, std::uint64_t seed) {
            return makeTbbStrategy(variant, p, seed);
          },
          [variant] { return tbbDefaultsYaml(variant); }};
}

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = [] {
    std::vector<Entry> e{
        {"vg", makeVgStrategy, vgDefaultsYaml},
        tbbEntry(TbbVariant::kTbb),
        tbbEntry(TbbVariant::kTbbes),
        tbbEntry(TbbVariant::kTbbesFb),
        {"ompl", makeOmplStrategy, omplDefaultsYaml},
    };
    std::sort(e.begin(), e.end(), [](const Entry& a, const Entry& b) { return a.name < b.name; });
    return e;
  }();
  return entries;
}

const Entry& find(const std::string& name) {
  for (const Entry& e : registry()) {
    if (e.name == name) return e;
  }
  std::string known;
  for (const Entry& e : registry()) known += (known.empty() ? "" : ", ") + e.name;
  throw std::invalid_argument("unknown strategy '" + name + "' (known: " + known + ")");
}

void requireFinite(bool ok, const std::string& strategy, const char* field) {
  if (!ok) {
    throw std::invalid_argument(strategy + ": non-finite or invalid planning input field '" +
                                field + "'");
  }
}

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }
bool finite(const RobotState& s) {
  return finite(s.position_m) && finite(s.velocity_mps) && std::isfinite(s.heading_rad) &&
         std::isfinite(s.yaw_rate_radps);
}

}  // namespace

std::vector<std::string> strategyNames() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.push_back(e.name);
  return names;
}

std::unique_ptr<NavigationStrategy> makeStrategy(const std::string& name,
                                                 const YAML::Node& params, std::uint64_t seed) {
  return find(name).make(params, seed);
}

std::string strategyDefaultsYaml(const std::string& name) { return find(name).defaults_yaml(); }

void requireParam(bool ok, const std::string& strategy, const char* key, const char* what,
                  double value) {
  if (!ok) {
    throw std::invalid_argument("strategy '" + strategy + "': parameter '" + key + "' must be " +
                                what + ", got " + detail::formatParam(value));
  }
}

void validatePlanningInput(const PlanningInput& input, const std::string& strategy) {
  requireFinite(std::isfinite(input.now_s), strategy, "now_s");
  requireFinite(std::isfinite(input.cycle_dt_s) && input.cycle_dt_s > 0.0, strategy,
                "cycle_dt_s");
  requireFinite(finite(input.vision), strategy, "vision");
  requireFinite(finite(input.filtered), strategy, "filtered");
  for (const SentCommand& c : input.recent_commands) {
    requireFinite(std::isfinite(c.t_s) && finite(c.velocity_mps) && std::isfinite(c.omega_radps),
                  strategy, "recent_commands");
  }
  requireFinite(finite(input.target_position_m), strategy, "target_position_m");
  requireFinite(finite(input.target_velocity_mps), strategy, "target_velocity_mps");
  requireFinite(std::isfinite(input.target_heading_rad), strategy, "target_heading_rad");
  try {
    validate(input.limits);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(strategy + ": " + e.what());
  }
  requireFinite(std::isfinite(input.angular.omega_max_radps) && input.angular.omega_max_radps > 0.0,
                strategy, "angular.omega_max_radps");
  requireFinite(
      std::isfinite(input.angular.alpha_max_radps2) && input.angular.alpha_max_radps2 > 0.0,
      strategy, "angular.alpha_max_radps2");
}

}  // namespace navbench::planner
