#include "navbench/coach/coach.hpp"

#include <sstream>

#include "navbench/coach/assignment.hpp"

namespace navbench::coach {

const char* taskEventName(TaskEventKind kind) {
  switch (kind) {
    case TaskEventKind::kStart: return "START";
    case TaskEventKind::kTargetChange: return "TARGET_CHANGE";
    case TaskEventKind::kFinish: return "FINISH";
    case TaskEventKind::kTimeout: return "TIMEOUT";
    case TaskEventKind::kHaltCut: return "HALT_CUT";
    case TaskEventKind::kCancel: return "CANCEL";
    case TaskEventKind::kDone: return "SCENARIO_DONE";
  }
  return "?";
}

std::string CoachSummary::text() const {
  std::ostringstream out;
  out << total << " tasks: " << finished << " finished, " << timed_out << " timed out, "
      << halt_cut << " cut by HALT";
  if (cancelled > 0) out << ", " << cancelled << " cancelled";
  return out.str();
}

namespace {
// Obstacle robots (swaps, attackers) get this long before their task is given up.
constexpr double kObstacleTimeoutS = 15.0;
}  // namespace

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
    case Phase::kSetupPending: {
      SetupOrder setup;
      setup.realism = scenario_.realism;
      setup.placements = scenario_.robots;
      setup.ball_m = scenario_.ball_m;
      out.setup = setup;
      // The referee may start in HALT; the run needs a running game.
      out.referee.push_back(RefereeCommand::kStart);
      setup_sent_s_ = now_s;
      phase_ = Phase::kSettling;
      break;
    }
    case Phase::kSettling: {
      std::string unsettled;
      for (const auto& placement : scenario_.robots) {
        const RobotObservation* seen = observed(placement.robot);
        const bool ok = seen != nullptr &&
                        (seen->position_m - placement.pose.position_m).norm() <=
                            config_.settle_distance_m &&
                        seen->velocity_mps.norm() <= config_.settle_speed_mps;
        if (!ok) {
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
      }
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
      break;
    }
    case Phase::kRunning:
      runCycle(now_s, out);
      break;
    case Phase::kDone:
      break;
  }
  return out;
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
  if (allDone()) {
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

bool Coach::timedOut(const ActiveTask& task, double now_s) const {
  return now_s - task.started_s > task.timeout_s + 1e-9;
}

void Coach::stepSequences(double now_s, CoachOutput& out) {
  for (auto& sequence : sequences_) {
    if (sequence.active) {
      ActiveTask& task = *sequence.active;
      const std::size_t applied = static_cast<std::size_t>(task.target_index);
      const bool last_target = applied >= task.task->changes.size();
      if (task.finish_reported && last_target) {
        endTask(task, TaskEventKind::kFinish, now_s, "", out);
        sequence.active.reset();
      } else if (timedOut(task, now_s)) {
        std::ostringstream why;
        why << "no Finish within " << task.timeout_s << " s";
        endTask(task, TaskEventKind::kTimeout, now_s, why.str(), out);
        sequence.active.reset();
      } else if (!last_target &&
                 now_s - task.target_issued_s >= task.task->changes[applied].after_s - 1e-9) {
        changeTarget(task, task.task->changes[applied].target, now_s, out);
      }
    }
    if (!sequence.active && sequence.next < sequence.robot->tasks.size()) {
      const Task& spec = sequence.robot->tasks[sequence.next++];
      ActiveTask task;
      task.id = next_task_id_++;
      task.robot = sequence.robot->robot;
      task.measured = true;
      task.target = spec.target;
      task.timeout_s = spec.timeout_s;
      task.avoid_defense_areas = spec.avoid_defense_areas;
      task.task = &spec;
      issue(task, now_s, out);
      sequence.active = task;
    }
  }
}

void Coach::stepSwaps(double run_s, double now_s, CoachOutput& out) {
  for (auto it = obstacle_tasks_.begin(); it != obstacle_tasks_.end();) {
    ActiveTask& task = it->second;
    if (task.finish_reported) {
      endTask(task, TaskEventKind::kFinish, now_s, "", out);
      it = obstacle_tasks_.erase(it);
    } else if (timedOut(task, now_s)) {
      endTask(task, TaskEventKind::kTimeout, now_s, "obstacle robot did not arrive", out);
      it = obstacle_tasks_.erase(it);
    } else {
      ++it;
    }
  }
  if (scenario_.others != OthersBehaviour::kSwap) return;
  const double since_last_s = run_s - last_swap_run_s_;
  last_swap_run_s_ = run_s;
  if (game_ == GameState::kHalt) {
    // The swap clock pauses with the game, so START does not release a burst of swaps.
    next_swap_at_run_s_ += since_last_s;
    return;
  }
  const auto& swaps = scenario_.swaps.swaps;
  while (next_swap_ < swaps.size() && run_s >= next_swap_at_run_s_ - 1e-9) {
    const Swap& swap = swaps[next_swap_];
    std::swap(homes_[swap.a], homes_[swap.b]);
    for (const RobotKey& robot : {swap.a, swap.b}) {
      reassignObstacle(robot, homes_[robot], now_s, "superseded by a new swap", out);
    }
    ++next_swap_;
    if (next_swap_ == swaps.size() && scenario_.swaps.repeat) next_swap_ = 0;
    if (next_swap_ < swaps.size()) next_swap_at_run_s_ += swaps[next_swap_].after_s;
  }
}

void Coach::reassignObstacle(const RobotKey& robot, const Vec2& target_m, double now_s,
                             const char* reason, CoachOutput& out) {
  const auto running = obstacle_tasks_.find(robot);
  if (running != obstacle_tasks_.end()) {
    endTask(running->second, TaskEventKind::kCancel, now_s, reason, out);
    obstacle_tasks_.erase(running);
  }
  ActiveTask task;
  task.id = next_task_id_++;
  task.robot = robot;
  task.measured = false;
  task.target.position_m = target_m;
  task.timeout_s = kObstacleTimeoutS;
  issue(task, now_s, out);
  obstacle_tasks_[robot] = task;
}

void Coach::startWave(double now_s, CoachOutput& out) {
  const MarkingSetup& m = *scenario_.marking;
  const std::vector<Vec2>& points = m.waves[wave_];
  for (std::size_t j = 0; j < m.attackers.size(); ++j) {
    reassignObstacle(m.attackers[j], points[j], now_s, "superseded by the next wave", out);
  }
  attacker_arrived_.assign(m.attackers.size(), false);
  wave_active_ = true;
}

void Coach::stepMarking(double now_s, CoachOutput& out) {
  if (!scenario_.marking) return;
  const MarkingSetup& m = *scenario_.marking;
  const FieldGeometry& field = scenario_.field;
  bool new_wave = false;
  if (!wave_active_) {
    if (wave_ >= m.waves.size()) return;
    startWave(now_s, out);
    new_wave = true;
  }
  // Marking points follow the attackers as they really are, every cycle.
  std::vector<Vec2> points;
  bool arrived = true;
  for (std::size_t j = 0; j < m.attackers.size(); ++j) {
    const Vec2 attacker = positionOf(m.attackers[j]);
    points.push_back(markingPoint(field, Team::kBlue, attacker, m.mark_distance_m,
                                  field.robot_radius_m + 0.02));
    // An attacker has arrived when it stands at its point, or when its task has ended
    // (its planner reported Finish, or it timed out); once arrived, a nudge by a defender
    // does not hold the wave up.
    const RobotObservation* seen = observed(m.attackers[j]);
    const bool at_point =
        seen != nullptr &&
        (seen->position_m - m.waves[wave_][j]).norm() <= config_.arrived_distance_m &&
        seen->velocity_mps.norm() <= config_.arrived_speed_mps;
    const bool task_over = !new_wave && obstacle_tasks_.count(m.attackers[j]) == 0;
    if (at_point || task_over) attacker_arrived_[j] = true;
    arrived = arrived && attacker_arrived_[j];
  }
  std::vector<Vec2> defenders;
  for (const auto& robot : m.defenders) defenders.push_back(positionOf(robot));
  const std::vector<int> assignment = assignDefenders(defenders, points);
  bool any_active = false;
  for (std::size_t i = 0; i < m.defenders.size(); ++i) {
    std::optional<ActiveTask>& slot = defender_tasks_[i];
    Pose target;
    target.position_m = points[static_cast<std::size_t>(assignment[i])];
    if (new_wave) {
      ActiveTask task;
      task.id = next_task_id_++;
      task.robot = m.defenders[i];
      task.measured = true;
      task.target = target;
      task.timeout_s = m.task_timeout_s;
      issue(task, now_s, out);
      slot = task;
      any_active = true;
      continue;
    }
    if (!slot) continue;
    ActiveTask& task = *slot;
    if (task.finish_reported && arrived) {
      endTask(task, TaskEventKind::kFinish, now_s, "", out);
      slot.reset();
    } else if (timedOut(task, now_s)) {
      std::ostringstream why;
      why << "no Finish on the marking point within " << task.timeout_s << " s";
      endTask(task, TaskEventKind::kTimeout, now_s, why.str(), out);
      slot.reset();
    } else {
      if ((target.position_m - task.target.position_m).norm() > m.retarget_threshold_m) {
        changeTarget(task, target, now_s, out);
      }
      any_active = true;
    }
  }
  if (!any_active) {
    wave_active_ = false;
    ++wave_;
  }
}

void Coach::issue(ActiveTask& task, double now_s, CoachOutput& out) {
  task.started_s = now_s;
  task.target_issued_s = now_s;
  task.target_index = 0;
  task.finish_reported = false;
  NavOrder order;
  order.task_id = task.id;
  order.robot = task.robot;
  order.target = task.target;
  order.avoid_defense_areas = task.avoid_defense_areas;
  order.max_speed_mps = scenario_.limits.vmax_mps;
  out.orders.push_back(order);
  emit(task, TaskEventKind::kStart, now_s, "", out);
}

void Coach::changeTarget(ActiveTask& task, const Pose& target, double now_s, CoachOutput& out) {
  task.target = target;
  ++task.target_index;
  task.target_issued_s = now_s;
  task.finish_reported = false;
  NavOrder order;
  order.task_id = task.id;
  order.robot = task.robot;
  order.target = task.target;
  order.avoid_defense_areas = task.avoid_defense_areas;
  order.max_speed_mps = scenario_.limits.vmax_mps;
  out.orders.push_back(order);
  emit(task, TaskEventKind::kTargetChange, now_s, "", out);
}

void Coach::endTask(ActiveTask& task, TaskEventKind kind, double now_s, const std::string& detail,
                    CoachOutput& out) {
  if (kind != TaskEventKind::kFinish) {
    NavOrder order;
    order.task_id = task.id;
    order.robot = task.robot;
    order.cancel = true;
    order.target = task.target;
    out.orders.push_back(order);
  }
  emit(task, kind, now_s, detail, out);
  if (task.measured) {
    switch (kind) {
      case TaskEventKind::kFinish: ++summary_.finished; break;
      case TaskEventKind::kTimeout: ++summary_.timed_out; break;
      case TaskEventKind::kHaltCut: ++summary_.halt_cut; break;
      case TaskEventKind::kCancel: ++summary_.cancelled; break;
      default: break;
    }
  }
  task.id = -1;
}

void Coach::emit(const ActiveTask& task, TaskEventKind kind, double now_s,
                 const std::string& detail, CoachOutput& out) const {
  TaskEvent event;
  event.time_s = now_s;
  event.task_id = task.id;
  event.kind = kind;
  event.robot = task.robot;
  event.measured = task.measured;
  event.target_index = task.target_index;
  event.robot_m = positionOf(task.robot);
  event.target = task.target;
  event.detail = detail;
  out.events.push_back(event);
}

const RobotObservation* Coach::observed(const RobotKey& robot) const {
  const auto it = robots_.find(robot);
  return it == robots_.end() ? nullptr : &it->second;
}

Vec2 Coach::positionOf(const RobotKey& robot) const {
  if (const RobotObservation* seen = observed(robot)) return seen->position_m;
  // Not seen this cycle (e.g. knocked over): fall back to where it was placed.
  const RobotPlacement* placement = scenario_.placementOf(robot);
  return placement != nullptr ? placement->pose.position_m : Vec2::Zero();
}

bool Coach::allDone() const {
  for (const auto& sequence : sequences_) {
    if (sequence.active || sequence.next < sequence.robot->tasks.size()) return false;
  }
  if (scenario_.marking && (wave_active_ || wave_ < scenario_.marking->waves.size())) return false;
  return true;
}

}  // namespace navbench::coach
