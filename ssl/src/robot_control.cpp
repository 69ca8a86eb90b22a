#include "navbench/ssl/robot_control.hpp"

#include <cctype>
#include <cmath>
#include <set>
#include <string>

#include "navbench/ssl/decode.hpp"
#include "navbench/ssl/vision_in.hpp"

namespace navbench::ssl {

namespace {

const std::string kWhat = "robot_control";

Vec2 rotate(const Vec2& v, double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

bool finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

std::string errorCodeKey(const std::string& code) {
  // The code becomes a counter name: keep it short and plain, whatever a simulator sends.
  std::string key;
  for (char c : code.substr(0, 40)) {
    key += std::isalnum(static_cast<unsigned char>(c))
               ? static_cast<char>(std::tolower(static_cast<unsigned char>(c)))
               : '_';
  }
  return key.empty() ? "error" : key;
}

sslproto::SimulatorError simulatorError(const Problem& problem) {
  std::string code = problem.kind.substr(problem.kind.rfind(':') + 1);
  for (char& c : code) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  sslproto::SimulatorError error;
  error.set_code(code);
  error.set_message(problem.detail);
  return error;
}

bool dribblerContact(const RobotSighting& robot, const BallSighting& ball,
                     const FieldGeometry& field, const DribblerContactConfig& config) {
  const Vec2 local = rotate(ball.position_m - robot.position_m, -robot.theta_rad);
  const double reach = field.robot_radius_m + field.ball_radius_m + config.reach_margin_m;
  return local.norm() <= reach &&
         std::abs(std::atan2(local.y(), local.x())) < config.max_bearing_rad;
}

RobotControlTranslator::RobotControlTranslator(const ServeConfig& config, FieldGeometry field)
    : config_(config), field_(std::move(field)), wheels_(config.wheels) {}

ControlResult RobotControlTranslator::translate(Team team, const void* data, std::size_t size,
                                                const Scene& scene) const {
  sslproto::RobotControl control;
  if (auto bad = decodeInto(control, data, size, kWhat, Strictness::kStrict)) {
    ControlResult result;
    result.commands.team = team;
    *result.response.add_errors() = simulatorError(*bad);
    result.problems.push_back(*bad);
    return result;
  }
  return translate(team, control, scene);
}

ControlResult RobotControlTranslator::translate(Team team, const sslproto::RobotControl& control,
                                                const Scene& scene) const {
  ControlResult result;
  result.commands.team = team;
  std::set<int> ids;
  for (const sslproto::RobotCommand& in : control.robot_commands()) {
    const std::string who = std::string(teamName(team)) + " robot " + std::to_string(in.id());
    std::optional<Problem> bad;
    const RobotSighting* seen = nullptr;
    if (in.id() > static_cast<std::uint32_t>(kMaxRobotId)) {
      bad = Problem{kWhat + ":unknown_robot", who + ": no SSL robot id (0..15)"};
    } else if (!ids.insert(static_cast<int>(in.id())).second) {
      bad = Problem{kWhat + ":duplicate_robot", who + " is commanded twice in one RobotControl"};
    } else if ((seen = scene.robot(RobotKey{team, static_cast<int>(in.id())})) == nullptr) {
      bad = Problem{kWhat + ":unknown_robot",
                    who + " is not on the field (" +
                        (scene.seen() ? "not in vision lately)" : "no vision frame yet)")};
    }
    VelocityCommand command;
    command.id = static_cast<int>(in.id());
    std::vector<Problem> unsupported;
    if (!bad) {
      bad = move(in, *seen, command);
      if (!bad) bad = actuators(in, command, unsupported);
      if (bad) bad->detail = who + ": " + bad->detail;
    }
    if (bad) {
      *result.response.add_errors() = simulatorError(*bad);
      result.problems.push_back(*bad);
      continue;
    }
    for (Problem& p : unsupported) {
      p.detail = who + ": " + p.detail;
      *result.response.add_errors() = simulatorError(p);
      result.problems.push_back(p);
    }
    result.commands.commands.push_back(command);
    sslproto::RobotFeedback* feedback = result.response.add_feedback();
    feedback->set_id(in.id());
    const BallSighting* ball = scene.ball();
    feedback->set_dribbler_ball_contact(ball != nullptr &&
                                        dribblerContact(*seen, *ball, field_, config_.dribbler));
  }
  return result;
}

std::optional<Problem> RobotControlTranslator::checkSpeed(const Vec2& velocity_mps,
                                                          double omega_radps,
                                                          const std::string& what) const {
  if (velocity_mps.norm() > config_.limits.max_speed_mps ||
      std::abs(omega_radps) > config_.limits.max_angular_radps) {
    return Problem{kWhat + ":too_fast",
                   what + " asks " + std::to_string(velocity_mps.norm()) + " m/s, " +
                       std::to_string(omega_radps) + " rad/s (limits " +
                       std::to_string(config_.limits.max_speed_mps) + " m/s, " +
                       std::to_string(config_.limits.max_angular_radps) + " rad/s)"};
  }
  return std::nullopt;
}

std::optional<Problem> RobotControlTranslator::move(const sslproto::RobotCommand& in,
                                                    const RobotSighting& seen,
                                                    VelocityCommand& out) const {
  const sslproto::RobotMoveCommand& m = in.move_command();
  out.frame = VelocityFrame::kRobot;
  if (m.has_global_velocity()) {
    const auto& g = m.global_velocity();
    if (!finite({g.x(), g.y(), g.angular()})) {
      return Problem{kWhat + ":not_finite", "global_velocity is not finite"};
    }
    out.frame = VelocityFrame::kField;
    out.velocity_mps = Vec2(g.x(), g.y());
    out.omega_radps = g.angular();
    return checkSpeed(out.velocity_mps, out.omega_radps, "global_velocity");
  }
  if (m.has_local_velocity()) {
    const auto& l = m.local_velocity();
    if (!finite({l.forward(), l.left(), l.angular()})) {
      return Problem{kWhat + ":not_finite", "local_velocity is not finite"};
    }
    out.velocity_mps = Vec2(l.forward(), l.left());
    out.omega_radps = l.angular();
  } else if (m.has_wheel_velocity()) {
    const auto& w = m.wheel_velocity();
    if (!finite({w.front_right(), w.back_right(), w.back_left(), w.front_left()})) {
      return Problem{kWhat + ":not_finite", "wheel_velocity is not finite"};
    }
    for (double rim : {w.front_right(), w.back_right(), w.back_left(), w.front_left()}) {
      if (std::abs(rim) > config_.limits.max_speed_mps) {
        return Problem{kWhat + ":too_fast",
                       "wheel_velocity asks a rim speed of " + std::to_string(rim) + " m/s"};
      }
    }
    const BodyVelocity body =
        wheels_.bodyVelocity({w.front_right(), w.back_right(), w.back_left(), w.front_left()});
    out.velocity_mps = body.velocity_mps;
    out.omega_radps = body.omega_radps;
  }
  if (auto bad = checkSpeed(out.velocity_mps, out.omega_radps, "the move command")) return bad;
  if (config_.local_velocity_frame == LocalFrame::kField) {
    out.frame = VelocityFrame::kField;
    out.velocity_mps = rotate(out.velocity_mps, seen.theta_rad);
  }
  return std::nullopt;
}

std::optional<Problem> RobotControlTranslator::actuators(const sslproto::RobotCommand& in,
                                                         VelocityCommand& out,
                                                         std::vector<Problem>& unsupported) const {
  if (!finite({in.kick_speed(), in.kick_angle(), in.dribbler_speed()})) {
    return Problem{kWhat + ":not_finite", "kick_speed, kick_angle or dribbler_speed is not finite"};
  }
  if (in.kick_speed() < 0.0F || in.kick_speed() > config_.limits.max_kick_speed_mps) {
    return Problem{kWhat + ":bad_kick", "kick_speed " + std::to_string(in.kick_speed()) +
                                            " m/s is outside 0.." +
                                            std::to_string(config_.limits.max_kick_speed_mps)};
  }
  if (std::abs(in.dribbler_speed()) > config_.limits.max_dribbler_rpm) {
    return Problem{kWhat + ":bad_dribbler",
                   "dribbler_speed " + std::to_string(in.dribbler_speed()) + " rpm"};
  }
  out.kick_speed_mps = in.kick_speed();
  out.dribble = in.dribbler_speed() != 0.0F;
  if (in.kick_angle() != 0.0F && in.kick_speed() > 0.0F) {
    unsupported.push_back(
        {kWhat + ":chip_kick_unsupported", "kick_angle " + std::to_string(in.kick_angle()) +
                                               " deg: navbench-sim kicks flat only; kicked flat"});
  }
  return std::nullopt;
}

sslproto::RobotControl robotControlFor(const TeamCommands& commands, double dribbler_speed_rpm) {
  sslproto::RobotControl control;
  for (const VelocityCommand& c : commands.commands) {
    sslproto::RobotCommand* out = control.add_robot_commands();
    out->set_id(static_cast<std::uint32_t>(c.id));
    sslproto::RobotMoveCommand* m = out->mutable_move_command();
    if (c.frame == VelocityFrame::kField) {
      m->mutable_global_velocity()->set_x(static_cast<float>(c.velocity_mps.x()));
      m->mutable_global_velocity()->set_y(static_cast<float>(c.velocity_mps.y()));
      m->mutable_global_velocity()->set_angular(static_cast<float>(c.omega_radps));
    } else {
      m->mutable_local_velocity()->set_forward(static_cast<float>(c.velocity_mps.x()));
      m->mutable_local_velocity()->set_left(static_cast<float>(c.velocity_mps.y()));
      m->mutable_local_velocity()->set_angular(static_cast<float>(c.omega_radps));
    }
    out->set_kick_speed(static_cast<float>(c.kick_speed_mps));
    out->set_dribbler_speed(c.dribble ? static_cast<float>(dribbler_speed_rpm) : 0.0F);
  }
  return control;
}

std::vector<Problem> readRobotControlResponse(const void* data, std::size_t size) {
  sslproto::RobotControlResponse response;
  if (auto bad = decodeInto(response, data, size, "robot_control_response", Strictness::kLenient)) {
    return {*bad};
  }
  std::vector<Problem> problems;
  for (const auto& error : response.errors()) {
    problems.push_back(
        {"simulator:" + errorCodeKey(error.code()),
         "the simulator answered a RobotControl: " + error.code() + ": " + error.message()});
  }
  return problems;
}

}  // namespace navbench::ssl
