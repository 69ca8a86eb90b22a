#include "planner_config.hpp"

#include <stdexcept>
#include <utility>
#include <vector>

#include "navbench/node/lockstep.hpp"
#include "navbench/node/param_options.hpp"
#include "navbench/planner/strategy_file.hpp"
#include "navbench/planner/strategy_registry.hpp"

namespace navbench::planner_node {

void declareOptions(node::Args& args) {
  args.option("lcm-url", "", "LCM URL (default: LCM_DEFAULT_URL or LCM's default)");
  args.option("team", "blue", "blue or yellow");
  args.option("strategy", "tbbes", "navigation strategy (--list-strategies)");
  node::declareParamOptions(args, "strategy");
  args.option("name", "", "participant name in READY and SYNC (default planner-<team>)");
  args.option("division", "B", "field geometry: A or B");
  args.option("seed", "1", "seed of the strategies' sampling");
  args.option("vmax", "3.0", "robot speed limit, m/s");
  args.option("accel", "3.0", "robot acceleration limit, m/s^2");
  args.option("brake", "3.0", "robot braking limit, m/s^2");
  args.option("finish-tolerance-m", "0.03", "Finish: distance to the target below this, m");
  args.option("finish-speed-mps", "0.2", "Finish: speed below this, m/s");
  args.flag("list-strategies", "print the registered strategies and exit");
  node::declareTickOptions(args);
}

PlannerNodeConfig nodeConfig(const node::Args& args) {
  PlannerNodeConfig c;
  c.strategy = args.str("strategy");
  c.seed = args.integer("seed");
  c.division = args.str("division");
  c.vmax_mps = args.num("vmax");
  c.accel_mps2 = args.num("accel");
  c.brake_mps2 = args.num("brake");
  c.finish_tolerance_m = args.num("finish-tolerance-m");
  c.finish_speed_mps = args.num("finish-speed-mps");
  if (c.seed < 0) throw std::invalid_argument("--seed must be >= 0");
  if (!(c.finish_tolerance_m > 0.0) || !(c.finish_speed_mps > 0.0)) {
    throw std::invalid_argument("--finish-tolerance-m and --finish-speed-mps must be > 0");
  }
  return c;
}

// The chosen strategy's parameters: its section of --params (sections per strategy, or one
// bare section), then every --set, whose keys are the strategy's own.
params::Node strategyParams(const node::Args& args, const std::string& strategy) {
  const std::string& file = args.str("params");
  params::Node section = planner::strategySection(
      file.empty() ? params::Node{} : params::loadYamlFile(file), strategy);
  for (const auto& assignment : args.values("set")) params::applyOverride(section, assignment);
  return section;
}

planner::TeamPlannerParams teamParams(const PlannerNodeConfig& c, params::Node strategy_params) {
  planner::TeamPlannerParams params;
  params.strategy = c.strategy;
  params.strategy_params = std::move(strategy_params);
  params.seed = static_cast<std::uint64_t>(c.seed);
  params.field = FieldGeometry::byDivision(c.division);
  params.max_robots = params.field.max_robots_per_team;
  params.limits = {c.vmax_mps, c.accel_mps2, c.brake_mps2};
  params.finish_tolerance_m = c.finish_tolerance_m;
  params.finish_speed_mps = c.finish_speed_mps;
  return params;
}

// params::configHash over the node's configuration and the strategy's parameters.
std::string configHash(const PlannerNodeConfig& c, const params::Node& strategy_params) {
  std::vector<params::FieldInfo> fields = params::describe(c);
  for (params::FieldInfo f : planner::strategyParameters(c.strategy, strategy_params)) {
    f.path = "strategy_params." + f.path;
    fields.push_back(std::move(f));
  }
  return params::hashFields(fields);
}

}  // namespace navbench::planner_node
