// The obstacle robots: swaps (scene 3) and marking (the attackers, and the defenders'
// tasks toward their assigned marking points).

#include <sstream>

#include "navbench/coach/assignment.hpp"
#include "navbench/coach/coach.hpp"

namespace navbench::coach {

namespace {
// Obstacle robots (swaps, attackers) get this long before their task is given up.
constexpr double kObstacleTimeoutS = 15.0;
}  // namespace

void Coach::stepSwaps(double run_s, double now_s, CoachOutput& out) {
  for (auto it = obstacle_tasks_.begin(); it != obstacle_tasks_.end();) {
    ActiveTask& task = it->second;
    if (reached(task)) {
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
  bool new_wave = false;
  if (!wave_active_) {
    if (wave_ >= m.waves.size()) return;
    startWave(now_s, out);
    new_wave = true;
  }
  std::vector<Vec2> points;
  const bool arrived = updateAttackers(new_wave, points);
  std::vector<Vec2> defenders;
  for (const auto& robot : m.defenders) defenders.push_back(positionOf(robot));
  const std::vector<int> assignment = assignDefenders(defenders, points);
  bool any_active = false;
  for (std::size_t i = 0; i < m.defenders.size(); ++i) {
    Pose target;
    target.position_m = points[static_cast<std::size_t>(assignment[i])];
    if (stepDefender(i, target, new_wave, arrived, now_s, out)) any_active = true;
  }
  if (!any_active) {
    wave_active_ = false;
    ++wave_;
  }
}

bool Coach::updateAttackers(bool new_wave, std::vector<Vec2>& points) {
  const MarkingSetup& m = *scenario_.marking;
  const FieldGeometry& field = scenario_.field;
  bool arrived = true;
  for (std::size_t j = 0; j < m.attackers.size(); ++j) {
    const Vec2 attacker = positionOf(m.attackers[j]);
    points.push_back(
        markingPoint(field, Team::kBlue, attacker, m.mark_distance_m, field.robot_radius_m + 0.02));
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
  return arrived;
}

bool Coach::stepDefender(std::size_t i, const Pose& target, bool new_wave, bool arrived,
                         double now_s, CoachOutput& out) {
  const MarkingSetup& m = *scenario_.marking;
  std::optional<ActiveTask>& slot = defender_tasks_[i];
  if (new_wave) {
    ActiveTask task;
    task.id = next_task_id_++;
    task.robot = m.defenders[i];
    task.measured = true;
    task.target = target;
    task.timeout_s = m.task_timeout_s;
    issue(task, now_s, out);
    slot = task;
    return true;
  }
  if (!slot) return false;
  ActiveTask& task = *slot;
  if (arrived && reached(task)) {
    endTask(task, TaskEventKind::kFinish, now_s, "", out);
    slot.reset();
    return false;
  }
  if (timedOut(task, now_s)) {
    std::ostringstream why;
    why << "no Finish on the marking point within " << task.timeout_s << " s";
    endTask(task, TaskEventKind::kTimeout, now_s, why.str(), out);
    slot.reset();
    return false;
  }
  if ((target.position_m - task.target.position_m).norm() > m.retarget_threshold_m) {
    changeTarget(task, target, now_s, out);
  }
  return true;
}

}  // namespace navbench::coach
