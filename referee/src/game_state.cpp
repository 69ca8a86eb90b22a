#include "navbench/referee/game_state.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace navbench::referee {

const char* gamePhaseName(GamePhase phase) {
  switch (phase) {
    case GamePhase::kHalt:
      return "HALT";
    case GamePhase::kStop:
      return "STOP";
    case GamePhase::kRunning:
      return "RUNNING";
  }
  return "UNKNOWN";
}

const char* commandName(Command command) {
  switch (command) {
    case Command::kHalt:
      return "HALT";
    case Command::kStop:
      return "STOP";
    case Command::kStart:
      return "START";
  }
  return "UNKNOWN";
}

bool countsAsFoul(GameEventType type, const ReducerConfig& config) {
  switch (type) {
    case GameEventType::kBotCrashUnique:
    case GameEventType::kBotCrashDrawn:
    case GameEventType::kAttackerTooCloseToDefenseArea:
    case GameEventType::kBotTooFastInStop:
      return true;
    case GameEventType::kDefenseAreaInvasion:
      return config.invasion_is_foul;
    case GameEventType::kHaltMotion:
      return config.halt_motion_is_foul;
  }
  return false;
}

GameControllerState advanceTo(GameControllerState state, double time_s) {
  if (!(time_s > state.time_s)) return state;  // also rejects NaN
  const double elapsed_s = time_s - state.time_s;
  state.time_s = time_s;
  if (state.phase != GamePhase::kRunning) return state;
  for (TeamRecord& record : state.teams) {
    auto& cards = record.yellow_cards_remaining_s;
    for (double& remaining_s : cards) remaining_s -= elapsed_s;
    // A card with less than a frame's tolerance left has expired: sampled clocks rarely
    // land exactly on 120 s.
    cards.erase(std::remove_if(cards.begin(), cards.end(),
                               [](double remaining_s) { return remaining_s <= kTimeTolerance_s; }),
                cards.end());
  }
  return state;
}

GameControllerState reduce(GameControllerState state, Command command, double time_s) {
  state = advanceTo(std::move(state), time_s);
  ++state.command_counter;
  GamePhase next = GamePhase::kHalt;
  switch (command) {
    case Command::kHalt:
      next = GamePhase::kHalt;
      break;
    case Command::kStop:
      next = GamePhase::kStop;
      break;
    case Command::kStart:
      next = GamePhase::kRunning;
      break;
  }
  if (next != state.phase) {
    state.phase = next;
    state.phase_since_s = state.time_s;
  }
  return state;
}

namespace {

void chargeFoul(TeamRecord& record, const ReducerConfig& config) {
  ++record.fouls;
  if (record.fouls % config.fouls_per_yellow_card != 0) return;
  if (record.activeYellowCards() + 1 >= config.active_yellow_cards_for_red) {
    ++record.red_cards;  // in place of the yellow card
    return;
  }
  record.yellow_cards_remaining_s.push_back(config.yellow_card_duration_s);
  ++record.yellow_cards_total;
}

}  // namespace

GameControllerState reduce(GameControllerState state, const GameEvent& event, double time_s,
                           const ReducerConfig& config) {
  state = advanceTo(std::move(state), time_s);
  if (!countsAsFoul(event.type, config)) return state;
  if (event.by_team) {
    chargeFoul(state.team(*event.by_team), config);
    return state;
  }
  // Drawn crash: every team involved is charged once (a same-team crash charges one team).
  bool charged[2] = {false, false};
  for (const auto& robot : {event.violator, event.victim}) {
    if (!robot) continue;
    const auto index = static_cast<std::size_t>(robot->team);
    if (charged[index]) continue;
    charged[index] = true;
    chargeFoul(state.teams[index], config);
  }
  return state;
}

}  // namespace navbench::referee
