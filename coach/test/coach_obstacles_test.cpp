// The obstacle robots against a fake clock (coach_obstacles.cpp): swaps and their
// clock, marking waves, the assignment, and when a defender's task may finish.

#include <gtest/gtest.h>

#include <algorithm>

#include "coach_harness.hpp"

namespace navbench::coach {
namespace {

using namespace test_helpers;  // NOLINT(google-build-using-namespace): shared helpers

const std::string kSwaps = R"(format: navbench-scenario/1
name: swaps
seed: 1
field: {division: B}
task_timeout_s: 5
robots:
  - {robot: blue 0, at: [0.0, 0.0]}
  - {robot: blue 1, at: [2.0, 2.0]}
  - {robot: yellow 0, at: [-2.0, -2.0]}
others: swap
measured:
  - robot: blue 0
    tasks:
      - {start: [0.0, 0.0], target: [1.0, 0.0]}
swaps:
  repeat: true
  schedule:
    - {after_s: 0.5, swap: [blue 1, yellow 0]}
)";

TEST(Coach, SwapsSendBothRobotsToEachOthersPlaceAndRepeat) {
  Harness h(kSwaps);
  h.startRun();
  std::vector<CoachOutput> outs = h.runUntil(0.51);
  std::vector<NavOrder> orders;
  for (const auto& out : outs) orders.insert(orders.end(), out.orders.begin(), out.orders.end());
  ASSERT_EQ(orders.size(), 2u);
  EXPECT_EQ(orders[0].robot, blue(1));
  EXPECT_DOUBLE_EQ(orders[0].target.position_m.x(), -2.0);
  EXPECT_EQ(orders[1].robot, yellow(0));
  EXPECT_DOUBLE_EQ(orders[1].target.position_m.x(), 2.0);
  const std::vector<TaskEvent> events = eventsOf(outs);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_FALSE(events[0].measured);
  // blue 1 arrives and reports; the repeat at 1.0 s sends both back home
  h.finish(orders[0].task_id, Vec2(-2.0, -2.0), blue(1));
  outs = h.runUntil(1.01);
  orders.clear();
  for (const auto& out : outs) orders.insert(orders.end(), out.orders.begin(), out.orders.end());
  // finish of blue 1 (no order); blue 1 home again; yellow 0's running swap is cancelled
  // and it is sent home too
  ASSERT_EQ(orders.size(), 3u);
  EXPECT_EQ(orders[0].robot, blue(1));
  EXPECT_DOUBLE_EQ(orders[0].target.position_m.x(), 2.0);
  EXPECT_TRUE(orders[1].cancel);
  EXPECT_EQ(orders[1].robot, yellow(0));
  EXPECT_FALSE(orders[2].cancel);
  EXPECT_DOUBLE_EQ(orders[2].target.position_m.x(), -2.0);
  const std::vector<TaskEvent> later = eventsOf(outs);
  EXPECT_EQ(later[0].kind, TaskEventKind::kFinish);
  EXPECT_FALSE(later[0].measured);
  EXPECT_EQ(h.coach.summary().finished, 0);  // obstacle tasks are not measured
}

TEST(Coach, SwapClockPausesDuringHalt) {
  // a second task, so the scenario is not over when the HALT cuts the first
  std::string text = kSwaps;
  const std::string first = "      - {start: [0.0, 0.0], target: [1.0, 0.0]}\n";
  text.insert(text.find(first) + first.size(), "      - {start: [1.0, 0.0], target: [0.0, 0.0]}\n");
  Harness h(text + "referee:\n  - {at_s: 0.2, command: HALT}\n  - {at_s: 1.0, command: START}\n");
  h.startRun();
  std::vector<CoachOutput> outs = h.runUntil(1.25);
  for (const auto& out : outs) {
    for (const auto& order : out.orders) EXPECT_FALSE(order.robot == blue(1)) << "swap in HALT";
  }
  // 0.5 s of swap clock: 0.2 s before the HALT and 0.3 s after the START at 1.0 s
  outs = h.runUntil(1.35);
  int swaps = 0;
  for (const auto& out : outs) {
    for (const auto& order : out.orders) swaps += order.robot == blue(1) ? 1 : 0;
  }
  EXPECT_EQ(swaps, 1);
}

const std::string kMarking = R"(format: navbench-scenario/1
name: mark
seed: 1
field: {division: B}
robots:
  - {robot: blue 0, at: [-3.0, 1.5]}
  - {robot: blue 1, at: [-3.0, -1.5]}
  - {robot: yellow 0, at: [-2.0, -1.0]}
  - {robot: yellow 1, at: [-2.0, 1.0]}
others: marking
marking:
  defenders: [blue 0, blue 1]
  attackers: [yellow 0, yellow 1]
  mark_distance_m: 0.5
  task_timeout_s: 3
  waves:
    - [[-2.5, -1.0], [-2.5, 1.0]]
)";

