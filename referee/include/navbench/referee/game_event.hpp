#pragma once
// A foul or metric event found by a rule. Plain value; the referee node converts it 1:1 to
// nbmsg::game_event_t.

#include <cstdint>
#include <optional>
#include <string>

#include "navbench/common/types.hpp"

namespace navbench::referee {

// Values match the constants of game_event_t.
enum class GameEventType : std::int8_t {
  kBotCrashUnique = 0,
  kBotCrashDrawn = 1,
  kDefenseAreaInvasion = 2,
  kAttackerTooCloseToDefenseArea = 3,
  kBotTooFastInStop = 4,
  kHaltMotion = 5,
};

// "BOT_CRASH_UNIQUE" etc., as in the SSL game-controller protocol.
const char* gameEventTypeName(GameEventType type);

struct GameEvent {
  GameEventType type = GameEventType::kBotCrashUnique;
  // sim time of the frame in which the event was found, s
  double time_s = 0.0;
  // team charged; none for a drawn crash (both teams are charged)
  std::optional<Team> by_team;
  // the robot at fault. For a drawn crash: the first of the two robots (RobotKey order).
  std::optional<RobotKey> violator;
  // crash only: the other robot (for a drawn crash: the second of the two)
  std::optional<RobotKey> victim;
  // field frame; crash: midpoint of the two centres, otherwise the violator's centre, m
  Vec2 location = Vec2::Zero();
  // crash: |(v_a - v_b) . u| along the unit vector u between the centres, m/s
  double crash_speed_mps = 0.0;
  // crash: ||v_a| - |v_b||, m/s
  double speed_diff_mps = 0.0;
  // crash: angle between the two velocity vectors in [0, pi] (0 if either is ~0), rad
  double crash_angle_rad = 0.0;
  // invasion and too-close: penetration into the area, max(0, e + R), m
  double invasion_depth_m = 0.0;
  // invasion and too-close: the robot is entirely inside the area (e >= R)
  bool fully_inside = false;
  // speed of the violator (crash: of the faster robot), m/s
  double speed_mps = 0.0;
};

// One line for logs and test failures, e.g.
// "t=2.000 BOT_CRASH_UNIQUE by blue violator blue/1 victim yellow/0 crash 3.20 m/s".
std::string describe(const GameEvent& event);

}  // namespace navbench::referee
