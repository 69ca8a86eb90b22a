#include "lcm_convert.hpp"

#include <cmath>
#include <string>

#include "navbench/node/validate.hpp"
#include "navbench/node/wire.hpp"
#include "nbmsg/team_t.hpp"

namespace navbench::ssl::lcm_convert {

VisionFrame visionFrame(const nbmsg::vision_frame_t& msg) {
  VisionFrame frame;
  frame.frame_number = msg.frame_number;
  frame.sent_utime = msg.utime;
  frame.capture_utime = msg.capture_utime;
  for (const auto& r : msg.robots) {
    // checkVision has vouched for the team.
    frame.robots.push_back({node::teamFromWire(r.team).value_or(Team::kBlue), r.id, Vec2(r.x, r.y),
                            r.theta, r.confidence});
  }
  for (const auto& b : msg.balls) frame.balls.push_back({Vec2(b.x, b.y), b.z, b.confidence});
  return frame;
}

nbmsg::vision_frame_t visionMessage(const VisionFrame& frame) {
  nbmsg::vision_frame_t msg;
  msg.utime = frame.sent_utime;
  msg.capture_utime = frame.capture_utime;
  msg.frame_number = frame.frame_number;
  msg.sim_frame = frame.frame_number;
  for (const RobotSighting& r : frame.robots) {
    nbmsg::robot_detection_t d;
    d.team = node::wireTeam(r.team);
    d.id = static_cast<std::int16_t>(r.id);
    d.x = r.position_m.x();
    d.y = r.position_m.y();
    d.theta = r.theta_rad;
    d.confidence = static_cast<float>(r.confidence);
    msg.robots.push_back(d);
  }
  for (const BallSighting& b : frame.balls) {
    nbmsg::ball_detection_t d;
    d.x = b.position_m.x();
    d.y = b.position_m.y();
    d.z = b.z_m;
    d.confidence = static_cast<float>(b.confidence);
    msg.balls.push_back(d);
  }
  msg.num_robots = static_cast<std::int16_t>(msg.robots.size());
  msg.num_balls = static_cast<std::int16_t>(msg.balls.size());
  return msg;
}

nbmsg::team_commands_t commandsMessage(const TeamCommands& commands, std::int64_t utime,
                                       std::int64_t vision_frame) {
  nbmsg::team_commands_t msg;
  msg.utime = utime;
  msg.team = node::wireTeam(commands.team);
  msg.vision_frame = vision_frame;
  for (const VelocityCommand& c : commands.commands) {
    nbmsg::robot_command_t out;
    out.id = static_cast<std::int16_t>(c.id);
    out.frame = c.frame == VelocityFrame::kRobot ? nbmsg::robot_command_t::FRAME_ROBOT
                                                 : nbmsg::robot_command_t::FRAME_FIELD;
    out.vx = c.velocity_mps.x();
    out.vy = c.velocity_mps.y();
    out.omega = c.omega_radps;
    out.kick_speed = c.kick_speed_mps;
    out.dribble = c.dribble;
    msg.commands.push_back(out);
  }
  msg.num_commands = static_cast<std::int16_t>(msg.commands.size());
  return msg;
}

std::optional<TeamCommands> teamCommands(const nbmsg::team_commands_t& msg, Team channel_team,
                                         std::vector<Problem>& problems) {
  const auto team = node::teamFromWire(msg.team);
  if (!team || *team != channel_team) {
    problems.push_back({"commands:team_mismatch",
                        "COMMANDS_" + std::string(channel_team == Team::kBlue ? "BLUE" : "YELLOW") +
                            " carries team " + std::to_string(static_cast<int>(msg.team))});
    return std::nullopt;
  }
  TeamCommands out;
  out.team = *team;
  for (const auto& c : msg.commands) {
    if (c.frame != nbmsg::robot_command_t::FRAME_FIELD &&
        c.frame != nbmsg::robot_command_t::FRAME_ROBOT) {
      problems.push_back({"commands:bad_frame", "robot " + std::to_string(c.id) + " has frame " +
                                                    std::to_string(static_cast<int>(c.frame))});
      continue;
    }
    if (!std::isfinite(c.vx) || !std::isfinite(c.vy) || !std::isfinite(c.omega) ||
        !std::isfinite(c.kick_speed) || c.id < 0 || c.id > 15) {
      problems.push_back({"commands:bad_command",
                          "robot " + std::to_string(c.id) + ": id or a value is impossible"});
      continue;
    }
    const VelocityFrame frame = c.frame == nbmsg::robot_command_t::FRAME_ROBOT
                                    ? VelocityFrame::kRobot
                                    : VelocityFrame::kField;
    out.commands.push_back({c.id, frame, Vec2(c.vx, c.vy), c.omega, c.kick_speed, c.dribble != 0});
  }
  return out;
}

nbmsg::sim_control_t simControlMessage(const SimControl& control, std::int64_t utime,
                                       std::int64_t seq) {
  nbmsg::sim_control_t msg{};
  msg.utime = utime;
  msg.seq = seq;
  msg.reset = control.reset;
  for (const RobotPlacement& p : control.robots) {
    nbmsg::robot_placement_t out;
    out.team = node::wireTeam(p.robot.team);
    out.id = static_cast<std::int16_t>(p.robot.id);
    out.present = p.present;
    out.x = p.position_m.x();
    out.y = p.position_m.y();
    out.theta = p.theta_rad;
    out.vx = p.velocity_mps.x();
    out.vy = p.velocity_mps.y();
    msg.placements.push_back(out);
  }
  msg.num_placements = static_cast<std::int16_t>(msg.placements.size());
  msg.place_ball = control.ball.has_value();
  if (control.ball) {
    msg.ball_x = control.ball->position_m.x();
    msg.ball_y = control.ball->position_m.y();
    msg.ball_vx = control.ball->velocity_mps.x();
    msg.ball_vy = control.ball->velocity_mps.y();
  }
  msg.stop = false;
  return msg;
}

SimControl simControl(const nbmsg::sim_control_t& msg, std::vector<Problem>& problems) {
  SimControl control;
  control.reset = msg.reset;
  if (!msg.realism.empty()) {
    problems.push_back({"sim_control:realism_unsupported",
                        "realism preset '" + msg.realism +
                            "' is navbench-sim's; an external simulator keeps its own"});
  }
  for (const auto& p : msg.placements) {
    const auto team = node::teamFromWire(p.team);
    if (!team || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta) ||
        !std::isfinite(p.vx) || !std::isfinite(p.vy)) {
      problems.push_back({"sim_control:bad_placement",
                          "placement of robot " + std::to_string(p.id) + " is impossible"});
      continue;
    }
    control.robots.push_back(
        {RobotKey{*team, p.id}, p.present != 0, Vec2(p.x, p.y), p.theta, Vec2(p.vx, p.vy)});
  }
  if (msg.place_ball) {
    if (std::isfinite(msg.ball_x) && std::isfinite(msg.ball_y) && std::isfinite(msg.ball_vx) &&
        std::isfinite(msg.ball_vy)) {
      control.ball = BallPlacement{Vec2(msg.ball_x, msg.ball_y), Vec2(msg.ball_vx, msg.ball_vy)};
    } else {
      problems.push_back({"sim_control:bad_placement", "the ball placement is not finite"});
    }
  }
  return control;
}

