// The task sequencer against a fake clock: the test owns time and the robot positions.

#include <gtest/gtest.h>

#include <algorithm>

#include "navbench/coach/coach.hpp"

namespace navbench::coach {
namespace {

constexpr double kDt = 1.0 / 60.0;

const std::string kTwoTasks = R"(format: navbench-scenario/1
name: two
seed: 1
field: {division: B}
task_timeout_s: 5
robots:
  - {robot: blue 0, at: [0.0, 0.0]}
  - {robot: yellow 2, at: [2.0, 2.0]}
others: static
measured:
  - robot: blue 0
    tasks:
      - start: [0.0, 0.0]
        target: [1.0, 0.0]
        changes:
          - {after_s: 0.2, target: [1.0, 1.0]}
          - {after_s: 0.3, target: [0.0, 1.0]}
      - {start: [0.0, 1.0], target: [-1.0, 1.0], timeout_s: 2}
)";

RobotKey blue(int id) { return RobotKey{Team::kBlue, id}; }
RobotKey yellow(int id) { return RobotKey{Team::kYellow, id}; }

// Drives a Coach with a fake clock; robots stay where the test puts them.
class Harness {
 public:
  explicit Harness(const std::string& text, CoachConfig config = {})
      : coach(parseScenario(text, "test.yaml"), config) {
    for (const auto& p : coach.scenario().robots) at[p.robot] = p.pose.position_m;
  }

  CoachOutput tick() {
    std::vector<RobotObservation> robots;
    for (const auto& [key, position] : at) {
      RobotObservation seen;
      seen.robot = key;
      seen.position_m = position;
      robots.push_back(seen);
    }
    CoachOutput out = coach.step(now, robots);
    now += kDt;
    return out;
  }

  // Setup frame, then frames until the run starts; returns the frame that started it.
  CoachOutput startRun() {
    CoachOutput setup = tick();
    EXPECT_TRUE(setup.setup.has_value());
    for (int i = 0; i < 100; ++i) {
      CoachOutput out = tick();
      if (coach.runTime(now - kDt) >= 0.0) return out;
    }
    ADD_FAILURE() << "run never started";
    return {};
  }

  // Runs frames until `until_run_s` of run time; collects the outputs.
  std::vector<CoachOutput> runUntil(double until_run_s) {
    std::vector<CoachOutput> outs;
    while (coach.runTime(now) < until_run_s - 1e-9) outs.push_back(tick());
    return outs;
  }

  void finish(std::int64_t task_id, const Vec2& goal, RobotKey robot = RobotKey{}) {
    PlannerReport report;
    report.robot = robot;
    report.task_id = task_id;
    report.finished = true;
    report.goal_m = goal;
    coach.onPlannerReport(report);
  }

  Coach coach;
  double now = 10.0;  // the sim does not start at zero when the coach joins late
  std::map<RobotKey, Vec2> at;
};

std::vector<TaskEvent> eventsOf(const std::vector<CoachOutput>& outs) {
  std::vector<TaskEvent> events;
  for (const auto& out : outs) events.insert(events.end(), out.events.begin(), out.events.end());
  return events;
}

TEST(Coach, SetupPlacesEveryRobotAndWaitsForThemToSettle) {
  Harness h(kTwoTasks);
  const CoachOutput setup = h.tick();
  ASSERT_TRUE(setup.setup.has_value());
  EXPECT_TRUE(setup.setup->reset);
  EXPECT_EQ(setup.setup->placements.size(), 2u);
  EXPECT_EQ(setup.referee, (std::vector<RefereeCommand>{RefereeCommand::kStart}));
  EXPECT_TRUE(setup.orders.empty());
  // settle_hold_s = 0.1 s: six frames at rest after the first settled one
  int frames = 0;
  CoachOutput out;
  do {
    out = h.tick();
    ++frames;
  } while (out.orders.empty() && frames < 50);
  EXPECT_EQ(frames, 7);
  ASSERT_EQ(out.orders.size(), 1u);
  EXPECT_EQ(out.orders[0].task_id, 1);
  EXPECT_FALSE(out.orders[0].cancel);
  EXPECT_DOUBLE_EQ(out.orders[0].target.position_m.x(), 1.0);
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].kind, TaskEventKind::kStart);
  EXPECT_TRUE(out.events[0].measured);
}

