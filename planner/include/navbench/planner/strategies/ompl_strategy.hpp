#pragma once
// Strategy "ompl": an OMPL geometric planner (RRT-Connect or RRT*) over the plane, checked by
// our own obstacle model, simplified, then time-parameterised with bang-bang segments. The
// path is reused between cycles while it stays valid. OMPL types stay in the .cpp; this
// header only needs the strategy interface. docs/strategies.md, section "OMPL", explains it.

#include <cstdint>
#include <memory>
#include <string>

#include <yaml-cpp/yaml.h>

#include "navbench/planner/strategy.hpp"

namespace navbench::planner {

/// Parameters of the "ompl" strategy (YAML keys have the same names). The numeric ones are
/// listed by forEachParam (the registry's convention); `planner` is a name, read separately.
struct OmplStrategyParams {
  /// "rrtconnect" (stops at the first path) or "rrtstar" (improves until the budget ends).
  std::string planner = "rrtconnect";
  int max_iterations = 0;
  double time_budget_s = 0.005;
  double range_m = 0.0;
  double validity_margin_m = 0.001;
  double planning_clearance_m = 0.03;
  int simplify_rounds = 3;
  double replan_target_threshold_m = 0.05;
  double corner_speed_factor = 1.0;
  double sample_dt_s = 0.05;
  int command_lookahead_cycles = 1;
  double check_dt_s = 0.025;
  double sweep_horizon_s = 0.8;
  double sweep_dt_s = 0.1;
  bool plan_from_vision = false;
  /// Smith-predictor window, s; 0 plans from the filtered state as seen.
  double predict_delay_s = 0.082;

  template <class F>
  void forEachParam(F&& f) {
    f("max_iterations", max_iterations,
      "deterministic budget: planner iterations (termination checks) per OMPL call; 0 = the "
      "planner's default (rrtconnect 1000, rrtstar 200: about 2 ms each on the reference "
      "machine)");
    f("time_budget_s", time_budget_s,
      "wall-clock safety cap per OMPL call, s (0 = none); when it ends a call before the "
      "iteration budget the result depends on machine load (counted in the stats)");
    f("range_m", range_m, "RRT extension length, m; 0 keeps OMPL's default (extent / 5)");
    f("validity_margin_m", validity_margin_m,
      "a state is valid at this distance from every inflated obstacle at now, m; motions are "
      "checked by stepping by the local distance, so a valid motion never enters one");
    f("planning_clearance_m", planning_clearance_m,
      "new paths keep this distance from the inflated obstacles where they can (less only "
      "near a start or goal that is closer), m; a stored path is reused while it is valid "
      "with the margin alone, so tracking errors up to this do not trigger a replan");
    f("simplify_rounds", simplify_rounds, "PathSimplifier reduce + shortcut rounds");
    f("replan_target_threshold_m", replan_target_threshold_m,
      "replan when the target moves farther than this from the one planned to, m");
    f("corner_speed_factor", corner_speed_factor,
      "via speed at a waypoint with no turn, fraction of vmax; falls with the turn angle");
    f("sample_dt_s", sample_dt_s, "spacing of the output trajectory samples, s");
    f("command_lookahead_cycles", command_lookahead_cycles,
      "the command is the plan's velocity this many cycles ahead (and the heading's rate)");
    f("check_dt_s", check_dt_s, "collision check spacing against the time-aware obstacles, s");
    f("sweep_horizon_s", sweep_horizon_s,
      "a path that collides in time is replanned around the moving robots swept this far "
      "ahead, s (0 = no retry)");
    f("sweep_dt_s", sweep_dt_s, "spacing of the swept copies of each moving robot, s");
    f("plan_from_vision", plan_from_vision,
      "plan from the raw vision state instead of the filtered estimate");
    f("predict_delay_s", predict_delay_s,
      "replay the commands of this last window on the state (Smith predictor, as TBBES), s; "
      "0 = plan from the state as seen");
  }
  /// Throws std::invalid_argument naming the first out-of-range parameter.
  void validate(const std::string& strategy) const;
};

/// Creates the strategy. Missing YAML keys keep their defaults and a null node gives all
/// defaults; an unknown key, a bad type or an out-of-range value throws
/// std::invalid_argument naming the key. `seed` seeds every OMPL random source the strategy
/// owns.
std::unique_ptr<NavigationStrategy> makeOmplStrategy(const YAML::Node& params,
                                                     std::uint64_t seed);
/// The documented defaults as YAML text (registry hook, like the other strategies).
std::string omplDefaultsYaml();

/// Counters since construction or the last reset(), for tests and telemetry.
struct OmplStrategyStats {
  int cycles = 0;
  int ompl_calls = 0;          ///< planner->solve() calls
  int ompl_failures = 0;       ///< calls that ended without an exact path
  int wall_clock_capped = 0;   ///< calls ended by the wall-clock cap, not the iterations
  int straight_line_plans = 0; ///< fresh plans where the straight line was valid
  int reused_cycles = 0;       ///< cycles that re-timed the stored path, no OMPL call
  int swept_replans = 0;       ///< retries against swept moving robots
  int unchecked_plans = 0;     ///< cycles whose output still collides in time (best effort)
};

/// The counters of a strategy made by makeOmplStrategy. Throws std::invalid_argument when
/// `strategy` is another kind.
OmplStrategyStats omplStrategyStats(const NavigationStrategy& strategy);

}  // namespace navbench::planner
