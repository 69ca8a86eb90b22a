#include "navbench/planner/plan_status.hpp"

#include <gtest/gtest.h>

#include <string>

namespace navbench::planner {
namespace {

TEST(PlanStatus, AFailureWinsThenABlockedStartThenAMovedGoal) {
  // (found, timed_out, start_escaped, goal_moved)
  EXPECT_EQ(planStatusOf(true, false, false, false), PlanStatus::kOk);
  EXPECT_EQ(planStatusOf(true, false, false, true), PlanStatus::kGoalMoved);
  EXPECT_EQ(planStatusOf(true, false, true, false), PlanStatus::kStartBlocked);
  EXPECT_EQ(planStatusOf(true, false, true, true), PlanStatus::kStartBlocked);
  EXPECT_EQ(planStatusOf(false, false, true, true), PlanStatus::kNoPath);
  EXPECT_EQ(planStatusOf(false, true, false, false), PlanStatus::kTimedOut);
  // A timeout only counts when nothing was found.
  EXPECT_EQ(planStatusOf(true, true, false, false), PlanStatus::kOk);
}

TEST(PlanStatus, NamesAndTheWireValues) {
  EXPECT_EQ(std::string(planStatusName(PlanStatus::kOk)), "ok");
  EXPECT_EQ(std::string(planStatusName(PlanStatus::kNoPath)), "no_path");
  EXPECT_EQ(std::string(planStatusName(PlanStatus::kStartBlocked)), "start_blocked");
  EXPECT_EQ(std::string(planStatusName(PlanStatus::kGoalMoved)), "goal_moved");
  EXPECT_EQ(std::string(planStatusName(PlanStatus::kTimedOut)), "timed_out");
  // nav_telemetry_t's PLAN_* constants (lcmtypes/nav_telemetry_t.lcm).
  EXPECT_EQ(static_cast<int>(PlanStatus::kOk), 0);
  EXPECT_EQ(static_cast<int>(PlanStatus::kNoPath), 1);
  EXPECT_EQ(static_cast<int>(PlanStatus::kStartBlocked), 2);
  EXPECT_EQ(static_cast<int>(PlanStatus::kGoalMoved), 3);
  EXPECT_EQ(static_cast<int>(PlanStatus::kTimedOut), 4);
}

}  // namespace
}  // namespace navbench::planner
