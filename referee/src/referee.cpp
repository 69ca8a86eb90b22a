#include "navbench/referee/referee.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace navbench::referee {

namespace {

void check(const RefereeConfig& config) {
  params::check(config, "referee config");
  // The field comes from the division, not from the parameters.
  const double radius_m = config.field.robot_radius_m;
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("referee config: field.robot_radius_m must be > 0, got " +
                                std::to_string(radius_m));
  }
}

GameControllerState initialState(const RefereeConfig& config) {
  GameControllerState state;
  state.phase = config.initial_phase;
  return state;
}

}  // namespace

Referee::Referee(RefereeConfig config) : config_(std::move(config)) {
  check(config_);
  rules_ = makeEnabledRules(config_.rules);
  state_ = initialState(config_);
}

void Referee::reset() {
  for (auto& rule : rules_) rule->reset();
  state_ = initialState(config_);
  last_frame_time_s_.reset();
  previous_velocity_mps_.clear();
  last_rejections_.clear();
  rejection_counts_.fill(0);
}

long Referee::rejectionCount(RejectReason reason) const {
  return rejection_counts_[static_cast<std::size_t>(reason)];
}

std::vector<std::string> Referee::ruleNames() const {
  std::vector<std::string> names;
  for (const auto& rule : rules_) names.emplace_back(rule->name());
  return names;
}

void Referee::reject(RejectReason reason, const std::optional<RobotKey>& robot) {
  last_rejections_.push_back(Rejection{reason, robot});
  ++rejection_counts_[static_cast<std::size_t>(reason)];
}

bool Referee::command(Command command, double time_s) {
  last_rejections_.clear();
  if (!std::isfinite(time_s)) {
    reject(RejectReason::kNonFiniteTime);
    return false;
  }
  state_ = reduce(std::move(state_), command, time_s);
  return true;
}

std::vector<GameEvent> Referee::step(const RefereeFrame& frame) {
  last_rejections_.clear();
  std::vector<GameEvent> events;
  if (!std::isfinite(frame.time_s)) {
    reject(RejectReason::kNonFiniteTime);
    return events;
  }
  if (last_frame_time_s_ && frame.time_s < *last_frame_time_s_) {
    reject(RejectReason::kTimeWentBackwards);
    return events;
  }
  last_frame_time_s_ = frame.time_s;

  SanitizedFrame clean = sanitize(frame);
  for (const Rejection& rejection : clean.rejections) reject(rejection.reason, rejection.robot);

  state_ = advanceTo(std::move(state_), frame.time_s);
  FrameFacts facts = computeFacts(clean.frame, state_, config_.field, config_.contact_distance_m);
  std::map<RobotKey, Vec2> velocities_mps;
  for (RobotFacts& robot : facts.robots) {
    const auto previous = previous_velocity_mps_.find(robot.key);
    if (previous != previous_velocity_mps_.end()) robot.approach_velocity_mps = previous->second;
    velocities_mps.emplace(robot.key, robot.velocity_mps);
  }
  previous_velocity_mps_ = std::move(velocities_mps);
  for (auto& rule : rules_) {
    if (!rule->activeIn(facts.phase)) continue;
    std::vector<GameEvent> found = rule->update(facts);
    events.insert(events.end(), found.begin(), found.end());
  }
  for (const GameEvent& event : events) {
    state_ = reduce(std::move(state_), event, event.time_s, config_.reducer);
  }
  return events;
}

}  // namespace navbench::referee
