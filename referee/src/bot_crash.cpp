#include "navbench/referee/bot_crash.hpp"

#include <algorithm>
#include <cmath>

namespace navbench::referee {

namespace {

struct Candidate {
  const RobotFacts* a;
  const RobotFacts* b;
  double crash_speed_mps;
};

double crashSpeed(const RobotFacts& a, const RobotFacts& b) {
  const Vec2 relative_mps = a.velocity_mps - b.velocity_mps;
  const Vec2 between_m = b.position_m - a.position_m;
  const double distance_m = between_m.norm();
  // Centres on top of each other (only with bad tracking): no line between them, so take
  // the whole relative speed rather than invent a direction.
  if (distance_m < 1e-9) return relative_mps.norm();
  return std::abs(relative_mps.dot(between_m / distance_m));
}

double angleBetween(const Vec2& u, const Vec2& v) {
  if (u.norm() < 1e-9 || v.norm() < 1e-9) return 0.0;
  const double cross = u.x() * v.y() - u.y() * v.x();
  return std::abs(std::atan2(cross, u.dot(v)));
}

}  // namespace

BotCrash::BotCrash(BotCrashConfig config) : config_(config) {}

bool BotCrash::activeIn(GamePhase phase) const {
  return phase == GamePhase::kRunning || phase == GamePhase::kStop;
}

void BotCrash::reset() { skip_until_s_.clear(); }

std::vector<GameEvent> BotCrash::update(const FrameFacts& facts) {
  auto cooling = [&](const RobotKey& key) {
    const auto it = skip_until_s_.find(key);
    return it != skip_until_s_.end() && facts.time_s < it->second - kTimeTolerance_s;
  };

  std::vector<Candidate> candidates;
  for (const Contact& contact : facts.contacts) {
    const RobotFacts& a = facts.robots[contact.a];
    const RobotFacts& b = facts.robots[contact.b];
    if (!config_.include_same_team && a.key.team == b.key.team) continue;
    const double speed_mps = crashSpeed(a, b);
    if (speed_mps > config_.crash_speed_mps) candidates.push_back(Candidate{&a, &b, speed_mps});
  }
  // A robot touching two others in one frame is charged for the harder crash only; the
  // stable sort keeps RobotKey order among equal speeds.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) {
                     return x.crash_speed_mps > y.crash_speed_mps;
                   });

  std::vector<GameEvent> events;
  for (const Candidate& c : candidates) {
    if (cooling(c.a->key) || cooling(c.b->key)) continue;
    GameEvent event;
    event.time_s = facts.time_s;
    event.location = (c.a->position_m + c.b->position_m) / 2.0;
    event.crash_speed_mps = c.crash_speed_mps;
    event.speed_diff_mps = std::abs(c.a->speed_mps - c.b->speed_mps);
    event.crash_angle_rad = angleBetween(c.a->velocity_mps, c.b->velocity_mps);
    if (event.speed_diff_mps < config_.drawn_speed_diff_mps) {
      event.type = GameEventType::kBotCrashDrawn;
      event.violator = c.a->key;
      event.victim = c.b->key;
      event.speed_mps = std::max(c.a->speed_mps, c.b->speed_mps);
    } else {
      const bool a_faster = c.a->speed_mps > c.b->speed_mps;
      const RobotFacts& violator = a_faster ? *c.a : *c.b;
      const RobotFacts& victim = a_faster ? *c.b : *c.a;
      event.type = GameEventType::kBotCrashUnique;
      event.by_team = violator.key.team;
      event.violator = violator.key;
      event.victim = victim.key;
      event.speed_mps = violator.speed_mps;
    }
    skip_until_s_[c.a->key] = facts.time_s + config_.cooldown_s;
    skip_until_s_[c.b->key] = facts.time_s + config_.cooldown_s;
    events.push_back(event);
  }
  return events;
}

}  // namespace navbench::referee
