#pragma once
// --serve with a scenario: the coach's running navigation tasks, for a team AI that takes
// part (navbench_tasks.proto, docs/ssl_protocols.md "Tasks for a team AI"). The board
// follows the coach's NAV_TASK orders and TASK_EVENT endings; the packet lists what runs.

#include <cstdint>
#include <map>

#include "navbench/ssl/types.hpp"
#include "navbench_tasks.pb.h"

namespace navbench::ssl {

/// One NAV_TASK, in navbench units (sim time in us).
struct TaskOrder {
  std::int64_t task_id = 0;
  RobotKey robot;
  bool cancel = false;
  Vec2 target_m = Vec2::Zero();
  double target_theta_rad = 0.0;
  bool avoid_defense_areas = true;
  double max_speed_mps = 0.0;
  std::int64_t utime = 0;
};

class TaskBoard {
 public:
  /// GO starts a task or moves its target (target_index + 1); CANCEL ends it. True when
  /// the list changed.
  bool order(const TaskOrder& order);
  /// A task ended (TASK_EVENT finish, timeout, HALT cut, cancel); true when it was running.
  bool ended(std::int64_t task_id);
  /// The scenario is over (TASK_EVENT SCENARIO_DONE): no task runs any more.
  void done();
  std::size_t size() const { return tasks_.size(); }

  /// The running tasks; times are sim seconds plus `clock_offset_s` (the detections' clock,
  /// DetectionEncoder::clockOffsetSeconds), `now_utime` the latest sim time.
  sslproto::NavbenchTaskList packet(std::int64_t now_utime, double clock_offset_s) const;

 private:
  struct Running {
    TaskOrder order;
    int target_index = 0;
  };
  std::map<std::int64_t, Running> tasks_;
  bool done_ = false;
};

}  // namespace navbench::ssl
