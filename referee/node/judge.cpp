#include "judge.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "navbench/node/wire.hpp"
#include "nbmsg/team_t.hpp"

namespace navbench::referee_node {

namespace ref = navbench::referee;

Input parseInput(const std::string& name) {
  if (name == "truth") return Input::kTruth;
  if (name == "vision") return Input::kVision;
  throw std::invalid_argument("--input must be truth or vision, got '" + name + "'");
}

const char* inputName(Input input) { return input == Input::kTruth ? "truth" : "vision"; }

const char* inputChannel(Input input) { return input == Input::kTruth ? "SIM_TRUTH" : "VISION"; }

namespace {

// Stable BadInputReport kinds for the library's reasons.
const char* rejectionKind(ref::RejectReason reason) {
  switch (reason) {
    case ref::RejectReason::kNonFiniteTime:
      return "not_finite_time";
    case ref::RejectReason::kTimeWentBackwards:
      return "time_went_backwards";
    case ref::RejectReason::kNonFinitePosition:
      return "not_finite_position";
    case ref::RejectReason::kNonFiniteVelocity:
      return "not_finite_velocity";
    case ref::RejectReason::kNegativeRobotId:
      return "unknown_robot";
    case ref::RejectReason::kDuplicateRobot:
      return "duplicate_robot";
    case ref::RejectReason::kNonFiniteBall:
      return "not_finite_ball";
  }
  return "unknown_rejection";
}

std::string frameWhere(const char* channel, std::int64_t frame_number, std::int64_t utime) {
  char text[96];
  std::snprintf(text, sizeof text, "%s frame %lld (t=%.3f s)", channel,
                static_cast<long long>(frame_number), utimeToSeconds(utime));
  return text;
}

nlohmann::json robotJson(std::int8_t team, std::int16_t id) {
  if (id < 0) return nullptr;
  return {{"team", team == nbmsg::team_t::BLUE ? "blue" : "yellow"}, {"id", id}};
}

}  // namespace

nbmsg::game_event_t toMessage(const ref::GameEvent& event, std::int64_t utime) {
  nbmsg::game_event_t msg{};
  msg.utime = utime;
  msg.type = static_cast<std::int8_t>(event.type);
  msg.by_team = event.by_team ? node::wireTeam(*event.by_team) : nbmsg::team_t::NONE;
  msg.violator_team = event.violator ? node::wireTeam(event.violator->team) : nbmsg::team_t::NONE;
  msg.violator_id = static_cast<std::int16_t>(event.violator ? event.violator->id : -1);
  msg.victim_team = event.victim ? node::wireTeam(event.victim->team) : nbmsg::team_t::NONE;
  msg.victim_id = static_cast<std::int16_t>(event.victim ? event.victim->id : -1);
  msg.x = event.location.x();
  msg.y = event.location.y();
  msg.crash_speed = event.crash_speed_mps;
  msg.speed_diff = event.speed_diff_mps;
  msg.crash_angle = event.crash_angle_rad;
  msg.invasion_depth = event.invasion_depth_m;
  msg.fully_inside = event.fully_inside;
  msg.speed = event.speed_mps;
  return msg;
}

nbmsg::referee_state_t toMessage(const ref::GameControllerState& state, std::int64_t utime) {
  nbmsg::referee_state_t msg{};
  msg.utime = utime;
  msg.game_state = static_cast<std::int8_t>(state.phase);
  msg.state_since_utime = secondsToUtime(state.phase_since_s);
  const ref::TeamRecord& blue = state.team(Team::kBlue);
  const ref::TeamRecord& yellow = state.team(Team::kYellow);
  msg.fouls_blue = blue.fouls;
  msg.fouls_yellow = yellow.fouls;
  msg.yellow_cards_blue = blue.activeYellowCards();
  msg.yellow_cards_yellow = yellow.activeYellowCards();
  msg.red_cards_blue = blue.red_cards;
  msg.red_cards_yellow = yellow.red_cards;
  msg.command_counter = state.command_counter;
  return msg;
}

std::string toJson(const nbmsg::game_event_t& event) {
  const auto type = static_cast<ref::GameEventType>(event.type);
  nlohmann::json by_team = nullptr;
  if (event.by_team == nbmsg::team_t::BLUE) by_team = "blue";
  if (event.by_team == nbmsg::team_t::YELLOW) by_team = "yellow";
  const nlohmann::json j = {
      {"utime", event.utime},
      {"t_s", utimeToSeconds(event.utime)},
      {"type", ref::gameEventTypeName(type)},
      {"by_team", by_team},
      {"violator", robotJson(event.violator_team, event.violator_id)},
      {"victim", robotJson(event.victim_team, event.victim_id)},
      {"x_m", event.x},
      {"y_m", event.y},
      {"crash_speed_mps", event.crash_speed},
      {"speed_diff_mps", event.speed_diff},
      {"crash_angle_rad", event.crash_angle},
      {"invasion_depth_m", event.invasion_depth},
      {"fully_inside", event.fully_inside != 0},
      {"speed_mps", event.speed},
  };
  return j.dump();
}

Judge::Judge(Input input, const ref::RefereeSettings& settings, node::BadInputReport& report)
    : input_(input),
      max_robots_per_team_(settings.referee.field.max_robots_per_team),
      referee_(settings.referee),
      filter_(settings.vision_filter),
      report_(report) {}

bool Judge::robotKey(std::int8_t team, std::int16_t id, const std::string& where, RobotKey& key) {
  const std::optional<Team> known = node::teamFromWire(team);
  if (!known) {
    report_.reject("unknown_team", where + ": robot " + std::to_string(id) + " has team " +
                                       std::to_string(static_cast<int>(team)) +
                                       " (expected 0 blue or 1 yellow)");
    return false;
  }
  key.team = *known;
  key.id = id;
  if (id < 0 || id >= max_robots_per_team_) {
    report_.reject("unknown_robot", where + ": " + teamName(key.team) + " robot id " +
                                        std::to_string(id) + " is outside 0.." +
                                        std::to_string(max_robots_per_team_ - 1));
    return false;
  }
  return true;
}

void Judge::reportRejections(const std::vector<ref::Rejection>& rejections,
                             const std::string& where) {
  for (const ref::Rejection& rejection : rejections) {
    std::string detail = where + ": ";
    if (rejection.robot) {
      detail += std::string(teamName(rejection.robot->team)) + " robot " +
                std::to_string(rejection.robot->id) + " ";
    }
    detail += ref::rejectReasonName(rejection.reason);
    report_.reject(rejectionKind(rejection.reason), detail);
  }
}

std::vector<JudgedEvent> Judge::judge(const ref::RefereeFrame& frame, std::int64_t utime,
                                      const std::string& where) {
  const std::vector<ref::GameEvent> events = referee_.step(frame);
  std::vector<JudgedEvent> out;
  out.reserve(events.size());
  reportRejections(referee_.lastRejections(), where);
  ++frames_judged_;
  for (const ref::GameEvent& event : events) out.push_back({event, toMessage(event, utime)});
  events_found_ += static_cast<long>(out.size());
  return out;
}

std::vector<JudgedEvent> Judge::onTruth(const nbmsg::sim_truth_t& truth) {
  if (input_ != Input::kTruth) return {};
  applyCommandsBefore(truth.utime);
  const std::string where = frameWhere("SIM_TRUTH", truth.frame_number, truth.utime);
  ref::RefereeFrame frame;
  frame.time_s = utimeToSeconds(truth.utime);
  for (const auto& robot : truth.robots) {
    ref::RobotObservation observation;
    if (!robotKey(robot.team, robot.id, where, observation.key)) continue;
    observation.position_m = Vec2(robot.x, robot.y);
    observation.velocity_mps = Vec2(robot.vx, robot.vy);
    frame.robots.push_back(observation);
  }
  frame.ball_position_m = Vec2(truth.ball.x, truth.ball.y);
  return judge(frame, truth.utime, where);
}

std::vector<JudgedEvent> Judge::onVision(const nbmsg::vision_frame_t& vision) {
  if (input_ != Input::kVision) return {};
  applyCommandsBefore(vision.utime);
  const std::string where = frameWhere("VISION", vision.frame_number, vision.capture_utime);
  std::vector<ref::VisionDetection> detections;
  for (const auto& robot : vision.robots) {
    ref::VisionDetection detection;
    if (!robotKey(robot.team, robot.id, where, detection.key)) continue;
    detection.position_m = Vec2(robot.x, robot.y);
    detections.push_back(detection);
  }
  std::optional<Vec2> ball_m;
  // the most confident ball, as SSL-Vision clients usually take
  float best = -1.0f;
  for (const auto& ball : vision.balls) {
    if (ball.confidence > best) {
      best = ball.confidence;
      ball_m = Vec2(ball.x, ball.y);
    }
  }
  // The frame shows the world at its (stamped) capture time, so it is judged at that time.
  const ref::FilteredFrame filtered =
      filter_.update(utimeToSeconds(vision.capture_utime), detections, ball_m);
  reportRejections(filtered.rejections, where);
  if (!filtered.accepted) return {};
  return judge(filtered.frame, vision.capture_utime, where);
}

void Judge::onCommand(const nbmsg::referee_command_t& command) {
  pending_commands_.push(command.utime, command);
}

void Judge::applyCommandsBefore(std::int64_t frame_utime) {
  for (const auto& command : pending_commands_.takeDue(frame_utime)) applyCommand(command);
}

void Judge::applyCommand(const nbmsg::referee_command_t& command) {
  const std::string where = "REFEREE_COMMAND at t=" + std::to_string(utimeToSeconds(command.utime));
  ref::Command c;
  switch (command.command) {
    case nbmsg::referee_command_t::COMMAND_HALT:
      c = ref::Command::kHalt;
      break;
    case nbmsg::referee_command_t::COMMAND_STOP:
      c = ref::Command::kStop;
      break;
    case nbmsg::referee_command_t::COMMAND_START:
      c = ref::Command::kStart;
      break;
    default:
      report_.reject("unknown_command", where + ": command " +
                                            std::to_string(static_cast<int>(command.command)) +
                                            " (expected 0 HALT, 1 STOP or 2 START)");
      return;
  }
  referee_.command(c, utimeToSeconds(command.utime));
  reportRejections(referee_.lastRejections(), where);
}

nbmsg::referee_state_t Judge::state(std::int64_t utime) const {
  return toMessage(referee_.state(), utime);
}

}  // namespace navbench::referee_node
