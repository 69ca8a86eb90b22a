// The task sequencer against a fake clock: setup and settling, measured tasks with
// their changes, timeouts, the referee schedule and HALT.

#include <gtest/gtest.h>

#include <algorithm>

#include "coach_harness.hpp"

namespace navbench::coach {
namespace {

using namespace test_helpers;  // NOLINT(google-build-using-namespace): shared helpers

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
  std::string text = kTwoTasks +
                     "referee:\n  - {at_s: 0.25, command: HALT}\n"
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

// serve-ssl: a team AI sends no NAV_TELEMETRY; the coach ends a task when the robot has
// arrived at the task's last target (within arrived_distance_m = 0.05 m, at rest).
TEST(Coach, FinishOnArrivalEndsATaskAtItsLastTargetOnly) {
  CoachConfig config;
  config.finish_on_arrival = true;
  Harness h(kTwoTasks, config);
  h.startRun();
  h.at[blue(0)] = Vec2(1.0, 0.0);  // at the first target, but changes are pending
  std::vector<TaskEvent> events = eventsOf(h.runUntil(0.6));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].kind, TaskEventKind::kTargetChange);
  h.at[blue(0)] = Vec2(0.06, 1.0);  // 6 cm short of the last target (0, 1): not there
  EXPECT_TRUE(h.tick().events.empty());
  h.at[blue(0)] = Vec2(0.04, 1.0);  // 4 cm: arrived
  const CoachOutput out = h.tick();
  ASSERT_EQ(out.events.size(), 2u);
  EXPECT_EQ(out.events[0].kind, TaskEventKind::kFinish);
  EXPECT_EQ(out.events[0].task_id, 1);
  EXPECT_DOUBLE_EQ(out.events[0].robot_m.x(), 0.04);
  EXPECT_EQ(out.events[1].kind, TaskEventKind::kStart);
  EXPECT_EQ(h.coach.summary().finished, 1);
}

TEST(Coach, ArrivalAloneDoesNotFinishWithoutTheOption) {
  Harness h(kTwoTasks);
  h.startRun();
  h.runUntil(0.6);
  h.at[blue(0)] = Vec2(0.0, 1.0);  // at the last target: only the planner's Finish counts
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(h.tick().events.empty());
  EXPECT_EQ(h.coach.summary().finished, 0);
}

}  // namespace
}  // namespace navbench::coach
