#include "navbench/referee/bot_crash.hpp"

#include <algorithm>
#include <cmath>

namespace navbench::referee {

namespace {

struct Candidate {
  const RobotFacts* a;
  const RobotFacts* b;
  double crash_speed_mps;
  // the velocities the crash is judged with (current or approach, see update())
  Vec2 velocity_a_mps;
  Vec2 velocity_b_mps;
};

double crashSpeed(const RobotFacts& a, const RobotFacts& b, const Vec2& velocity_a_mps,
                  const Vec2& velocity_b_mps) {
  const Vec2 relative_mps = velocity_a_mps - velocity_b_mps;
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
    // At 4 m/s closing speed robots cross the 18 mm between the contact distance and
    // touching in a fraction of a 60 Hz frame, so the first frame in contact usually shows
    // the velocities after the impact. The crash is judged with whichever is harder: the
    // current velocities or those of the previous frame (the approach).
    const double now_mps = crashSpeed(a, b, a.velocity_mps, b.velocity_mps);
    const double approach_mps = crashSpeed(a, b, a.approach_velocity_mps, b.approach_velocity_mps);
    Candidate candidate{&a, &b, now_mps, a.velocity_mps, b.velocity_mps};
    if (approach_mps > now_mps) {
      candidate = Candidate{&a, &b, approach_mps, a.approach_velocity_mps, b.approach_velocity_mps};
    }
    if (candidate.crash_speed_mps > config_.crash_speed_mps) candidates.push_back(candidate);
  }
  // A robot touching two others in one frame is charged for the harder crash only; the
  // stable sort keeps RobotKey order among equal speeds.
  std::stable_sort(
      candidates.begin(), candidates.end(),
      [](const Candidate& x, const Candidate& y) { return x.crash_speed_mps > y.crash_speed_mps; });

  std::vector<GameEvent> events;
  for (const Candidate& c : candidates) {
    if (cooling(c.a->key) || cooling(c.b->key)) continue;
    GameEvent event;
    event.time_s = facts.time_s;
    event.location = (c.a->position_m + c.b->position_m) / 2.0;
    const double speed_a_mps = c.velocity_a_mps.norm();
    const double speed_b_mps = c.velocity_b_mps.norm();
    event.crash_speed_mps = c.crash_speed_mps;
    event.speed_diff_mps = std::abs(speed_a_mps - speed_b_mps);
    event.crash_angle_rad = angleBetween(c.velocity_a_mps, c.velocity_b_mps);
    if (event.speed_diff_mps < config_.drawn_speed_diff_mps) {
      event.type = GameEventType::kBotCrashDrawn;
      event.violator = c.a->key;
      event.victim = c.b->key;
      event.speed_mps = std::max(speed_a_mps, speed_b_mps);
    } else {
      const bool a_faster = speed_a_mps > speed_b_mps;
      event.type = GameEventType::kBotCrashUnique;
      event.by_team = a_faster ? c.a->key.team : c.b->key.team;
      event.violator = a_faster ? c.a->key : c.b->key;
      event.victim = a_faster ? c.b->key : c.a->key;
      event.speed_mps = a_faster ? speed_a_mps : speed_b_mps;
    }
    skip_until_s_[c.a->key] = facts.time_s + config_.cooldown_s;
    skip_until_s_[c.b->key] = facts.time_s + config_.cooldown_s;
    events.push_back(event);
  }
  return events;
}

}  // namespace navbench::referee
