#include "navbench/ssl/task_out.hpp"

namespace navbench::ssl {

bool TaskBoard::order(const TaskOrder& order) {
  if (order.cancel) return tasks_.erase(order.task_id) > 0;
  auto it = tasks_.find(order.task_id);
  if (it == tasks_.end()) {
    tasks_[order.task_id] = Running{order, 0};
  } else {
    const bool moved = (it->second.order.target_m - order.target_m).norm() > 0.0 ||
                       it->second.order.target_theta_rad != order.target_theta_rad;
    if (moved) ++it->second.target_index;
    it->second.order = order;
  }
  return true;
}

bool TaskBoard::ended(std::int64_t task_id) { return tasks_.erase(task_id) > 0; }

void TaskBoard::done() {
  tasks_.clear();
  done_ = true;
}

sslproto::NavbenchTaskList TaskBoard::packet(std::int64_t now_utime, double clock_offset_s) const {
  sslproto::NavbenchTaskList list;
  list.set_t_sent(utimeToSeconds(now_utime) + clock_offset_s);
  if (done_) list.set_scenario_done(true);
  for (const auto& [id, running] : tasks_) {
    const TaskOrder& o = running.order;
    sslproto::NavbenchTask* task = list.add_tasks();
    task->set_task_id(static_cast<std::uint64_t>(id));
    task->mutable_robot()->set_id(static_cast<std::uint32_t>(o.robot.id));
    task->mutable_robot()->set_team(o.robot.team == Team::kBlue ? sslproto::BLUE
                                                                : sslproto::YELLOW);
    task->set_target_x(static_cast<float>(o.target_m.x()));
    task->set_target_y(static_cast<float>(o.target_m.y()));
    task->set_target_orientation(static_cast<float>(o.target_theta_rad));
    task->set_avoid_defense_areas(o.avoid_defense_areas);
    task->set_max_speed(static_cast<float>(o.max_speed_mps));
    task->set_t_issued(utimeToSeconds(o.utime) + clock_offset_s);
    task->set_target_index(static_cast<std::uint32_t>(running.target_index));
  }
  return list;
}

}  // namespace navbench::ssl
