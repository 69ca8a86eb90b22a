#pragma once
// Helpers shared by the referee tests: building observations and facts by hand.

#include <functional>
#include <optional>
#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/referee/frame.hpp"
#include "navbench/referee/game_state.hpp"
#include "navbench/referee/rule.hpp"

namespace navbench::referee::test {

// Division B: the blue area spans x in [-4.5, -3.5], |y| <= 1; the yellow one mirrors it.
inline constexpr double kBlueAreaFrontX_m = -3.5;
inline constexpr double kYellowAreaFrontX_m = 3.5;
inline constexpr double kR = kRobotRadius_m;
inline constexpr double kPi = 3.14159265358979323846;

inline RobotObservation bot(Team team, int id, Vec2 position_m, Vec2 velocity_mps = Vec2::Zero()) {
  RobotObservation robot;
  robot.key = RobotKey{team, id};
  robot.position_m = position_m;
  robot.velocity_mps = velocity_mps;
  return robot;
}

inline RobotObservation blue(int id, Vec2 p, Vec2 v = Vec2::Zero()) {
  return bot(Team::kBlue, id, p, v);
}
inline RobotObservation yellow(int id, Vec2 p, Vec2 v = Vec2::Zero()) {
  return bot(Team::kYellow, id, p, v);
}

// A point on the x axis whose e against the blue area is `e_m`.
inline Vec2 atBlueAreaE(double e_m) { return Vec2(kBlueAreaFrontX_m - e_m, 0.0); }
// A point on the x axis whose e against the yellow area is `e_m`.
inline Vec2 atYellowAreaE(double e_m) { return Vec2(kYellowAreaFrontX_m + e_m, 0.0); }

inline FrameFacts facts(double time_s, const std::vector<RobotObservation>& robots,
                        GamePhase phase = GamePhase::kRunning, double phase_since_s = 0.0) {
  RefereeFrame frame;
  frame.time_s = time_s;
  frame.robots = robots;
  GameControllerState game;
  game.phase = phase;
  game.phase_since_s = phase_since_s;
  return computeFacts(frame, game, FieldGeometry{});
}

// Feeds `rule` frames at `rate_hz` for t = from_s + k / rate_hz <= to_s, with the robots
// returned by `robots_at(t)`, and collects every event.
inline std::vector<GameEvent> run(
    Rule& rule, double from_s, double to_s, double rate_hz,
    const std::function<std::vector<RobotObservation>(double)>& robots_at,
    GamePhase phase = GamePhase::kRunning, double phase_since_s = 0.0) {
  std::vector<GameEvent> events;
  for (int k = 0;; ++k) {
    const double t = from_s + k / rate_hz;
    if (t > to_s + 1e-9) break;
    const auto found = rule.update(facts(t, robots_at(t), phase, phase_since_s));
    events.insert(events.end(), found.begin(), found.end());
  }
  return events;
}

}  // namespace navbench::referee::test
