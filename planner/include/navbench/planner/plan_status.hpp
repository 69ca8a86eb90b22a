#pragma once
// What one planning cycle came to, as a value (NAV_TELEMETRY's plan_status carries it).

#include <cstdint>

namespace navbench::planner {

enum class PlanStatus : std::int8_t {
  kOk = 0,            ///< the plan reaches the goal from a free start
  kNoPath = 1,        ///< no collision-free plan was found; the output is the best effort
  kStartBlocked = 2,  ///< the start is inside an obstacle; the plan leaves it first
  kGoalMoved = 3,     ///< the goal is inside an obstacle; the plan ends at its nearest free point
  kTimedOut = 4,      ///< the planner's wall-clock cap ended the search before it found a path
};

/// "ok", "no_path", "start_blocked", "goal_moved", "timed_out".
const char* planStatusName(PlanStatus status);

/// The status of a cycle from what happened, one rule for every strategy: a failure wins
/// (timed out over no path), then a blocked start, then a moved goal.
PlanStatus planStatusOf(bool found, bool timed_out, bool start_escaped, bool goal_moved);

}  // namespace navbench::planner