nbmsg::referee_command_t refereeCommandMessage(GameCommand command, std::int64_t utime) {
  nbmsg::referee_command_t msg;
  msg.utime = utime;
  switch (command) {
    case GameCommand::kHalt:
      msg.command = nbmsg::referee_command_t::COMMAND_HALT;
      break;
    case GameCommand::kStop:
      msg.command = nbmsg::referee_command_t::COMMAND_STOP;
      break;
    case GameCommand::kStart:
      msg.command = nbmsg::referee_command_t::COMMAND_START;
      break;
  }
  return msg;
}

std::optional<TaskOrder> taskOrder(const nbmsg::nav_task_t& msg, std::vector<Problem>& problems) {
  const std::string where = "NAV_TASK task " + std::to_string(msg.task_id);
  const auto team = node::teamFromWire(msg.team);
  if (!team || msg.robot_id < 0 || msg.robot_id > node::kMaxRobotId) {
    problems.push_back({"nav_task:unknown_robot", where + ": team " + std::to_string(msg.team) +
                                                      " robot " + std::to_string(msg.robot_id)});
    return std::nullopt;
  }
  if (msg.action != nbmsg::nav_task_t::ACTION_GO &&
      msg.action != nbmsg::nav_task_t::ACTION_CANCEL) {
    problems.push_back(
        {"nav_task:unknown_action", where + ": action " + std::to_string(msg.action)});
    return std::nullopt;
  }
  if (!std::isfinite(msg.target_x) || !std::isfinite(msg.target_y) ||
      !std::isfinite(msg.target_theta) || !std::isfinite(msg.max_speed)) {
    problems.push_back({"nav_task:not_finite", where + ": a target or speed is not finite"});
    return std::nullopt;
  }
  TaskOrder order;
  order.task_id = msg.task_id;
  order.robot = RobotKey{*team, msg.robot_id};
  order.cancel = msg.action == nbmsg::nav_task_t::ACTION_CANCEL;
  order.target_m = Vec2(msg.target_x, msg.target_y);
  order.target_theta_rad = msg.target_theta;
  order.avoid_defense_areas = msg.avoid_defense_areas;
  order.max_speed_mps = msg.max_speed;
  order.utime = msg.utime;
  return order;
}

