#include "navbench/referee/game_event.hpp"

#include <cstdio>

namespace navbench::referee {

const char* gameEventTypeName(GameEventType type) {
  switch (type) {
    case GameEventType::kBotCrashUnique:
      return "BOT_CRASH_UNIQUE";
    case GameEventType::kBotCrashDrawn:
      return "BOT_CRASH_DRAWN";
    case GameEventType::kDefenseAreaInvasion:
      return "DEFENSE_AREA_INVASION";
    case GameEventType::kAttackerTooCloseToDefenseArea:
      return "ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA";
    case GameEventType::kBotTooFastInStop:
      return "BOT_TOO_FAST_IN_STOP";
    case GameEventType::kHaltMotion:
      return "HALT_MOTION";
  }
  return "UNKNOWN";
}

namespace {

std::string robotText(const std::optional<RobotKey>& robot) {
  if (!robot) return "-";
  return std::string(teamName(robot->team)) + "/" + std::to_string(robot->id);
}

}  // namespace

std::string describe(const GameEvent& event) {
  char numbers[160];
  std::snprintf(numbers, sizeof numbers, "t=%.3f", event.time_s);
  std::string text = numbers;
  text += " ";
  text += gameEventTypeName(event.type);
  text += " by ";
  text += event.by_team ? teamName(*event.by_team) : "both";
  text += " violator " + robotText(event.violator);
  if (event.victim) text += " victim " + robotText(event.victim);
  std::snprintf(numbers, sizeof numbers, " at (%.3f, %.3f)", event.location.x(),
                event.location.y());
  text += numbers;
  switch (event.type) {
    case GameEventType::kBotCrashUnique:
    case GameEventType::kBotCrashDrawn:
      std::snprintf(numbers, sizeof numbers, " crash %.3f m/s diff %.3f m/s angle %.3f rad",
                    event.crash_speed_mps, event.speed_diff_mps, event.crash_angle_rad);
      break;
    case GameEventType::kDefenseAreaInvasion:
    case GameEventType::kAttackerTooCloseToDefenseArea:
      std::snprintf(numbers, sizeof numbers, " depth %.4f m%s", event.invasion_depth_m,
                    event.fully_inside ? " fully inside" : "");
      break;
    case GameEventType::kBotTooFastInStop:
    case GameEventType::kHaltMotion:
      std::snprintf(numbers, sizeof numbers, " speed %.3f m/s", event.speed_mps);
      break;
  }
  text += numbers;
  return text;
}

}  // namespace navbench::referee
