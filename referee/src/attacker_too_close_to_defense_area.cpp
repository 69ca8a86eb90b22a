#include "navbench/referee/attacker_too_close_to_defense_area.hpp"

#include <algorithm>

namespace navbench::referee {

AttackerTooCloseToDefenseArea::AttackerTooCloseToDefenseArea(
    AttackerTooCloseToDefenseAreaConfig config)
    : config_(config) {}

bool AttackerTooCloseToDefenseArea::activeIn(GamePhase phase) const {
  return phase == GamePhase::kStop;
}

void AttackerTooCloseToDefenseArea::reset() {
  stoppage_since_s_.reset();
  reported_.clear();
}

std::vector<GameEvent> AttackerTooCloseToDefenseArea::update(const FrameFacts& facts) {
  if (stoppage_since_s_ != facts.phase_since_s) {
    stoppage_since_s_ = facts.phase_since_s;
    reported_.clear();
  }
  std::vector<GameEvent> events;
  if (!(facts.timeInPhase_s() > config_.grace_s)) return events;
  const double radius_m = facts.robot_radius_m;
  for (const RobotFacts& robot : facts.robots) {
    const double e_m = robot.opponentAreaE();
    if (!(e_m > -(radius_m + config_.margin_m))) continue;
    if (!reported_.insert(robot.key).second) continue;
    GameEvent event;
    event.type = GameEventType::kAttackerTooCloseToDefenseArea;
    event.time_s = facts.time_s;
    event.by_team = robot.key.team;
    event.violator = robot.key;
    event.location = robot.position_m;
    event.invasion_depth_m = std::max(0.0, e_m + radius_m);
    event.fully_inside = e_m >= radius_m;
    event.speed_mps = robot.speed_mps;
    events.push_back(event);
  }
  return events;
}

}  // namespace navbench::referee
