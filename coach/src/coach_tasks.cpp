// The measured robots' task sequences and every task's lifecycle: issue, target change,
// end (finish, timeout, HALT cut, cancel) with its events and counts.

#include <sstream>

#include "navbench/coach/coach.hpp"

namespace navbench::coach {

bool Coach::timedOut(const ActiveTask& task, double now_s) const {
  return now_s - task.started_s > task.timeout_s + 1e-9;
}

bool Coach::reached(const ActiveTask& task) const {
  if (task.finish_reported) return true;
  if (!config_.finish_on_arrival) return false;
  const RobotObservation* seen = observed(task.robot);
  return seen != nullptr &&
         (seen->position_m - task.target.position_m).norm() <= config_.arrived_distance_m &&
         seen->velocity_mps.norm() <= config_.arrived_speed_mps;
}

void Coach::stepSequences(double now_s, CoachOutput& out) {
  for (auto& sequence : sequences_) {
    if (sequence.active) {
      ActiveTask& task = *sequence.active;
      const std::size_t applied = static_cast<std::size_t>(task.target_index);
      const bool last_target = applied >= task.task->changes.size();
      if (last_target && reached(task)) {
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
      case TaskEventKind::kFinish:
        ++summary_.finished;
        break;
      case TaskEventKind::kTimeout:
        ++summary_.timed_out;
        break;
      case TaskEventKind::kHaltCut:
        ++summary_.halt_cut;
        break;
      case TaskEventKind::kCancel:
        ++summary_.cancelled;
        break;
      default:
        break;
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