TEST(Coach, SetupFailsClearlyWhenARobotNeverArrives) {
  CoachConfig config;
  config.settle_timeout_s = 0.5;
  Harness h(kTwoTasks, config);
  h.at.erase(yellow(2));
  h.tick();
  try {
    for (int i = 0; i < 60; ++i) h.tick();
    FAIL() << "no failure";
  } catch (const CoachFailure& error) {
    EXPECT_NE(std::string(error.what()).find("yellow 2 (not seen)"), std::string::npos)
        << error.what();
  }
}

TEST(Coach, TargetChangesAtTheirTimesThenFinishThenNextTask) {
  Harness h(kTwoTasks);
  h.startRun();
  const double t0 = h.coach.runTime(h.now - kDt);  // run time of the first task's start
  EXPECT_DOUBLE_EQ(t0, 0.0);
  // a Finish for the first target does not end the task while changes are pending
  h.finish(1, Vec2(1.0, 0.0));
  std::vector<TaskEvent> events = eventsOf(h.runUntil(0.6));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, TaskEventKind::kTargetChange);
  EXPECT_EQ(events[0].target_index, 1);
  EXPECT_NEAR(h.coach.runTime(events[0].time_s), 0.2, kDt);  // first frame at/after 0.2 s
  EXPECT_GE(h.coach.runTime(events[0].time_s), 0.2 - 1e-9);
  EXPECT_EQ(events[1].kind, TaskEventKind::kTargetChange);
  EXPECT_EQ(events[1].target_index, 2);
  // the second change counts from the first change, not from the start
  EXPECT_NEAR(events[1].time_s - events[0].time_s, 0.3, kDt);
  EXPECT_DOUBLE_EQ(events[1].target.position_m.y(), 1.0);
  // a stale Finish for an old goal is ignored; the real one ends the task
  h.finish(1, Vec2(1.0, 1.0));
  EXPECT_TRUE(h.tick().events.empty());
  h.finish(1, Vec2(0.0, 1.0));
  const CoachOutput out = h.tick();
  ASSERT_EQ(out.events.size(), 2u);
  EXPECT_EQ(out.events[0].kind, TaskEventKind::kFinish);
  EXPECT_EQ(out.events[0].task_id, 1);
  EXPECT_EQ(out.events[1].kind, TaskEventKind::kStart);
  EXPECT_EQ(out.events[1].task_id, 2);
  EXPECT_EQ(h.coach.summary().finished, 1);
}

TEST(Coach, TimeoutCancelsTheTaskAndTheScenarioEnds) {
  Harness h(kTwoTasks);
  h.startRun();
  h.runUntil(0.6);
  h.finish(1, Vec2(0.0, 1.0));
  const CoachOutput second = h.tick();
  const double started = second.events.back().time_s;
  // task 2 has timeout_s 2: nothing happens until then
  std::vector<CoachOutput> outs;
  while (h.now <= started + 2.0 + 1e-9) outs.push_back(h.tick());
  EXPECT_TRUE(eventsOf(outs).empty());
  const CoachOutput out = h.tick();
  ASSERT_EQ(out.events.size(), 2u);
  EXPECT_EQ(out.events[0].kind, TaskEventKind::kTimeout);
  EXPECT_GT(out.events[0].time_s - started, 2.0);
  EXPECT_LE(out.events[0].time_s - started, 2.0 + kDt + 1e-9);
  ASSERT_EQ(out.orders.size(), 1u);
  EXPECT_TRUE(out.orders[0].cancel);
  EXPECT_EQ(out.orders[0].task_id, 2);
  EXPECT_EQ(out.events[1].kind, TaskEventKind::kDone);
  EXPECT_EQ(out.events[1].task_id, -1);
  EXPECT_TRUE(out.done);
  EXPECT_TRUE(h.coach.done());
  EXPECT_EQ(out.events[1].detail, "2 tasks: 1 finished, 1 timed out, 0 cut by HALT");
  EXPECT_TRUE(h.tick().events.empty());  // nothing after the end
}

