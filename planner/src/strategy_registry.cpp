// The one registry of navigation strategies. Adding a strategy is one line here
// (docs/adding_a_strategy.md); the TBB family is composed here from its parts.
#include "navbench/planner/strategy_registry.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <utility>

#include "navbench/planner/strategies/ompl_strategy.hpp"
#include "navbench/planner/strategies/tbb.hpp"
#include "navbench/planner/strategies/vg.hpp"

namespace navbench::planner {
namespace {

using Made = std::unique_ptr<NavigationStrategy>;

struct Entry {
  std::string name;
  std::function<Made(const params::Node&, std::uint64_t, const MonotonicClock&)> make;
  std::function<std::string(const params::Node&)> defaults_yaml;
  std::function<std::vector<params::FieldInfo>(const params::Node&)> parameters;
};

// One registry line: the name, the parameter struct with the strategy's defaults, and how to
// build the strategy from its parameters.
template <class Config, class Build>
Entry entry(std::string name, Config defaults, Build build) {
  const auto read = [name, defaults](const params::Node& tree) {
    Config config = defaults;
    try {
      params::read(config, tree);
    } catch (const params::Error& error) {
      throw params::Error("strategy '" + name + "': " + error.what());
    }
    return config;
  };
  return {name,
          [read, build](const params::Node& tree, std::uint64_t seed, const MonotonicClock& clock) {
            return build(read(tree), seed, clock);
          },
          [read](const params::Node& tree) { return params::defaultsYaml(read(tree)); },
          [read](const params::Node& tree) { return params::describe(read(tree)); }};
}

Made makeVg(const VgParams& p, std::uint64_t /*VG is deterministic*/, const MonotonicClock&) {
  return std::make_unique<VgStrategy>(p);
}

Made makeTbb(const TbbVisionConfig& c, std::uint64_t seed, const MonotonicClock&) {
  return std::make_unique<TbbStrategy>("tbb", c.sampler, c.sample_dt_s,
                                       std::make_unique<VisionSource>(c.source),
                                       std::make_unique<FeedForwardNavigator>(c.navigator), seed);
}

Made makeTbbes(const TbbesConfig& c, std::uint64_t seed, const MonotonicClock&) {
  return std::make_unique<TbbStrategy>("tbbes", c.sampler, c.sample_dt_s,
                                       std::make_unique<SmithPredictorSource>(c.source),
                                       std::make_unique<FeedForwardNavigator>(c.navigator), seed);
}

Made makeTbbesFeedback(const TbbesFeedbackConfig& c, std::uint64_t seed, const MonotonicClock&) {
  return std::make_unique<TbbStrategy>("tbbes_fb", c.sampler, c.sample_dt_s,
                                       std::make_unique<SmithPredictorSource>(c.source),
                                       std::make_unique<FeedbackNavigator>(c.navigator), seed);
}

Made makeOmpl(const OmplStrategyParams& p, std::uint64_t seed, const MonotonicClock& clock) {
  return std::make_unique<OmplStrategy>(p, seed, clock);
}

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = [] {
    std::vector<Entry> e{
        entry("vg", VgParams{}, makeVg),
        entry("tbb", tbbDefaults(), makeTbb),
        entry("tbbes", TbbesConfig{}, makeTbbes),
        entry("tbbes_fb", TbbesFeedbackConfig{}, makeTbbesFeedback),
        entry("ompl", OmplStrategyParams{}, makeOmpl),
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

}  // namespace

std::vector<std::string> strategyNames() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.push_back(e.name);
  return names;
}

std::unique_ptr<NavigationStrategy> makeStrategy(const std::string& name,
                                                 const params::Node& params, std::uint64_t seed,
                                                 const MonotonicClock& clock) {
  return find(name).make(params, seed, clock);
}

std::string strategyDefaultsYaml(const std::string& name, const params::Node& params) {
  return find(name).defaults_yaml(params);
}

std::vector<params::FieldInfo> strategyParameters(const std::string& name,
                                                  const params::Node& params) {
  return find(name).parameters(params);
}

}  // namespace navbench::planner
