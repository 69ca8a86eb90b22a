#include "sim_inputs.hpp"

#include <stdexcept>

#include "navbench/node/lockstep.hpp"
#include "navbench/node/wire.hpp"

namespace navbench::simnode {

namespace {

// The library command for one wire command; false for an unknown frame.
bool toCommand(const nbmsg::robot_command_t& in, Team team, sim::RobotCommand& command) {
  command.robot = RobotKey{team, in.id};
  if (in.frame == nbmsg::robot_command_t::FRAME_ROBOT) {
    command.frame = sim::CommandFrame::kRobot;
  } else if (in.frame != nbmsg::robot_command_t::FRAME_FIELD) {
    return false;
  }
  command.velocity_mps = Vec2(in.vx, in.vy);
  command.omega_radps = in.omega;
  command.kick_speed_mps = in.kick_speed;
  command.dribble = in.dribble;
  return true;
}

void applyPlacement(sim::World& world, const nbmsg::robot_placement_t& placement,
                    const std::string& where, node::BadInputReport& report) {
  const auto team = node::teamFromWire(placement.team);
  if (!team) {
    report.reject("unknown_team",
                  where + ": team " + std::to_string(static_cast<int>(placement.team)));
    return;
  }
  const RobotKey key{*team, placement.id};
  if (!placement.present) {
    world.removeRobot(key);
    return;
  }
  const sim::PlaceStatus status = world.placeRobot(
      key, Vec2(placement.x, placement.y), placement.theta, Vec2(placement.vx, placement.vy));
  if (status != sim::PlaceStatus::kPlaced) {
    report.reject(std::string("place:") + sim::placeStatusName(status),
                  where + ": " + teamName(*team) + " robot " + std::to_string(placement.id) +
                      " at (" + std::to_string(placement.x) + ", " + std::to_string(placement.y) +
                      ")");
  }
}

void applyBall(sim::World& world, const nbmsg::sim_control_t& msg, const std::string& where,
               node::BadInputReport& report) {
  const sim::PlaceStatus status =
      world.placeBall(Vec2(msg.ball_x, msg.ball_y), Vec2(msg.ball_vx, msg.ball_vy));
  if (status != sim::PlaceStatus::kPlaced) {
    report.reject(std::string("place_ball:") + sim::placeStatusName(status),
                  where + ": ball at (" + std::to_string(msg.ball_x) + ", " +
                      std::to_string(msg.ball_y) + ")");
  }
}

}  // namespace

void submitCommands(sim::World& world, const nbmsg::team_commands_t& msg,
                    const std::string& channel, node::BadInputReport& report) {
  const auto team = node::teamFromWire(msg.team);
  const Team channel_team = channel == node::kChannelCommandsBlue ? Team::kBlue : Team::kYellow;
  if (!team || *team != channel_team) {
    report.reject("team_mismatch",
                  channel + " carries team " + std::to_string(static_cast<int>(msg.team)));
    return;
  }
  for (const auto& in : msg.commands) {
    sim::RobotCommand command;
    if (!toCommand(in, *team, command)) {
      report.reject("bad_frame", channel + " robot " + std::to_string(in.id) + ": unknown frame " +
                                     std::to_string(static_cast<int>(in.frame)));
      continue;
    }
    const sim::CommandStatus status = world.submitCommand(command);
    if (status != sim::CommandStatus::kAccepted) {
      report.reject(sim::commandStatusName(status),
                    channel + " robot " + std::to_string(in.id) + " (vx=" + std::to_string(in.vx) +
                        ", vy=" + std::to_string(in.vy) + ", omega=" + std::to_string(in.omega) +
                        ")");
    }
  }
}

bool applyControl(sim::World& world, sim::VisionModel& vision, const nbmsg::sim_control_t& msg,
                  const RealismFor& realism_for, node::BadInputReport& report) {
  const std::string where = "SIM_CONTROL seq " + std::to_string(msg.seq);
  if (msg.reset) {
    world.reset();
    vision.clearHistory();
  }
  if (!msg.realism.empty()) {
    try {
      vision.setRealism(realism_for(msg.realism));
    } catch (const std::invalid_argument& error) {
      report.reject("bad_realism", where + ": " + error.what());
    }
  }
  for (const auto& placement : msg.placements) applyPlacement(world, placement, where, report);
  if (msg.place_ball) applyBall(world, msg, where, report);
  return msg.stop;
}

}  // namespace navbench::simnode