std::optional<RefereeSnapshot> refereeSnapshot(const nbmsg::referee_state_t& msg) {
  RefereeSnapshot s;
  switch (msg.game_state) {
    case nbmsg::referee_state_t::GAME_HALT:
      s.state = GameCommand::kHalt;
      break;
    case nbmsg::referee_state_t::GAME_STOP:
      s.state = GameCommand::kStop;
      break;
    case nbmsg::referee_state_t::GAME_RUNNING:
      s.state = GameCommand::kStart;
      break;
    default:
      return std::nullopt;
  }
  s.utime = msg.utime;
  s.since_utime = msg.state_since_utime;
  s.command_counter = msg.command_counter;
  s.blue = {msg.fouls_blue, msg.yellow_cards_blue, msg.red_cards_blue};
  s.yellow = {msg.fouls_yellow, msg.yellow_cards_yellow, msg.red_cards_yellow};
  return s;
}

std::optional<Foul> foul(const nbmsg::game_event_t& msg) {
  using K = Foul::Kind;
  static const std::pair<std::int8_t, K> kinds[] = {
      {nbmsg::game_event_t::BOT_CRASH_UNIQUE, K::kBotCrashUnique},
      {nbmsg::game_event_t::BOT_CRASH_DRAWN, K::kBotCrashDrawn},
      {nbmsg::game_event_t::DEFENSE_AREA_INVASION, K::kDefenseAreaInvasion},
      {nbmsg::game_event_t::ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA, K::kAttackerTooCloseToDefenseArea},
      {nbmsg::game_event_t::BOT_TOO_FAST_IN_STOP, K::kBotTooFastInStop},
      {nbmsg::game_event_t::HALT_MOTION, K::kHaltMotion}};
  Foul out;
  bool known = false;
  for (const auto& [wire, kind] : kinds) {
    if (wire == msg.type) {
      out.kind = kind;
      known = true;
    }
  }
  if (!known) return std::nullopt;
  out.utime = msg.utime;
  out.by_team = node::teamFromWire(msg.by_team);
  if (auto t = node::teamFromWire(msg.violator_team); t && msg.violator_id >= 0) {
    out.violator = RobotKey{*t, msg.violator_id};
  }
  if (auto t = node::teamFromWire(msg.victim_team); t && msg.victim_id >= 0) {
    out.victim = RobotKey{*t, msg.victim_id};
  }
  out.location_m = Vec2(msg.x, msg.y);
  out.crash_speed_mps = msg.crash_speed;
  out.speed_diff_mps = msg.speed_diff;
  out.crash_angle_rad = msg.crash_angle;
  out.speed_mps = msg.speed;
  return out;
}

}  // namespace navbench::ssl::lcm_convert