TEST(Coach, MarkingAssignsByTotalMovementFollowsAttackersAndWaitsForThem) {
  Harness h(kMarking);
  const CoachOutput first = h.startRun();
  // attackers get their wave points, defenders their marking points
  ASSERT_EQ(first.orders.size(), 4u);
  EXPECT_EQ(first.orders[0].robot, yellow(0));
  EXPECT_DOUBLE_EQ(first.orders[0].target.position_m.x(), -2.5);
  // the attackers still stand at their placements: yellow 1 at (-2, 1) is nearer blue 0
  // at (-3, 1.5); its marking point is 0.5 m from it toward (-4.5, 0)
  const NavOrder& blue0 = first.orders[2];
  EXPECT_EQ(blue0.robot, blue(0));
  const Vec2 toward = (Vec2(-4.5, 0.0) - Vec2(-2.0, 1.0)).normalized();
  EXPECT_NEAR((blue0.target.position_m - (Vec2(-2.0, 1.0) + 0.5 * toward)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(first.events[2].measured);
  // the attackers arrive; the marking points follow
  h.at[yellow(0)] = Vec2(-2.5, -1.0);
  h.at[yellow(1)] = Vec2(-2.5, 1.0);
  const CoachOutput moved = h.tick();
  ASSERT_EQ(moved.orders.size(), 2u);
  EXPECT_EQ(moved.orders[0].task_id, blue0.task_id);  // same task, new target
  ASSERT_EQ(moved.events.size(), 2u);
  EXPECT_EQ(moved.events[0].kind, TaskEventKind::kTargetChange);
  const Vec2 new_target = moved.orders[0].target.position_m;
  // attackers swap sides: the assignment follows so that nobody crosses the field
  h.at[yellow(0)] = Vec2(-2.5, 1.0);
  h.at[yellow(1)] = Vec2(-2.5, -1.0);
  const CoachOutput swapped = h.tick();
  ASSERT_EQ(swapped.orders.size(), 0u) << "same points, assignment by distance: no change";
  h.at[yellow(0)] = Vec2(-2.5, -1.0);
  h.at[yellow(1)] = Vec2(-2.5, 1.0);
  h.tick();
  h.finish(blue0.task_id, new_target, blue(0));
  h.finish(first.orders[3].task_id, moved.orders[1].target.position_m, blue(1));
  const CoachOutput done = h.tick();
  // both defenders finish; the attackers' tasks (never reported finished) are cancelled
  ASSERT_EQ(done.events.size(), 5u);
  EXPECT_EQ(done.events[0].kind, TaskEventKind::kFinish);
  EXPECT_EQ(done.events[1].kind, TaskEventKind::kFinish);
  EXPECT_EQ(done.events[2].kind, TaskEventKind::kCancel);
  EXPECT_FALSE(done.events[2].measured);
  EXPECT_EQ(done.events[4].kind, TaskEventKind::kDone);
  EXPECT_EQ(h.coach.summary().finished, 2);
}

TEST(Coach, MarkingFinishCountsOnlyOnceTheAttackersHaveArrived) {
  Harness h(kMarking);
  const CoachOutput first = h.startRun();
  h.finish(first.orders[2].task_id, first.orders[2].target.position_m, blue(0));
  const CoachOutput out = h.tick();  // attackers still at their placements
  EXPECT_TRUE(out.events.empty());
}

TEST(Coach, MarkingAttackerThatReportedFinishCountsAsArrivedEvenIfNudged) {
  Harness h(kMarking);
  std::map<RobotKey, std::pair<std::int64_t, Vec2>> current;  // last order per robot
  auto track = [&](const CoachOutput& out) {
    for (const auto& order : out.orders) {
      if (!order.cancel) current[order.robot] = {order.task_id, order.target.position_m};
    }
    return out;
  };
  track(h.startRun());
  // yellow 0 stands at its point; yellow 1's planner reports Finish, then a defender
  // nudges it 8 cm off its point (more than the 5 cm "at the point" distance)
  h.at[yellow(0)] = Vec2(-2.5, -1.0);
  h.at[yellow(1)] = Vec2(-2.5, 1.0);
  h.finish(current[yellow(1)].first, Vec2(-2.5, 1.0), yellow(1));
  track(h.tick());
  h.at[yellow(1)] = Vec2(-2.5, 1.08);
  track(h.tick());
  track(h.tick());
  // the defenders report Finish on their current marking points
  h.finish(current[blue(0)].first, current[blue(0)].second, blue(0));
  h.finish(current[blue(1)].first, current[blue(1)].second, blue(1));
  const CoachOutput done = track(h.tick());
  int finished = 0;
  for (const auto& e : done.events) finished += e.measured && e.kind == TaskEventKind::kFinish;
  EXPECT_EQ(finished, 2);
  EXPECT_TRUE(done.done);
}

}  // namespace
}  // namespace navbench::coach