TEST(Coach, ScheduledHaltCutsTheRunningTaskAndStartResumes) {
  std::string text = kTwoTasks + "referee:\n  - {at_s: 0.25, command: HALT}\n"
                                 "  - {at_s: 1.0, command: START}\n";
  Harness h(text);
  h.startRun();
  std::vector<CoachOutput> outs = h.runUntil(0.99);
  std::vector<TaskEvent> events = eventsOf(outs);
  // one target change at 0.2 s, then the cut at 0.25 s, then nothing while halted
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].kind, TaskEventKind::kHaltCut);
  EXPECT_EQ(events[1].task_id, 1);
  EXPECT_NE(events[1].detail.find("scheduled HALT at 0.25 s"), std::string::npos);
  bool halt_sent = false;
  for (const auto& out : outs) {
    if (std::find(out.referee.begin(), out.referee.end(), RefereeCommand::kHalt) !=
        out.referee.end()) {
      halt_sent = true;
      EXPECT_TRUE(std::any_of(out.orders.begin(), out.orders.end(),
                              [](const NavOrder& o) { return o.cancel && o.task_id == 1; }));
    }
  }
  EXPECT_TRUE(halt_sent);
  EXPECT_EQ(h.coach.summary().halt_cut, 1);
  // a Finish arriving for the cut task changes nothing
  h.finish(1, Vec2(1.0, 1.0));
  const CoachOutput resume = h.tick();
  EXPECT_EQ(resume.referee, (std::vector<RefereeCommand>{RefereeCommand::kStart}));
  ASSERT_EQ(resume.events.size(), 1u);
  EXPECT_EQ(resume.events[0].kind, TaskEventKind::kStart);
  EXPECT_EQ(resume.events[0].task_id, 2);
  EXPECT_EQ(h.coach.summary().finished, 0);
}

TEST(Coach, StopDoesNotCutTasks) {
  std::string text = kTwoTasks + "referee:\n  - {at_s: 0.1, command: STOP}\n";
  Harness h(text);
  h.startRun();
  const std::vector<TaskEvent> events = eventsOf(h.runUntil(0.3));
  ASSERT_EQ(events.size(), 1u);  // only the target change at 0.2 s
  EXPECT_EQ(events[0].kind, TaskEventKind::kTargetChange);
  EXPECT_EQ(h.coach.summary().halt_cut, 0);
}

TEST(Coach, HaltFromTheRefereeCutsToo) {
  Harness h(kTwoTasks);
  h.startRun();
  h.coach.onGameState(GameState::kRunning);
  h.tick();
  h.coach.onGameState(GameState::kHalt);
  const CoachOutput out = h.tick();
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].kind, TaskEventKind::kHaltCut);
  EXPECT_EQ(out.events[0].detail, "HALT from the referee");
  EXPECT_TRUE(h.tick().events.empty());
  h.coach.onGameState(GameState::kRunning);
  const CoachOutput resumed = h.tick();
  ASSERT_EQ(resumed.events.size(), 1u);
  EXPECT_EQ(resumed.events[0].task_id, 2);
}

TEST(Coach, RefereeStartingInHaltDoesNotCut) {
  Harness h(kTwoTasks);
  h.coach.onGameState(GameState::kHalt);  // referee's initial state before our START
  h.startRun();
  h.coach.onGameState(GameState::kHalt);
  EXPECT_TRUE(h.tick().events.empty());
  EXPECT_EQ(h.coach.summary().halt_cut, 0);
}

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
