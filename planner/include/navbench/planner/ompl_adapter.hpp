#pragma once
// The thin OMPL adapter: one geometric query (start -> goal in the plane, validated by our
// ClearanceSpace) answered by an OMPL planner, simplified by OMPL's PathSimplifier and
// finished by our deterministic shortcutting. OMPL types never leave ompl_adapter.cpp.
//
// Determinism: every random source that shapes the result is an OMPL RNG owned by an object
// the adapter creates, and each gets a local seed from (seed, call index, stream). The
// planner stops on an iteration budget, which does not depend on the machine; the wall clock
// (when one is given) is only a safety cap, and when it fires first the result depends on
// load (reported in GeometricPath::wall_clock_capped).

#include <cstdint>
#include <vector>

#include "navbench/common/params.hpp"
#include "navbench/common/types.hpp"
#include "navbench/planner/clearance_space.hpp"
#include "navbench/planner/clock.hpp"

namespace navbench::planner {

enum class OmplPlanner { kRrtConnect, kRrtStar };

/// How one OMPL call searches (parameters of the "ompl" strategy, same keys).
struct OmplSolveParams {
  /// rrtconnect stops at the first path; rrtstar improves it until the budget ends.
  OmplPlanner planner = OmplPlanner::kRrtConnect;
  int max_iterations = 0;
  double time_budget_s = 0.005;
  double range_m = 0.0;
  int simplify_rounds = 3;

  template <class V>
  void declare(V& v) {
    v.choice("planner", planner,
             params::Choices<OmplPlanner>{{"rrtconnect", OmplPlanner::kRrtConnect},
                                          {"rrtstar", OmplPlanner::kRrtStar}},
             "the OMPL geometric planner");
    v.integer("max_iterations", max_iterations, "", params::atLeast(0),
              "deterministic budget: planner iterations (termination checks) per OMPL call; 0 "
              "= the planner's default (rrtconnect 1000, rrtstar 200: about 2 ms each on the "
              "reference machine)");
    v.number("time_budget_s", time_budget_s, "s", params::atLeast(0.0),
             "wall-clock safety cap per OMPL call (0 = none); when it ends a call before the "
             "iteration budget the result depends on machine load (counted in the stats)");
    v.number("range_m", range_m, "m", params::atLeast(0.0),
             "RRT extension length; 0 keeps OMPL's default (extent / 5)");
    v.integer("simplify_rounds", simplify_rounds, "", params::atLeast(0),
              "PathSimplifier reduce + shortcut rounds");
  }
};

/// One OMPL call's answer.
struct GeometricPath {
  bool found = false;
  bool wall_clock_capped = false;  ///< the clock, not the iterations, ended the search
  /// After the start: turning points, then the goal.
  std::vector<Vec2> waypoints_m;
};

/// A path from start_m to goal_m valid in `space`, or found = false. `call` numbers the
/// calls of one strategy instance (its seeds derive from seed and call); `clock` may be empty
/// (no wall-clock cap).
GeometricPath solveWithOmpl(const ClearanceSpace& space, const Vec2& start_m, const Vec2& goal_m,
                            const OmplSolveParams& params, std::uint64_t seed, std::uint64_t call,
                            const MonotonicClock& clock);

/// OMPL's process-wide state (console off, global seed), set once, before any OMPL RNG
/// exists. The global seed only feeds RNGs the adapter does not reach (OMPL's nearest-
/// neighbour structures, whose exact queries do not change results).
void configureOmplOnce(std::uint64_t seed);

/// The 32-bit OMPL seed of one random source: `stream` separates the sampler (1), the
/// simplifier (2) and the planner (3) of one call.
std::uint32_t omplSeed(std::uint64_t seed, std::uint64_t call, std::uint64_t stream);

}  // namespace navbench::planner
