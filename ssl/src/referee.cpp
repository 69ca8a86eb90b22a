#include "navbench/ssl/referee.hpp"

#include <cmath>

namespace navbench::ssl {

namespace {

using Command = sslproto::Referee::Command;

std::uint64_t micros(std::int64_t utime, double epoch_s) {
  const std::int64_t us = utime + secondsToUtime(epoch_s);
  return us < 0 ? 0 : static_cast<std::uint64_t>(us);
}

sslproto::Team sslTeam(Team team) {
  return team == Team::kBlue ? sslproto::BLUE : sslproto::YELLOW;
}

void setLocation(sslproto::Vector2* out, const Vec2& p) {
  out->set_x(static_cast<float>(p.x()));
  out->set_y(static_cast<float>(p.y()));
}

std::uint32_t id(const std::optional<RobotKey>& robot) {
  return robot ? static_cast<std::uint32_t>(robot->id) : 0;
}

void fillTeam(sslproto::Referee::TeamInfo* info, const std::string& name,
              const RefereeSnapshot::Tally& tally) {
  auto count = [](int n) { return static_cast<std::uint32_t>(n < 0 ? 0 : n); };
  info->set_name(name);
  info->set_score(0);
  info->set_red_cards(count(tally.red_cards));
  info->set_yellow_cards(count(tally.yellow_cards));
  info->set_timeouts(4);
  info->set_timeout_time(5U * 60U * 1000000U);  // the rules' 5 min of timeouts per game
  info->set_goalkeeper(0);
  info->set_foul_counter(count(tally.fouls));
}

}  // namespace

GameCommand gameCommandFor(Command command) {
  switch (command) {
    case sslproto::Referee::HALT:
    case sslproto::Referee::TIMEOUT_YELLOW:
    case sslproto::Referee::TIMEOUT_BLUE:
      return GameCommand::kHalt;
    case sslproto::Referee::STOP:
    case sslproto::Referee::GOAL_YELLOW:
    case sslproto::Referee::GOAL_BLUE:
    case sslproto::Referee::BALL_PLACEMENT_YELLOW:
    case sslproto::Referee::BALL_PLACEMENT_BLUE:
    case sslproto::Referee::PREPARE_KICKOFF_YELLOW:
    case sslproto::Referee::PREPARE_KICKOFF_BLUE:
    case sslproto::Referee::PREPARE_PENALTY_YELLOW:
    case sslproto::Referee::PREPARE_PENALTY_BLUE:
      return GameCommand::kStop;
    case sslproto::Referee::NORMAL_START:
    case sslproto::Referee::FORCE_START:
    case sslproto::Referee::DIRECT_FREE_YELLOW:
    case sslproto::Referee::DIRECT_FREE_BLUE:
    case sslproto::Referee::INDIRECT_FREE_YELLOW:
    case sslproto::Referee::INDIRECT_FREE_BLUE:
      return GameCommand::kStart;
  }
  // A decoded Referee holds only the enum's values (proto2 enums are closed): unreachable.
  return GameCommand::kHalt;
}

std::optional<GameCommand> RefereeFollower::update(const sslproto::Referee& referee) {
  const GameCommand command = gameCommandFor(referee.command());
  if (last_ && *last_ == command) return std::nullopt;
  last_ = command;
  return command;
}

namespace {

void crashUnique(const Foul& foul, sslproto::GameEvent& event) {
  event.set_type(sslproto::GameEvent::BOT_CRASH_UNIQUE);
  auto* e = event.mutable_bot_crash_unique();
  e->set_by_team(sslTeam(foul.by_team.value_or(Team::kBlue)));
  e->set_violator(id(foul.violator));
  e->set_victim(id(foul.victim));
  setLocation(e->mutable_location(), foul.location_m);
  e->set_crash_speed(static_cast<float>(foul.crash_speed_mps));
  e->set_speed_diff(static_cast<float>(foul.speed_diff_mps));
  e->set_crash_angle(static_cast<float>(foul.crash_angle_rad));
}

void crashDrawn(const Foul& foul, sslproto::GameEvent& event) {
  event.set_type(sslproto::GameEvent::BOT_CRASH_DRAWN);
  auto* e = event.mutable_bot_crash_drawn();
  for (const auto& robot : {foul.violator, foul.victim}) {
    if (!robot) continue;
    const auto bot = static_cast<std::uint32_t>(robot->id);
    robot->team == Team::kBlue ? e->set_bot_blue(bot) : e->set_bot_yellow(bot);
  }
  setLocation(e->mutable_location(), foul.location_m);
  e->set_crash_speed(static_cast<float>(foul.crash_speed_mps));
  e->set_speed_diff(static_cast<float>(foul.speed_diff_mps));
  e->set_crash_angle(static_cast<float>(foul.crash_angle_rad));
}

}  // namespace

std::optional<sslproto::GameEvent> gameEventFor(const Foul& foul, double epoch_s) {
  sslproto::GameEvent event;
  event.set_created_timestamp(micros(foul.utime, epoch_s));
  event.add_origin("navbench-referee");
  const sslproto::Team by = sslTeam(foul.by_team.value_or(Team::kBlue));
  switch (foul.kind) {
    case Foul::Kind::kBotCrashUnique:
      crashUnique(foul, event);
      return event;
    case Foul::Kind::kBotCrashDrawn:
      crashDrawn(foul, event);
      return event;
    case Foul::Kind::kAttackerTooCloseToDefenseArea: {
      event.set_type(sslproto::GameEvent::ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA);
      auto* e = event.mutable_attacker_too_close_to_defense_area();
      e->set_by_team(by);
      e->set_by_bot(id(foul.violator));
      setLocation(e->mutable_location(), foul.location_m);
      return event;
    }
    case Foul::Kind::kBotTooFastInStop: {
      event.set_type(sslproto::GameEvent::BOT_TOO_FAST_IN_STOP);
      auto* e = event.mutable_bot_too_fast_in_stop();
      e->set_by_team(by);
      e->set_by_bot(id(foul.violator));
      setLocation(e->mutable_location(), foul.location_m);
      e->set_speed(static_cast<float>(foul.speed_mps));
      return event;
    }
    case Foul::Kind::kDefenseAreaInvasion:
    case Foul::Kind::kHaltMotion:
      return std::nullopt;
  }
  return std::nullopt;
}

sslproto::Referee refereeMessage(const RefereeSnapshot& state,
                                 const std::vector<sslproto::GameEvent>& events,
                                 const RefereeMessageSettings& settings) {
  sslproto::Referee referee;
  referee.set_packet_timestamp(micros(state.utime, settings.epoch_s));
  referee.set_stage(sslproto::Referee::NORMAL_FIRST_HALF);
  switch (state.state) {
    case GameCommand::kHalt:
      referee.set_command(sslproto::Referee::HALT);
      break;
    case GameCommand::kStop:
      referee.set_command(sslproto::Referee::STOP);
      break;
    case GameCommand::kStart:
      referee.set_command(sslproto::Referee::FORCE_START);
      break;
  }
  referee.set_command_counter(static_cast<std::uint32_t>(state.command_counter));
  referee.set_command_timestamp(micros(state.since_utime, settings.epoch_s));
  fillTeam(referee.mutable_blue(), settings.blue_name, state.blue);
  fillTeam(referee.mutable_yellow(), settings.yellow_name, state.yellow);
  // navbench's field frame: blue defends the goal at negative x.
  referee.set_blue_team_on_positive_half(false);
  for (const auto& event : events) *referee.add_game_events() = event;
  referee.set_source_identifier("navbench");
  return referee;
}

}  // namespace navbench::ssl
