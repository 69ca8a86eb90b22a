#include "navbench/referee/halt_motion.hpp"

namespace navbench::referee {

HaltMotion::HaltMotion(HaltMotionConfig config) : config_(config) {}

bool HaltMotion::activeIn(GamePhase phase) const { return phase == GamePhase::kHalt; }

void HaltMotion::reset() {
  halt_since_s_.reset();
  reported_.clear();
}

std::vector<GameEvent> HaltMotion::update(const FrameFacts& facts) {
  if (halt_since_s_ != facts.phase_since_s) {
    halt_since_s_ = facts.phase_since_s;
    reported_.clear();
  }
  std::vector<GameEvent> events;
  if (!(facts.timeInPhase_s() > config_.grace_s)) return events;
  for (const RobotFacts& robot : facts.robots) {
    if (!(robot.speed_mps > config_.speed_threshold_mps)) continue;
    if (!reported_.insert(robot.key).second) continue;
    GameEvent event;
    event.type = GameEventType::kHaltMotion;
    event.time_s = facts.time_s;
    event.by_team = robot.key.team;
    event.violator = robot.key;
    event.location = robot.position_m;
    event.speed_mps = robot.speed_mps;
    events.push_back(event);
  }
  return events;
}

}  // namespace navbench::referee
