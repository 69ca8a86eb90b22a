// The coach's lifecycle: setup and settling, the cycle, the referee schedule and HALT.
// The measured sequences and the task lifecycle are in coach_tasks.cpp, the obstacle
// robots (swaps, marking) in coach_obstacles.cpp.

#include "navbench/coach/coach.hpp"

#include <sstream>

namespace navbench::coach {

const char* taskEventName(TaskEventKind kind) {
  switch (kind) {
    case TaskEventKind::kStart:
      return "START";
    case TaskEventKind::kTargetChange:
      return "TARGET_CHANGE";
    case TaskEventKind::kFinish:
      return "FINISH";
    case TaskEventKind::kTimeout:
      return "TIMEOUT";
    case TaskEventKind::kHaltCut:
      return "HALT_CUT";
    case TaskEventKind::kCancel:
      return "CANCEL";
    case TaskEventKind::kDone:
      return "SCENARIO_DONE";
  }
  return "?";
}

std::string CoachSummary::text() const {
  std::ostringstream out;
  out << total << " tasks: " << finished << " finished, " << timed_out << " timed out, " << halt_cut
      << " cut by HALT";
  if (cancelled > 0) out << ", " << cancelled << " cancelled";
  return out.str();
}

Coach::Coach(Scenario scenario, CoachConfig config)
    : scenario_(std::move(scenario)), config_(config) {
  summary_.total = scenario_.taskCount();
  for (const auto& robot : scenario_.measured) {
    Sequence sequence;
    sequence.robot = &robot;
    sequences_.push_back(sequence);
  }
  if (scenario_.marking) defender_tasks_.resize(scenario_.marking->defenders.size());
}

double Coach::runTime(double now_s) const {
  return phase_ == Phase::kRunning || phase_ == Phase::kDone ? now_s - run_start_s_ : -1.0;
}

void Coach::onPlannerReport(const PlannerReport& report) {
  if (!report.finished) return;
  auto mark = [&](std::optional<ActiveTask>& task) {
    if (task && task->id == report.task_id && task->robot == report.robot &&
        (report.goal_m - task->target.position_m).norm() <= config_.goal_match_m) {
      task->finish_reported = true;
    }
  };
  for (auto& sequence : sequences_) mark(sequence.active);
  for (auto& task : defender_tasks_) mark(task);
  const auto it = obstacle_tasks_.find(report.robot);
  if (it != obstacle_tasks_.end() && it->second.id == report.task_id &&
      (report.goal_m - it->second.target.position_m).norm() <= config_.goal_match_m) {
    it->second.finish_reported = true;
  }
}

void Coach::onGameState(GameState state) {
  if (state != GameState::kHalt) {
    seen_referee_running_ = true;
    if (game_ == GameState::kHalt && halted_externally_) {
      game_ = state;
      halted_externally_ = false;
    }
  } else if (last_referee_state_ != GameState::kHalt && seen_referee_running_ &&
             game_ != GameState::kHalt) {
    external_halt_pending_ = true;
  }
  last_referee_state_ = state;
}

CoachOutput Coach::step(double now_s, const std::vector<RobotObservation>& robots) {
  CoachOutput out;
  robots_.clear();
  for (const auto& robot : robots) robots_[robot.robot] = robot;
  switch (phase_) {
    case Phase::kSetupPending:
      sendSetup(now_s, out);
      break;
    case Phase::kSettling:
      settle(now_s, out);
      break;
    case Phase::kRunning:
      runCycle(now_s, out);
      break;
    case Phase::kDone:
      break;
  }
  return out;
}

void Coach::sendSetup(double now_s, CoachOutput& out) {
  SetupOrder setup;
  setup.realism = scenario_.realism;
  setup.placements = scenario_.robots;
  setup.ball_m = scenario_.ball_m;
  out.setup = setup;
  // The referee may start in HALT; the run needs a running game.
  out.referee.push_back(RefereeCommand::kStart);
  setup_sent_s_ = now_s;
  phase_ = Phase::kSettling;
}

void Coach::settle(double now_s, CoachOutput& out) {
  const std::string unsettled = unsettledRobots();
  if (unsettled.empty()) {
    if (settled_since_s_ < 0.0) settled_since_s_ = now_s;
    if (now_s - settled_since_s_ >= config_.settle_hold_s - 1e-9) startRun(now_s, out);
  } else {
    settled_since_s_ = -1.0;
    if (now_s - setup_sent_s_ > config_.settle_timeout_s) {
      throw CoachFailure("setup: robots not settled at their placements after " +
                         std::to_string(config_.settle_timeout_s) + " s: " + unsettled);
    }
  }
}

std::string Coach::unsettledRobots() const {
  std::string unsettled;
  for (const auto& placement : scenario_.robots) {
    const RobotObservation* seen = observed(placement.robot);
    const bool ok =
        seen != nullptr &&
        (seen->position_m - placement.pose.position_m).norm() <= config_.settle_distance_m &&
        seen->velocity_mps.norm() <= config_.settle_speed_mps;
    if (ok) continue;
    std::ostringstream why;
    why << robotRefName(placement.robot);
    if (seen == nullptr) {
      why << " (not seen)";
    } else {
      why << " (at " << seen->position_m.x() << ", " << seen->position_m.y() << ", speed "
          << seen->velocity_mps.norm() << " m/s)";
    }
    unsettled += (unsettled.empty() ? "" : ", ") + why.str();
  }
  return unsettled;
}

void Coach::startRun(double now_s, CoachOutput& out) {
  phase_ = Phase::kRunning;
  run_start_s_ = now_s;
  for (const auto& placement : scenario_.robots) {
    homes_[placement.robot] = placement.pose.position_m;
  }
  if (!scenario_.swaps.swaps.empty()) next_swap_at_run_s_ = scenario_.swaps.swaps[0].after_s;
  runCycle(now_s, out);
}

void Coach::runCycle(double now_s, CoachOutput& out) {
  const double run_s = now_s - run_start_s_;
  applyReferee(run_s, now_s, out);
  if (external_halt_pending_) {
    external_halt_pending_ = false;
    game_ = GameState::kHalt;
    halted_externally_ = true;
    haltCut(now_s, "HALT from the referee", out);
  }
  if (game_ != GameState::kHalt) {
    stepSequences(now_s, out);
    stepMarking(now_s, out);
  }
  stepSwaps(run_s, now_s, out);
  if (allDone()) finishScenario(now_s, out);
}

void Coach::finishScenario(double now_s, CoachOutput& out) {
  for (auto& [robot, task] : obstacle_tasks_) {
    if (task.id >= 0) endTask(task, TaskEventKind::kCancel, now_s, "end of the scenario", out);
  }
  obstacle_tasks_.clear();
  phase_ = Phase::kDone;
  TaskEvent done;
  done.time_s = now_s;
  done.task_id = -1;
  done.kind = TaskEventKind::kDone;
  done.measured = false;
  done.detail = summary_.text();
  out.events.push_back(done);
  out.done = true;
}

void Coach::applyReferee(double run_s, double now_s, CoachOutput& out) {
  while (next_referee_ < scenario_.referee.size() &&
         scenario_.referee[next_referee_].at_s <= run_s + 1e-9) {
    const RefereeEntry& entry = scenario_.referee[next_referee_++];
    out.referee.push_back(entry.command);
    halted_externally_ = false;
    if (entry.command == RefereeCommand::kHalt) {
      game_ = GameState::kHalt;
      std::ostringstream why;
      why << "scheduled HALT at " << entry.at_s << " s";
      haltCut(now_s, why.str(), out);
    } else {
      game_ = entry.command == RefereeCommand::kStop ? GameState::kStop : GameState::kRunning;
    }
  }
}

void Coach::haltCut(double now_s, const std::string& why, CoachOutput& out) {
  for (auto& sequence : sequences_) {
    if (sequence.active) {
      endTask(*sequence.active, TaskEventKind::kHaltCut, now_s, why, out);
      sequence.active.reset();
    }
  }
  bool any = false;
  for (auto& task : defender_tasks_) {
    if (task) {
      endTask(*task, TaskEventKind::kHaltCut, now_s, why, out);
      task.reset();
      any = true;
    }
  }
  if (any && wave_active_) {
    wave_active_ = false;
    ++wave_;
  }
}

}  // namespace navbench::coach
