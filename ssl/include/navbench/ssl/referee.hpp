#pragma once
// The game controller's Referee <-> navbench's game state (docs/ssl_protocols.md,
// "Referee commands").
//
// navbench's referee knows three states, so every SSL command maps to one of them:
//   HALT                                   -> HALT   (nothing moves)
//   STOP, GOAL_YELLOW/BLUE                 -> STOP   (ball out of play, 1.5 m/s limit)
//   BALL_PLACEMENT_YELLOW/BLUE             -> STOP   (the rules' "like STOP" for the others;
//                                                     the placing team is judged as in STOP)
//   PREPARE_KICKOFF_*, PREPARE_PENALTY_*   -> STOP   (ball not in play until NORMAL_START)
//   TIMEOUT_YELLOW/BLUE                    -> HALT   (play suspended; robots stand)
//   NORMAL_START, FORCE_START              -> START
//   DIRECT_FREE_*, INDIRECT_FREE_*         -> START  (ball in play for the kicker; the
//                                                     defenders' distance is not judged)
// A REFEREE_COMMAND goes out for the first packet and whenever the mapped state changes;
// repeated packets and SSL commands that map to the same state send nothing.
//
// The other way (`navbench-ssl-log --to ssl`): navbench's referee state becomes a Referee
// message: HALT -> HALT, STOP -> STOP, RUNNING -> FORCE_START, with fouls and cards in
// TeamInfo and the fouls the league has events for in game_events.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "navbench/ssl/types.hpp"
#include "ssl_gc_referee_message.pb.h"

namespace navbench::ssl {

GameCommand gameCommandFor(sslproto::Referee::Command command);

class RefereeFollower {
 public:
  /// The navbench command to publish for this packet, if any.
  std::optional<GameCommand> update(const sslproto::Referee& referee);

 private:
  std::optional<GameCommand> last_;
};

/// navbench's referee state of one frame (REFEREE), sim time in us.
struct RefereeSnapshot {
  struct Tally {
    int fouls = 0;
    int yellow_cards = 0;  // active
    int red_cards = 0;
  };
  std::int64_t utime = 0;
  GameCommand state = GameCommand::kHalt;  // kStart = running
  std::int64_t since_utime = 0;
  int command_counter = 0;
  Tally blue;
  Tally yellow;
};

/// One foul of navbench's referee (GAME_EVENT).
struct Foul {
  enum class Kind {
    kBotCrashUnique,
    kBotCrashDrawn,
    kDefenseAreaInvasion,
    kAttackerTooCloseToDefenseArea,
    kBotTooFastInStop,
    kHaltMotion,
  };
  Kind kind = Kind::kBotCrashUnique;
  std::int64_t utime = 0;
  std::optional<Team> by_team;
  std::optional<RobotKey> violator;
  std::optional<RobotKey> victim;
  Vec2 location_m = Vec2::Zero();
  double crash_speed_mps = 0.0;
  double speed_diff_mps = 0.0;
  double crash_angle_rad = 0.0;
  double speed_mps = 0.0;
};

/// The league's event for a foul; nullopt for the two it has none for (defense-area
/// invasions, navbench's research count, and motion during HALT, which no rule names).
std::optional<sslproto::GameEvent> gameEventFor(const Foul& foul, double epoch_s);

struct RefereeMessageSettings {
  std::string blue_name = "navbench blue";
  std::string yellow_name = "navbench yellow";
  double epoch_s = 0.0;  // added to sim time for packet_timestamp / command_timestamp
};

/// navbench's state as a Referee message. TeamInfo.yellow_cards is the count of active
/// cards (navbench keeps no count of expired ones) and yellow_card_times is left empty
/// (their remaining time is not in REFEREE); score 0, timeouts 4 and 5 min, keeper 0.
sslproto::Referee refereeMessage(const RefereeSnapshot& state,
                                 const std::vector<sslproto::GameEvent>& events,
                                 const RefereeMessageSettings& settings);

}  // namespace navbench::ssl
