#include "navbench/referee/defense_area_invasion.hpp"

#include <algorithm>

namespace navbench::referee {

DefenseAreaInvasion::DefenseAreaInvasion(DefenseAreaInvasionConfig config) : config_(config) {}

bool DefenseAreaInvasion::activeIn(GamePhase phase) const {
  return phase == GamePhase::kRunning || phase == GamePhase::kStop;
}

void DefenseAreaInvasion::reset() { tracks_.clear(); }

bool DefenseAreaInvasion::counts(const RobotKey& robot, Team area_owner) const {
  const bool own = area_owner == robot.team;
  if (own && config_.areas == InvasionAreas::kOpponent) return false;
  if (!own && config_.areas == InvasionAreas::kOwn) return false;
  if (own && config_.keeperId(robot.team) == robot.id) return false;
  return true;
}

std::vector<GameEvent> DefenseAreaInvasion::update(const FrameFacts& facts) {
  const double radius_m = facts.robot_radius_m;
  std::vector<GameEvent> events;
  for (const RobotFacts& robot : facts.robots) {
    for (Team owner : {Team::kBlue, Team::kYellow}) {
      const auto key = std::make_pair(robot.key, owner);
      if (!counts(robot.key, owner)) {
        tracks_.erase(key);
        continue;
      }
      const double e_m = robot.areaE(owner);
      Track& track = tracks_[key];
      const double threshold_m =
          -radius_m + config_.tolerance_m - (track.inside ? config_.exit_hysteresis_m : 0.0);
      const bool inside = e_m > threshold_m;
      const bool entered = inside && !track.inside;
      const bool stayed_too_long =
          inside && track.inside &&
          facts.time_s - track.last_count_s >= config_.recount_period_s - kTimeTolerance_s;
      track.inside = inside;
      if (!entered && !stayed_too_long) continue;
      track.last_count_s = facts.time_s;

      events.push_back(areaEvent(GameEventType::kDefenseAreaInvasion, robot, e_m, facts));
    }
  }
  return events;
}

}  // namespace navbench::referee
