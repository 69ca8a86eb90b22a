#include "navbench/referee/bot_too_fast_in_stop.hpp"

namespace navbench::referee {

BotTooFastInStop::BotTooFastInStop(BotTooFastInStopConfig config) : config_(config) {}

bool BotTooFastInStop::activeIn(GamePhase phase) const { return phase == GamePhase::kStop; }

void BotTooFastInStop::reset() {
  stoppage_since_s_.reset();
  too_fast_since_s_.clear();
  reported_.clear();
}

std::vector<GameEvent> BotTooFastInStop::update(const FrameFacts& facts) {
  if (stoppage_since_s_ != facts.phase_since_s) {
    stoppage_since_s_ = facts.phase_since_s;
    too_fast_since_s_.clear();
    reported_.clear();
  }
  std::vector<GameEvent> events;
  if (!(facts.timeInPhase_s() > config_.grace_s)) return events;
  for (const RobotFacts& robot : facts.robots) {
    if (!(robot.speed_mps > config_.speed_limit_mps)) {
      too_fast_since_s_.erase(robot.key);
      continue;
    }
    // A robot missing from a frame keeps its start time: a dropped vision frame is no
    // proof that it slowed down.
    const double since_s = too_fast_since_s_.emplace(robot.key, facts.time_s).first->second;
    if (!(facts.time_s - since_s > config_.persistence_s)) continue;
    if (!reported_.insert(robot.key).second) continue;
    GameEvent event;
    event.type = GameEventType::kBotTooFastInStop;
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
