#pragma once
// The game controller as a pure reducer: (state, command or event, time) -> new state.

#include <array>
#include <cstdint>
#include <vector>

#include "navbench/common/params.hpp"
#include "navbench/common/types.hpp"
#include "navbench/referee/game_event.hpp"
#include "navbench/referee/thresholds.hpp"

namespace navbench::referee {

// Values match referee_state_t GAME_*.
enum class GamePhase : std::int8_t { kHalt = 0, kStop = 1, kRunning = 2 };
// Values match referee_command_t COMMAND_*.
enum class Command : std::int8_t { kHalt = 0, kStop = 1, kStart = 2 };

const char* gamePhaseName(GamePhase phase);  // "HALT", "STOP", "RUNNING"
const char* commandName(Command command);    // "HALT", "STOP", "START"

inline const params::Choices<GamePhase>& gamePhaseChoices() {
  static const params::Choices<GamePhase> kChoices = {
      {"HALT", GamePhase::kHalt}, {"STOP", GamePhase::kStop}, {"RUNNING", GamePhase::kRunning}};
  return kChoices;
}

struct TeamRecord {
  // fouls since the start, count
  int fouls = 0;
  // remaining running time of each active yellow card, s
  std::vector<double> yellow_cards_remaining_s;
  // yellow cards shown since the start (active or expired), count
  int yellow_cards_total = 0;
  // red cards since the start, count
  int red_cards = 0;

  int activeYellowCards() const { return static_cast<int>(yellow_cards_remaining_s.size()); }
};

struct GameControllerState {
  GamePhase phase = GamePhase::kRunning;
  // sim time the current phase was entered, s
  double phase_since_s = 0.0;
  // sim time the state was last advanced to, s
  double time_s = 0.0;
  // indexed by Team
  std::array<TeamRecord, 2> teams{};
  // commands applied, count
  int command_counter = 0;

  const TeamRecord& team(Team t) const { return teams[static_cast<std::size_t>(t)]; }
  TeamRecord& team(Team t) { return teams[static_cast<std::size_t>(t)]; }
};

// Each field's unit, range and source are in declare() (docs/parameters.md).
struct ReducerConfig {
  int fouls_per_yellow_card = 3;
  double yellow_card_duration_s = 120.0;
  int active_yellow_cards_for_red = 3;
  bool invasion_is_foul = false;
  bool halt_motion_is_foul = false;

  template <class V>
  void declare(V& v) {
    v.integer("fouls_per_yellow_card", fouls_per_yellow_card, "fouls", params::atLeast(1),
              "SSL rules, Yellow Card: every this many fouls of a team earn it a yellow card");
    v.number("yellow_card_duration_s", yellow_card_duration_s, "s", params::above(0.0),
             "SSL rules, Yellow Card: a card lasts this long of playing time (the clock "
             "stands still in HALT and STOP)");
    v.integer("active_yellow_cards_for_red", active_yellow_cards_for_red, "cards",
              params::atLeast(1),
              "SSL rules, Red Card: a yellow card that would make this many active ones "
              "becomes a red card");
    v.flag("invasion_is_foul", invasion_is_foul,
           "count defense-area invasions as fouls; being inside an area is no foul in the "
           "2024 rules (SSL rules, Fouls), so by default they are a metric only");
    v.flag("halt_motion_is_foul", halt_motion_is_foul,
           "count HALT motion as a foul; it is our own metric, so by default it is not");
  }
};

// Crashes, STOP speed and the opponent-area distance are fouls (SSL rules, "Fouls");
// invasions and HALT motion only when the config says so.
bool countsAsFoul(GameEventType type, const ReducerConfig& config);

// Moves the clock to `time_s`; yellow cards count down only while RUNNING. A time earlier
// than state.time_s (or NaN) leaves the state unchanged: the clock never runs backwards.
GameControllerState advanceTo(GameControllerState state, double time_s);

// HALT / STOP / START. Re-issuing the current phase's command keeps phase_since_s, so a
// repeated STOP does not restart the grace periods.
GameControllerState reduce(GameControllerState state, Command command, double time_s);

// Counts a foul for the charged team(s) (both teams of a drawn crash) and shows the cards.
// Events that are not fouls (see ReducerConfig) only advance the clock.
GameControllerState reduce(GameControllerState state, const GameEvent& event, double time_s,
                           const ReducerConfig& config = {});

}  // namespace navbench::referee
