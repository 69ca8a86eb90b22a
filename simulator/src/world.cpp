#include "navbench/sim/world.hpp"

#include <algorithm>
#include <cmath>

#include "world_impl.hpp"

namespace navbench::sim {

using namespace internal;  // the world's private parts (world_impl.hpp)

const char* commandStatusName(CommandStatus status) {
  switch (status) {
    case CommandStatus::kAccepted:
      return "accepted";
    case CommandStatus::kNotFinite:
      return "not_finite";
    case CommandStatus::kUnknownRobot:
      return "unknown_robot";
    case CommandStatus::kRobotNotOnField:
      return "robot_not_on_field";
  }
  return "invalid";
}

const char* placeStatusName(PlaceStatus status) {
  switch (status) {
    case PlaceStatus::kPlaced:
      return "placed";
    case PlaceStatus::kUnknownRobot:
      return "unknown_robot";
    case PlaceStatus::kNotFinite:
      return "not_finite";
    case PlaceStatus::kOutsideBoundary:
      return "outside_boundary";
  }
  return "invalid";
}

World::World(const WorldConfig& config) : impl_(std::make_unique<Impl>(config)) {}

World::~World() = default;

const WorldConfig& World::config() const { return impl_->config; }

void World::reset() {
  for (Robot& r : impl_->robots) impl_->removeRobot(r);
  impl_->resetBall();
}

PlaceStatus World::placeRobot(const RobotKey& robot, const Vec2& position_m, double theta_rad,
                              const Vec2& velocity_mps) {
  Robot* r = impl_->find(robot);
  if (r == nullptr) return PlaceStatus::kUnknownRobot;
  if (!finite(position_m) || !std::isfinite(theta_rad) || !finite(velocity_mps)) {
    return PlaceStatus::kNotFinite;
  }
  if (!impl_->insideWalls(position_m, impl_->config.field.robot_radius_m)) {
    return PlaceStatus::kOutsideBoundary;
  }
  r->present = true;
  dBodyEnable(r->body);
  dGeomEnable(r->geom);
  dBodySetPosition(r->body, position_m.x(), position_m.y(), impl_->plane_z_m);
  setYaw(r->body, wrapAngle(theta_rad));
  dBodySetLinearVel(r->body, velocity_mps.x(), velocity_mps.y(), 0.0);
  dBodySetAngularVel(r->body, 0.0, 0.0, 0.0);
  return PlaceStatus::kPlaced;
}

void World::removeRobot(const RobotKey& robot) {
  if (Robot* r = impl_->find(robot)) impl_->removeRobot(*r);
}

PlaceStatus World::placeBall(const Vec2& position_m, const Vec2& velocity_mps) {
  if (!finite(position_m) || !finite(velocity_mps)) return PlaceStatus::kNotFinite;
  if (!impl_->insideWalls(position_m, impl_->config.field.ball_radius_m)) {
    return PlaceStatus::kOutsideBoundary;
  }
  dBodySetPosition(impl_->ball_body, position_m.x(), position_m.y(), impl_->plane_z_m);
  dBodySetLinearVel(impl_->ball_body, velocity_mps.x(), velocity_mps.y(), 0.0);
  dBodySetAngularVel(impl_->ball_body, 0.0, 0.0, 0.0);
  impl_->ball_rim_velocity_mps.setZero();
  return PlaceStatus::kPlaced;
}

CommandStatus World::submitCommand(const RobotCommand& command) {
  Robot* r = impl_->find(command.robot);
  if (r == nullptr) return CommandStatus::kUnknownRobot;
  if (!finite(command.velocity_mps) || !std::isfinite(command.omega_radps) ||
      !std::isfinite(command.kick_speed_mps)) {
    return CommandStatus::kNotFinite;
  }
  if (!r->present) return CommandStatus::kRobotNotOnField;
  r->pending.push_back({timeSeconds() + impl_->config.actuation_delay_s, command});
  return CommandStatus::kAccepted;
}

void World::stepFrame() {
  const std::int64_t first = impl_->frame * impl_->config.substeps_per_frame;
  for (int k = 0; k < impl_->config.substeps_per_frame; ++k) impl_->substep(first + k);
  ++impl_->frame;
}

WorldState World::state() const {
  WorldState s;
  s.frame = impl_->frame;
  s.time_s = timeSeconds();
  s.robots.reserve(impl_->robots.size());
  for (const Robot& r : impl_->robots) {  // storage order is (team, id) order
    if (!r.present) continue;
    RobotState rs;
    rs.robot = r.key;
    rs.position_m = planarPosition(r.body);
    rs.theta_rad = yawOf(r.body);
    rs.velocity_mps = planarVelocity(r.body);
    rs.omega_radps = dBodyGetAngularVel(r.body)[2];
    const dReal* rot = dBodyGetRotation(r.body);  // row-major 3x4; [10] is up . up
    rs.tilt_rad = std::acos(std::clamp(static_cast<double>(rot[10]), -1.0, 1.0));
    s.robots.push_back(rs);
  }
  const dReal* p = dBodyGetPosition(impl_->ball_body);
  const dReal* v = dBodyGetLinearVel(impl_->ball_body);
  s.ball.position_m = Eigen::Vector3d(p[0], p[1], p[2]);
  s.ball.velocity_mps = Eigen::Vector3d(v[0], v[1], v[2]);
  return s;
}

double World::timeSeconds() const {
  return static_cast<double>(impl_->frame) / impl_->config.frame_rate_hz;
}

std::int64_t World::frame() const { return impl_->frame; }

double World::frameDurationSeconds() const { return impl_->frame_dt_s; }

}  // namespace navbench::sim
