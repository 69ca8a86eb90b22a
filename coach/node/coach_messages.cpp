#include "coach_messages.hpp"

#include "navbench/node/wire.hpp"
#include "nbmsg/referee_state_t.hpp"

namespace navbench::coachnode {

std::vector<coach::RobotObservation> observationsFrom(const nbmsg::sim_truth_t& truth) {
  std::vector<coach::RobotObservation> robots;
  for (const auto& robot : truth.robots) {
    const auto team = node::teamFromWire(robot.team);
    if (!team) continue;
    coach::RobotObservation seen;
    seen.robot = RobotKey{*team, robot.id};
    seen.position_m = Vec2(robot.x, robot.y);
    seen.velocity_mps = Vec2(robot.vx, robot.vy);
    robots.push_back(seen);
  }
  return robots;
}

coach::PlannerReport reportFrom(const nbmsg::nav_telemetry_t& msg) {
  coach::PlannerReport report;
  report.robot =
      RobotKey{msg.team == nbmsg::team_t::BLUE ? Team::kBlue : Team::kYellow, msg.robot_id};
  report.task_id = msg.task_id;
  report.finished = msg.state == nbmsg::nav_telemetry_t::STATE_FINISH;
  report.goal_m = Vec2(msg.goal_x, msg.goal_y);
  return report;
}

std::optional<coach::GameState> gameStateFrom(std::int8_t game_state) {
  switch (game_state) {
    case nbmsg::referee_state_t::GAME_HALT:
      return coach::GameState::kHalt;
    case nbmsg::referee_state_t::GAME_STOP:
      return coach::GameState::kStop;
    case nbmsg::referee_state_t::GAME_RUNNING:
      return coach::GameState::kRunning;
    default:
      return std::nullopt;
  }
}

nbmsg::sim_control_t setupMessage(const coach::SetupOrder& setup, std::int64_t utime,
                                  std::int64_t seq) {
  nbmsg::sim_control_t control{};
  control.utime = utime;
  control.seq = seq;
  control.reset = setup.reset;
  control.realism = setup.realism;
  for (const auto& placement : setup.placements) {
    nbmsg::robot_placement_t p{};
    p.team = node::wireTeam(placement.robot.team);
    p.id = static_cast<int16_t>(placement.robot.id);
    p.present = true;
    p.x = placement.pose.position_m.x();
    p.y = placement.pose.position_m.y();
    p.theta = placement.pose.theta_rad;
    control.placements.push_back(p);
  }
  control.num_placements = static_cast<int16_t>(control.placements.size());
  control.place_ball = true;
  control.ball_x = setup.ball_m.x();
  control.ball_y = setup.ball_m.y();
  return control;
}

nbmsg::sim_control_t stopMessage(std::int64_t utime, std::int64_t seq) {
  nbmsg::sim_control_t control{};
  control.utime = utime;
  control.seq = seq;
  control.num_placements = 0;
  control.stop = true;
  return control;
}

nbmsg::referee_command_t refereeMessage(coach::RefereeCommand command, std::int64_t utime) {
  nbmsg::referee_command_t msg{};
  msg.utime = utime;
  switch (command) {
    case coach::RefereeCommand::kHalt:
      msg.command = nbmsg::referee_command_t::COMMAND_HALT;
      break;
    case coach::RefereeCommand::kStop:
      msg.command = nbmsg::referee_command_t::COMMAND_STOP;
      break;
    case coach::RefereeCommand::kStart:
      msg.command = nbmsg::referee_command_t::COMMAND_START;
      break;
  }
  return msg;
}

nbmsg::nav_task_t navTaskMessage(const coach::NavOrder& order, std::int64_t utime) {
  nbmsg::nav_task_t msg{};
  msg.utime = utime;
  msg.task_id = order.task_id;
  msg.action = order.cancel ? nbmsg::nav_task_t::ACTION_CANCEL : nbmsg::nav_task_t::ACTION_GO;
  msg.team = node::wireTeam(order.robot.team);
  msg.robot_id = static_cast<int16_t>(order.robot.id);
  msg.target_x = order.target.position_m.x();
  msg.target_y = order.target.position_m.y();
  msg.target_theta = order.target.theta_rad;
  msg.avoid_defense_areas = order.avoid_defense_areas;
  msg.max_speed = order.max_speed_mps;
  return msg;
}

nbmsg::task_event_t taskEventMessage(const coach::TaskEvent& event, const std::string& scenario) {
  nbmsg::task_event_t msg{};
  msg.utime = secondsToUtime(event.time_s);
  msg.task_id = event.task_id;
  msg.event = static_cast<int8_t>(event.kind);
  msg.team = node::wireTeam(event.robot.team);
  msg.robot_id = static_cast<int16_t>(event.robot.id);
  msg.measured = event.measured;
  msg.target_index = static_cast<int16_t>(event.target_index);
  msg.robot_x = event.robot_m.x();
  msg.robot_y = event.robot_m.y();
  msg.target_x = event.target.position_m.x();
  msg.target_y = event.target.position_m.y();
  msg.target_theta = event.target.theta_rad;
  msg.scenario = scenario;
  msg.detail = event.detail;
  return msg;
}

}  // namespace navbench::coachnode
