#include "navbench/ssl/sim_control.hpp"

#include <cmath>
#include <string>

#include "navbench/ssl/decode.hpp"
#include "navbench/ssl/robot_control.hpp"

namespace navbench::ssl {

namespace {

const std::string kWhat = "simulator_command";

Problem problem(const std::string& kind, const std::string& detail) {
  return Problem{kWhat + ":" + kind, detail};
}

bool finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

std::string configParts(const sslproto::SimulatorConfig& config) {
  std::string parts;
  auto add = [&](bool has, const char* name) {
    if (has) parts += (parts.empty() ? "" : ", ") + std::string(name);
  };
  add(config.has_geometry(), "geometry");
  add(config.robot_specs_size() > 0, "robot_specs");
  add(config.has_realism_config(), "realism_config");
  add(config.has_vision_port(), "vision_port");
  return parts.empty() ? "an empty config" : parts;
}

}  // namespace

SimulatorCommandTranslator::SimulatorCommandTranslator(const ServeConfig& config,
                                                       FieldGeometry field)
    : config_(config), field_(std::move(field)) {}

SimCommandResult SimulatorCommandTranslator::translate(const void* data, std::size_t size,
                                                       const Scene& scene) const {
  sslproto::SimulatorCommand command;
  if (auto bad = decodeInto(command, data, size, kWhat, Strictness::kStrict)) {
    SimCommandResult result;
    *result.response.add_errors() = simulatorError(*bad);
    result.problems.push_back(*bad);
    return result;
  }
  return translate(command, scene);
}

SimCommandResult SimulatorCommandTranslator::translate(const sslproto::SimulatorCommand& command,
                                                       const Scene& scene) const {
  SimCommandResult result;
  std::vector<Problem> found;
  const sslproto::SimulatorControl& control = command.control();
  for (const sslproto::TeleportRobot& in : control.teleport_robot()) {
    RobotPlacement placement;
    if (auto bad = robot(in, scene, placement, found)) {
      found.push_back(*bad);
    } else {
      result.control.robots.push_back(placement);
    }
  }
  const sslproto::TeleportBall& b = control.teleport_ball();
  // A by_force teleport without a target only ends an earlier forced move: nothing to do.
  const bool ends_force = b.by_force() && !b.has_x() && !b.has_y() && !b.has_vx() && !b.has_vy();
  if (control.has_teleport_ball() && !ends_force) {
    BallPlacement placement;
    if (auto bad = ball(b, scene, placement, found)) {
      found.push_back(*bad);
    } else {
      result.control.ball = placement;
    }
  }
  if (control.has_simulation_speed() && control.simulation_speed() != 1.0F) {
    found.push_back(problem("simulation_speed_unsupported",
                            "simulation_speed " + std::to_string(control.simulation_speed()) +
                                ": navbench --serve runs in real time only"));
  }
  if (command.has_config()) {
    found.push_back(problem("config_unsupported",
                            "SimulatorConfig (" + configParts(command.config()) +
                                "): the field, robots, realism and vision port are navbench "
                                "settings, not changed over the network"));
  }
  for (const Problem& p : found) *result.response.add_errors() = simulatorError(p);
  result.problems = std::move(found);
  return result;
}

std::optional<Problem> SimulatorCommandTranslator::inside(const Vec2& position_m, double radius_m,
                                                          const std::string& what) const {
  const double max_x = field_.halfLength() + field_.boundary_width_m - radius_m;
  const double max_y = field_.halfWidth() + field_.boundary_width_m - radius_m;
  if (std::abs(position_m.x()) > max_x || std::abs(position_m.y()) > max_y) {
    return problem("outside_field",
                   what + " at (" + std::to_string(position_m.x()) + ", " +
                       std::to_string(position_m.y()) + ") m is outside the walls (|x| <= " +
                       std::to_string(max_x) + ", |y| <= " + std::to_string(max_y) + ")");
  }
  return std::nullopt;
}

std::optional<Problem> SimulatorCommandTranslator::robot(const sslproto::TeleportRobot& in,
                                                         const Scene& scene, RobotPlacement& out,
                                                         std::vector<Problem>& unsupported) const {
  const sslproto::RobotId& id = in.id();
  if (id.team() != sslproto::YELLOW && id.team() != sslproto::BLUE) {
    return problem("unknown_team", "TeleportRobot of robot " + std::to_string(id.id()) +
                                       " names no team (YELLOW or BLUE)");
  }
  const Team team = id.team() == sslproto::BLUE ? Team::kBlue : Team::kYellow;
  const std::string who = std::string(teamName(team)) + " robot " + std::to_string(id.id());
  if (!id.has_id() || id.id() >= static_cast<std::uint32_t>(field_.max_robots_per_team)) {
    return problem("unknown_robot", "TeleportRobot of " +
                                        (id.has_id() ? who : std::string("a robot without id")) +
                                        ": division " + field_.division + " has robots 0.." +
                                        std::to_string(field_.max_robots_per_team - 1));
  }
  out.robot = RobotKey{team, static_cast<int>(id.id())};
  if (in.has_present() && !in.present()) {
    out.present = false;
    return std::nullopt;
  }
  const RobotSighting* seen = scene.robot(out.robot);
  if ((!in.has_x() || !in.has_y()) && seen == nullptr) {
    return problem("no_position", who + ": x and y are needed for a robot not on the field");
  }
  out.position_m =
      Vec2(in.has_x() ? in.x() : seen->position_m.x(), in.has_y() ? in.y() : seen->position_m.y());
  out.theta_rad = in.has_orientation() ? in.orientation() : (seen ? seen->theta_rad : 0.0);
  out.velocity_mps = Vec2(in.v_x(), in.v_y());
  if (!finite({out.position_m.x(), out.position_m.y(), out.theta_rad, in.v_x(), in.v_y(),
               in.v_angular()})) {
    return problem("not_finite", who + ": a teleport value is not finite");
  }
  if (auto bad = inside(out.position_m, field_.robot_radius_m, who)) return bad;
  if (out.velocity_mps.norm() > config_.limits.max_speed_mps) {
    return problem("too_fast",
                   who + ": teleport velocity " + std::to_string(out.velocity_mps.norm()) + " m/s");
  }
  out.theta_rad = wrapAngle(out.theta_rad);
  if (in.v_angular() != 0.0F) {
    unsupported.push_back(problem(
        "angular_velocity_unsupported",
        who + ": v_angular " + std::to_string(in.v_angular()) + " rad/s; placed without spin"));
  }
  if (in.by_force()) {
    unsupported.push_back(problem("by_force_unsupported", who + ": teleported instead"));
  }
  return std::nullopt;
}

std::optional<Problem> SimulatorCommandTranslator::ball(const sslproto::TeleportBall& in,
                                                        const Scene& scene, BallPlacement& out,
                                                        std::vector<Problem>& unsupported) const {
  const BallSighting* seen = scene.ball();
  if ((!in.has_x() || !in.has_y()) && seen == nullptr) {
    return problem("no_position", "TeleportBall: x and y are needed when no ball is seen");
  }
  out.position_m =
      Vec2(in.has_x() ? in.x() : seen->position_m.x(), in.has_y() ? in.y() : seen->position_m.y());
  out.velocity_mps = Vec2(in.vx(), in.vy());
  if (!finite({out.position_m.x(), out.position_m.y(), in.z(), in.vx(), in.vy(), in.vz()})) {
    return problem("not_finite", "TeleportBall: a value is not finite");
  }
  if (auto bad = inside(out.position_m, field_.ball_radius_m, "the ball")) return bad;
  if (out.velocity_mps.norm() > config_.limits.max_ball_speed_mps) {
    return problem("too_fast",
                   "TeleportBall: velocity " + std::to_string(out.velocity_mps.norm()) + " m/s");
  }
  if (in.z() != 0.0F || in.vz() != 0.0F) {
    unsupported.push_back(problem("ball_height_unsupported",
                                  "TeleportBall z/vz: navbench's ball stays on the carpet"));
  }
  if (in.teleport_safely()) {
    unsupported.push_back(problem("teleport_safely_unsupported",
                                  "TeleportBall: placed exactly there; robots are not moved"));
  }
  if (in.roll() && out.velocity_mps.norm() > 0.0) {
    unsupported.push_back(
        problem("roll_unsupported", "TeleportBall: a ball placed with a velocity starts sliding"));
  }
  if (in.by_force()) {
    unsupported.push_back(problem("by_force_unsupported", "TeleportBall: teleported instead"));
  }
  return std::nullopt;
}

sslproto::SimulatorCommand simulatorCommandFor(const SimControl& control, const Scene& scene) {
  sslproto::SimulatorCommand command;
  sslproto::SimulatorControl* out = command.mutable_control();
  auto teleportOff = [&](const RobotKey& key) {
    sslproto::TeleportRobot* t = out->add_teleport_robot();
    t->mutable_id()->set_id(static_cast<std::uint32_t>(key.id));
    t->mutable_id()->set_team(key.team == Team::kBlue ? sslproto::BLUE : sslproto::YELLOW);
    t->set_present(false);
    return t;
  };
  if (control.reset) {
    for (const auto& entry : scene.robots()) teleportOff(entry.first);
    sslproto::TeleportBall* b = out->mutable_teleport_ball();
    for (auto set : {&sslproto::TeleportBall::set_x, &sslproto::TeleportBall::set_y,
                     &sslproto::TeleportBall::set_z, &sslproto::TeleportBall::set_vx,
                     &sslproto::TeleportBall::set_vy, &sslproto::TeleportBall::set_vz}) {
      (b->*set)(0.0F);
    }
  }
  for (const RobotPlacement& p : control.robots) {
    sslproto::TeleportRobot* t = teleportOff(p.robot);
    t->set_present(p.present);
    if (!p.present) continue;
    t->set_x(static_cast<float>(p.position_m.x()));
    t->set_y(static_cast<float>(p.position_m.y()));
    t->set_orientation(static_cast<float>(p.theta_rad));
    t->set_v_x(static_cast<float>(p.velocity_mps.x()));
    t->set_v_y(static_cast<float>(p.velocity_mps.y()));
    t->set_v_angular(0.0F);
  }
  if (control.ball) {
    sslproto::TeleportBall* b = out->mutable_teleport_ball();
    b->set_x(static_cast<float>(control.ball->position_m.x()));
    b->set_y(static_cast<float>(control.ball->position_m.y()));
    b->set_z(0.0F);
    b->set_vx(static_cast<float>(control.ball->velocity_mps.x()));
    b->set_vy(static_cast<float>(control.ball->velocity_mps.y()));
    b->set_vz(0.0F);
  }
  return command;
}

std::vector<Problem> readSimulatorResponse(const void* data, std::size_t size) {
  sslproto::SimulatorResponse response;
  if (auto bad = decodeInto(response, data, size, "simulator_response", Strictness::kLenient)) {
    return {*bad};
  }
  std::vector<Problem> problems;
  for (const auto& error : response.errors()) {
    problems.push_back(
        {"simulator:" + errorCodeKey(error.code()),
         "the simulator answered a SimulatorCommand: " + error.code() + ": " + error.message()});
  }
  return problems;
}

}  // namespace navbench::ssl
