#pragma once
// Strategy "ompl": an OMPL geometric planner (RRT-Connect or RRT*) over the plane, checked by
// our own obstacle model (ClearanceSpace), simplified and shortcut, then timed with bang-bang
// legs through the corners (timeThroughCorners). The path is reused between cycles while it
// stays valid (PathFollower drops the corners passed). OMPL itself is behind the thin adapter
// (ompl_adapter.hpp); docs/strategies.md, section "OMPL", explains the cycle.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "navbench/common/params.hpp"
#include "navbench/planner/clearance_space.hpp"
#include "navbench/planner/clock.hpp"
#include "navbench/planner/ompl_adapter.hpp"
#include "navbench/planner/strategy.hpp"
#include "navbench/planner/trajectory_path.hpp"

namespace navbench::planner {

/// Parameters of the "ompl" strategy.
struct OmplStrategyParams {
  OmplSolveParams solve;
  double validity_margin_m = 0.001;
  double planning_clearance_m = 0.03;
  double replan_target_threshold_m = 0.05;
  double corner_speed_factor = 1.0;
  double sample_dt_s = 0.05;
  int command_lookahead_cycles = 1;
  double check_dt_s = 0.025;
  double sweep_horizon_s = 0.8;
  double sweep_dt_s = 0.1;
  bool plan_from_vision = false;
  double predict_delay_s = 0.082;  ///< Smith-predictor window, s; 0 plans from the state seen

  template <class V>
  void declare(V& v) {
    solve.declare(v);
    v.number("validity_margin_m", validity_margin_m, "m", params::above(0.0),
             "a state is valid at this distance from every inflated obstacle at now; motions "
             "are checked by stepping by the local distance, so a valid motion never enters one");
    v.number("planning_clearance_m", planning_clearance_m, "m", params::atLeast(0.0),
             "new paths keep this distance from the inflated obstacles where they can (less "
             "only near a start or goal that is closer); a stored path is reused while it is "
             "valid with the margin alone, so tracking errors up to this do not trigger a replan");
    v.number("replan_target_threshold_m", replan_target_threshold_m, "m", params::atLeast(0.0),
             "replan when the target moves farther than this from the one planned to");
    v.number("corner_speed_factor", corner_speed_factor, "", params::between(0.0, 1.0),
             "via speed at a waypoint with no turn, fraction of vmax; falls with the turn angle");
    v.number("sample_dt_s", sample_dt_s, "s", params::above(0.0),
             "spacing of the output trajectory samples");
    v.integer("command_lookahead_cycles", command_lookahead_cycles, "", params::atLeast(1),
              "the command is the plan's velocity this many cycles ahead (and the heading's rate)");
    v.number("check_dt_s", check_dt_s, "s", params::above(0.0),
             "collision check spacing against the time-aware obstacles");
    v.number("sweep_horizon_s", sweep_horizon_s, "s", params::atLeast(0.0),
             "a path that collides in time is replanned around the moving robots swept this "
             "far ahead (0 = no retry)");
    v.number("sweep_dt_s", sweep_dt_s, "s", params::above(0.0),
             "spacing of the swept copies of each moving robot");
    v.flag("plan_from_vision", plan_from_vision,
           "plan from the raw vision state instead of the filtered estimate");
    v.number("predict_delay_s", predict_delay_s, "s", params::between(0.0, 1.0),
             "replay the commands of this last window on the state (Smith predictor, as "
             "TBBES); 0 = plan from the state as seen");
  }
  /// planning_clearance_m >= validity_margin_m.
  void validate() const;
};

/// Counters since construction or the last reset(), for tests and benchmarks.
struct OmplStrategyStats {
  int cycles = 0;
  int ompl_calls = 0;           ///< OMPL solve calls
  int ompl_failures = 0;        ///< calls that ended without an exact path
  int wall_clock_capped = 0;    ///< calls ended by the wall-clock cap, not the iterations
  int straight_line_plans = 0;  ///< fresh plans where the straight line was valid
  int reused_cycles = 0;        ///< cycles that re-timed the stored path, no OMPL call
  int swept_replans = 0;        ///< retries against swept moving robots
  int unchecked_plans = 0;      ///< cycles whose output still collides in time (best effort)
};

class OmplStrategy final : public NavigationStrategy {
 public:
  /// `seed` seeds every OMPL random source the strategy owns; `clock` (may be empty: no cap)
  /// is read only for the time_budget_s safety cap. Throws params::Error for out-of-range
  /// parameters.
  OmplStrategy(const OmplStrategyParams& params, std::uint64_t seed, MonotonicClock clock = {});

  PlanningOutput plan(const PlanningInput& input) override;
  void reset() override;
  std::string name() const override { return "ompl"; }
  const OmplStrategyStats& stats() const { return stats_; }

 private:
  struct StoredPlan {
    bool valid = false;
    Vec2 target_m = Vec2::Zero();   ///< the task target it was planned to
    std::vector<Vec2> waypoints_m;  ///< after the start, goal last
  };
  struct Ends;    // the (escaped) start and the (moved) goal of one cycle
  struct Search;  // what one cycle's path search found

  GeometricPath callOmpl(const ClearanceSpace& space, const Vec2& from_m, const Vec2& goal_m,
                         Search& search);
  std::optional<std::vector<Vec2>> reusableWaypoints(const ClearanceSpace& hard,
                                                     const ClearanceSpace& planning,
                                                     const Vec2& anchor_m, const Vec2& goal_m,
                                                     const Vec2& target_m) const;
  Ends endsOf(const State2D& start, const PlanningInput& input, const ClearanceSpace& free) const;
  Search search(const State2D& start, const Ends& ends, const PlanningInput& input,
                const ClearanceSpace& free);
  void tryFresh(const ClearanceSpace& free, const ClearanceSpace& planning, Search& s);
  void trySwept(const ClearanceSpace& free, Search& s);
  void brakeToStop(const State2D& start, const Ends& ends, const PlanningInput& input,
                   PlanningOutput& out);

  OmplStrategyParams params_;
  std::uint64_t seed_;
  MonotonicClock clock_;
  std::uint64_t ompl_call_index_ = 0;
  StoredPlan stored_;
  OmplStrategyStats stats_;
};

}  // namespace navbench::planner
