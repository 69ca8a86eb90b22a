#include "navbench/planner/plan_status.hpp"

namespace navbench::planner {

const char* planStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kStartBlocked:
      return "start_blocked";
    case PlanStatus::kGoalMoved:
      return "goal_moved";
    case PlanStatus::kTimedOut:
      return "timed_out";
  }
  return "unknown";
}

PlanStatus planStatusOf(bool found, bool timed_out, bool start_escaped, bool goal_moved) {
  if (!found) return timed_out ? PlanStatus::kTimedOut : PlanStatus::kNoPath;
  if (start_escaped) return PlanStatus::kStartBlocked;
  if (goal_moved) return PlanStatus::kGoalMoved;
  return PlanStatus::kOk;
}

}  // namespace navbench::planner
