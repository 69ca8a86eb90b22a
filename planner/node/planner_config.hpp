#pragma once
// navbench-planner's configuration: its options, the chosen strategy's parameters (--params
// sections, then --set) and the config hash PROCESS_STATUS carries.

#include <string>

#include "navbench/common/param_tree.hpp"
#include "navbench/common/params.hpp"
#include "navbench/node/args.hpp"
#include "navbench/planner/team_planner.hpp"

namespace navbench::planner_node {

// What the config hash covers besides the strategy's own parameters (from the options).
struct PlannerNodeConfig {
  std::string strategy;
  long long seed = 1;
  std::string division = "B";
  double vmax_mps = 3.0;
  double accel_mps2 = 3.0;
  double brake_mps2 = 3.0;
  double finish_tolerance_m = 0.03;
  double finish_speed_mps = 0.2;

  template <class V>
  void declare(V& v) {
    v.text("strategy", strategy, "--strategy");
    v.integer("seed", seed, "", params::atLeast(0), "--seed");
    v.text("division", division, "--division");
    v.number("vmax_mps", vmax_mps, "m/s", params::any(), "--vmax");
    v.number("accel_mps2", accel_mps2, "m/s^2", params::any(), "--accel");
    v.number("brake_mps2", brake_mps2, "m/s^2", params::any(), "--brake");
    v.number("finish_tolerance_m", finish_tolerance_m, "m", params::above(0.0),
             "--finish-tolerance-m");
    v.number("finish_speed_mps", finish_speed_mps, "m/s", params::above(0.0), "--finish-speed-mps");
  }
};

// Declares every option of navbench-planner.
void declareOptions(node::Args& args);
// The options as a configuration; throws std::invalid_argument for a bad value.
PlannerNodeConfig nodeConfig(const node::Args& args);
// The chosen strategy's parameters: its section of --params (sections per strategy, or one
// bare section), then every --set, whose keys are the strategy's own. Throws params::Error.
params::Node strategyParams(const node::Args& args, const std::string& strategy);
planner::TeamPlannerParams teamParams(const PlannerNodeConfig& config,
                                      params::Node strategy_params);
// params::configHash over the node's configuration and the strategy's parameters.
std::string configHash(const PlannerNodeConfig& config, const params::Node& strategy_params);

}  // namespace navbench::planner_node
