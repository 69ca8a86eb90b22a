#pragma once
// The world's private state and its parts (private to navbench_sim): construction
// (world_build.cpp), the on-board controller (robot_drive.cpp), the ball on the carpet
// (ball_model.cpp), contacts and the substep splitter (contacts.cpp) and one physics step
// (physics_step.cpp). World's public methods are in world.cpp.

#include <ode/ode.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

#include "navbench/sim/world.hpp"

namespace navbench::sim {
namespace internal {

enum class GeomKind { kRobot, kBall, kWall };
constexpr unsigned long kRobotBit = 1u;
constexpr unsigned long kBallBit = 2u;
constexpr unsigned long kWallBit = 4u;

struct GeomTag {
  GeomKind kind = GeomKind::kWall;
};

// A wall's footprint; every static geom is an upright box spanning the contact plane.
struct StaticBox {
  Vec2 min_m;
  Vec2 max_m;
};

// What the substep splitter needs to know about one moving body.
struct MovingCircle {
  Vec2 position_m;
  Vec2 velocity_mps;
  double radius_m;
};

struct PendingCommand {
  double apply_time_s = 0.0;
  RobotCommand command;
};

struct Robot {
  RobotKey key;
  bool present = false;
  dBodyID body = nullptr;
  dGeomID geom = nullptr;
  GeomTag tag{GeomKind::kRobot};
  std::deque<PendingCommand> pending;
  RobotCommand active;  // zero velocity until a command is applied: the robot brakes
};

inline bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

inline Vec2 rotate(const Vec2& v, double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

inline double yawOf(dBodyID body) {
  const dReal* q = dBodyGetQuaternion(body);  // w, x, y, z
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

inline void setYaw(dBodyID body, double yaw_rad) {
  dQuaternion q = {std::cos(yaw_rad / 2.0), 0.0, 0.0, std::sin(yaw_rad / 2.0)};
  dBodySetQuaternion(body, q);
}

inline Vec2 planarVelocity(dBodyID body) {
  const dReal* v = dBodyGetLinearVel(body);
  return Vec2(v[0], v[1]);
}

inline Vec2 planarPosition(dBodyID body) {
  const dReal* p = dBodyGetPosition(body);
  return Vec2(p[0], p[1]);
}

}  // namespace internal

struct World::Impl {
  using Robot = internal::Robot;
  using GeomTag = internal::GeomTag;

  WorldConfig config;
  double frame_dt_s = 0.0;
  double substep_dt_s = 0.0;
  // Every body and geom lives at this height: the ball's centre. Spheres centred on one
  // plane meet only along horizontal normals, so ODE's 3D contacts are exact 2D circle
  // contacts (robot footprint R, ball r) and nothing can push a body out of the plane.
  double plane_z_m = 0.0;
  double robot_yaw_inertia_kgm2 = 0.0;
  // inner faces of the boundary walls
  double wall_x_m = 0.0;
  double wall_y_m = 0.0;

  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contact_group = nullptr;
  // ODE's QuickStep shuffles constraints with a process-global RNG; each world keeps its
  // own seed and installs it around every step, so interleaved worlds stay reproducible.
  unsigned long ode_seed = 0;

  std::vector<Robot> robots;  // index team * max_robots_per_team + id; never resized
  dBodyID ball_body = nullptr;
  dGeomID ball_geom = nullptr;
  GeomTag ball_tag{internal::GeomKind::kBall};
  GeomTag wall_tag{internal::GeomKind::kWall};
  // rim speed of the ball relative to its centre (omega x r at the contact), field frame;
  // equals the ball velocity while it rolls
  Vec2 ball_rim_velocity_mps = Vec2::Zero();

  // omni drive: wheel drive directions in the robot frame and the least-squares split of
  // a body wrench (Fx, Fy, tau) into four wheel forces
  Eigen::Matrix<double, 2, 4> wheel_directions;
  Eigen::Matrix<double, 4, 3> wrench_to_wheels;

  std::vector<internal::StaticBox> static_boxes;
  std::vector<internal::MovingCircle> moving;  // scratch, kept to avoid allocating every substep

  std::int64_t frame = 0;

  // world_build.cpp
  explicit Impl(const WorldConfig& cfg);
  ~Impl();
  void addWall(double cx, double cy, double lx, double ly);
  void buildWalls();
  void buildRobots();
  void buildBall();
  void buildWheelModel();
  Robot* find(const RobotKey& key);
  void removeRobot(Robot& r);
  void resetBall();
  bool insideWalls(const Vec2& p, double radius) const;
  double substepTime(std::int64_t substep_index) const;

  // robot_drive.cpp
  void applyDueCommands(double now_s);
  void drive(Robot& r, double dt);
  void wheelLimitedWrench(double theta, const Vec2& velocity, double omega, Vec2& force,
                          double& torque) const;

  // ball_model.cpp
  void actOnBall(const Robot& r);
  void ballFriction(double dt);

  // contacts.cpp
  static void nearCallback(void* data, dGeomID a, dGeomID b);
  void collide(dGeomID a, dGeomID b);
  int microStepsNeeded();

  // physics_step.cpp
  void projectToPlane(dBodyID body, bool keep_yaw);
  void physicsStep(double dt);
  void substep(std::int64_t substep_index);
};

}  // namespace navbench::sim
