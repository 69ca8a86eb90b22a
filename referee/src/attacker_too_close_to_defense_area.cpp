#include "navbench/referee/attacker_too_close_to_defense_area.hpp"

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
    events.push_back(areaEvent(GameEventType::kAttackerTooCloseToDefenseArea, robot, e_m, facts));
  }
  return events;
}

}  // namespace navbench::referee
