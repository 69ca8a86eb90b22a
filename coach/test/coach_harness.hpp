#pragma once
// Drives a Coach with a fake clock: the test owns time and the robot positions.

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "navbench/coach/coach.hpp"

namespace navbench::coach::test_helpers {

inline constexpr double kDt = 1.0 / 60.0;

inline const std::string kTwoTasks = R"(format: navbench-scenario/1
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

inline RobotKey blue(int id) { return RobotKey{Team::kBlue, id}; }
inline RobotKey yellow(int id) { return RobotKey{Team::kYellow, id}; }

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

inline std::vector<TaskEvent> eventsOf(const std::vector<CoachOutput>& outs) {
  std::vector<TaskEvent> events;
  for (const auto& out : outs) events.insert(events.end(), out.events.begin(), out.events.end());
  return events;
}

}  // namespace navbench::coach::test_helpers
