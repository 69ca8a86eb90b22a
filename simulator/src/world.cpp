#include "navbench/sim/world.hpp"

#include <ode/ode.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <stdexcept>

namespace navbench::sim {

const char* commandStatusName(CommandStatus status) {
  switch (status) {
    case CommandStatus::kAccepted: return "accepted";
    case CommandStatus::kNotFinite: return "not_finite";
    case CommandStatus::kUnknownRobot: return "unknown_robot";
    case CommandStatus::kRobotNotOnField: return "robot_not_on_field";
  }
  return "invalid";
}

const char* placeStatusName(PlaceStatus status) {
  switch (status) {
    case PlaceStatus::kPlaced: return "placed";
    case PlaceStatus::kUnknownRobot: return "unknown_robot";
    case PlaceStatus::kNotFinite: return "not_finite";
    case PlaceStatus::kOutsideBoundary: return "outside_boundary";
  }
  return "invalid";
}

namespace {

constexpr double kGravityMps2 = 9.81;
// A pending command counts as due at a substep that starts within this of its apply time;
// absorbs rounding in "now + delay" without ever moving a command by a whole substep.
constexpr double kTimeEpsilonS = 1e-9;
// Sphere-sphere and sphere-box give one contact point; two leaves room and costs nothing.
constexpr int kMaxContactsPerPair = 2;
// Below this approach speed contacts do not bounce, so resting contacts stay quiet.
constexpr double kBounceThresholdMps = 0.05;
// For a solid sphere (I = 2/5 m r^2) carpet friction that slows the centre by a speeds the
// rim up by 5/2 a, so the slip closes at 7/2 a.
constexpr double kSolidSphereRimGain = 2.5;
constexpr double kSolidSphereSlipGain = 3.5;
// Upper bound on the split of one substep, so a pathological state cannot stall a run.
constexpr int kMaxMicroSteps = 32;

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

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

Vec2 rotate(const Vec2& v, double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

// One controller tick toward `target`: the velocity change is capped at brake*dt when it
// opposes the current motion (the speed falls) and at accel*dt otherwise.
Vec2 rampVelocity(const Vec2& velocity, const Vec2& target, double accel_mps2,
                  double brake_mps2, double dt_s) {
  const Vec2 change = target - velocity;
  const double change_norm = change.norm();
  const double limit_mps2 = change.dot(velocity) < 0.0 ? brake_mps2 : accel_mps2;
  const double max_change = limit_mps2 * dt_s;
  if (change_norm <= max_change) return target;
  return velocity + change * (max_change / change_norm);
}

double rampScalar(double value, double target, double max_rate, double dt_s) {
  const double max_change = max_rate * dt_s;
  return value + std::clamp(target - value, -max_change, max_change);
}

double yawOf(dBodyID body) {
  const dReal* q = dBodyGetQuaternion(body);  // w, x, y, z
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

void setYaw(dBodyID body, double yaw_rad) {
  dQuaternion q = {std::cos(yaw_rad / 2.0), 0.0, 0.0, std::sin(yaw_rad / 2.0)};
  dBodySetQuaternion(body, q);
}

Vec2 planarVelocity(dBodyID body) {
  const dReal* v = dBodyGetLinearVel(body);
  return Vec2(v[0], v[1]);
}

Vec2 planarPosition(dBodyID body) {
  const dReal* p = dBodyGetPosition(body);
  return Vec2(p[0], p[1]);
}

void requirePositive(double value, const char* field) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string("WorldConfig.") + field + " must be > 0, got " +
                                std::to_string(value));
  }
}

void requireNonNegative(double value, const char* field) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    throw std::invalid_argument(std::string("WorldConfig.") + field + " must be >= 0, got " +
                                std::to_string(value));
  }
}

void requireUnit(double value, const char* field) {
  if (!(std::isfinite(value) && value >= 0.0 && value <= 1.0)) {
    throw std::invalid_argument(std::string("WorldConfig.") + field +
                                " must be within [0, 1], got " + std::to_string(value));
  }
}

void validate(const WorldConfig& c) {
  const FieldGeometry& f = c.field;
  requirePositive(f.length_m, "field.length_m");
  requirePositive(f.width_m, "field.width_m");
  requirePositive(f.goal_width_m, "field.goal_width_m");
  requirePositive(f.goal_depth_m, "field.goal_depth_m");
  requireNonNegative(f.boundary_width_m, "field.boundary_width_m");
  requirePositive(f.robot_radius_m, "field.robot_radius_m");
  requirePositive(f.robot_height_m, "field.robot_height_m");
  requirePositive(f.ball_radius_m, "field.ball_radius_m");
  if (f.max_robots_per_team < 1 || f.max_robots_per_team > 64) {
    throw std::invalid_argument(
        "WorldConfig.field.max_robots_per_team must be within [1, 64], got " +
                                std::to_string(f.max_robots_per_team));
  }
  requirePositive(c.limits.vmax_mps, "limits.vmax_mps");
  requirePositive(c.limits.accel_mps2, "limits.accel_mps2");
  requirePositive(c.limits.brake_mps2, "limits.brake_mps2");
  requirePositive(c.limits.omega_max_radps, "limits.omega_max_radps");
  requirePositive(c.limits.alpha_max_radps2, "limits.alpha_max_radps2");
  requirePositive(c.frame_rate_hz, "frame_rate_hz");
  if (c.substeps_per_frame < 1) {
    throw std::invalid_argument("WorldConfig.substeps_per_frame must be >= 1, got " +
                                std::to_string(c.substeps_per_frame));
  }
  requirePositive(c.robot_mass_kg, "robot_mass_kg");
  requirePositive(c.ball_mass_kg, "ball_mass_kg");
  requireNonNegative(c.ball_sliding_decel_mps2, "ball_sliding_decel_mps2");
  requireNonNegative(c.ball_rolling_decel_mps2, "ball_rolling_decel_mps2");
  requirePositive(c.ball_roll_threshold_mps, "ball_roll_threshold_mps");
  requireNonNegative(c.actuation_delay_s, "actuation_delay_s");
  requirePositive(c.max_step_penetration_m, "max_step_penetration_m");
  requirePositive(c.wall_thickness_m, "wall_thickness_m");
  if (!(c.wall_height_m > f.ball_radius_m)) {
    throw std::invalid_argument("WorldConfig.wall_height_m must exceed the ball radius, got " +
                                std::to_string(c.wall_height_m));
  }
  requirePositive(c.goal_wall_thickness_m, "goal_wall_thickness_m");
  requireNonNegative(c.max_kick_speed_mps, "max_kick_speed_mps");
  requireNonNegative(c.kick_touch_margin_m, "kick_touch_margin_m");
  requireNonNegative(c.kick_max_bearing_rad, "kick_max_bearing_rad");
  requireNonNegative(c.dribble_pull_mps2, "dribble_pull_mps2");
  requireUnit(c.robot_restitution, "robot_restitution");
  requireNonNegative(c.robot_friction, "robot_friction");
  requireUnit(c.ball_robot_restitution, "ball_robot_restitution");
  requireUnit(c.ball_wall_restitution, "ball_wall_restitution");
  requirePositive(c.omni.wheel_radius_m, "omni.wheel_radius_m");
  requirePositive(c.omni.wheel_distance_m, "omni.wheel_distance_m");
  requirePositive(c.omni.motor_stall_torque_nm, "omni.motor_stall_torque_nm");
  requirePositive(c.omni.motor_no_load_speed_radps, "omni.motor_no_load_speed_radps");
  requirePositive(c.omni.wheel_traction_coefficient, "omni.wheel_traction_coefficient");
}

// ODE keeps global state; initialise it once per process and never close it, because
// worlds may be created and destroyed in any order.
void initOdeOnce() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  dAllocateODEDataForThread(dAllocateMaskAll);
}

}  // namespace

struct World::Impl {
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
  GeomTag ball_tag{GeomKind::kBall};
  GeomTag wall_tag{GeomKind::kWall};
  // rim speed of the ball relative to its centre (omega x r at the contact), field frame;
  // equals the ball velocity while it rolls
  Vec2 ball_rim_velocity_mps = Vec2::Zero();

  // omni drive: wheel drive directions in the robot frame and the least-squares split of
  // a body wrench (Fx, Fy, tau) into four wheel forces
  Eigen::Matrix<double, 2, 4> wheel_directions;
  Eigen::Matrix<double, 4, 3> wrench_to_wheels;

  std::vector<StaticBox> static_boxes;
  std::vector<MovingCircle> moving;  // scratch, kept to avoid allocating every substep

  std::int64_t frame = 0;

  explicit Impl(const WorldConfig& cfg) : config(cfg) {
    validate(config);
    initOdeOnce();
    const FieldGeometry& f = config.field;
    frame_dt_s = 1.0 / config.frame_rate_hz;
    substep_dt_s = frame_dt_s / config.substeps_per_frame;
    plane_z_m = f.ball_radius_m;
    wall_x_m = f.halfLength() + f.boundary_width_m;
    wall_y_m = f.halfWidth() + f.boundary_width_m;
    ode_seed = static_cast<unsigned long>(config.seed ^ 0x9E3779B97F4A7C15ull);
    buildWheelModel();  // may throw: before any ODE object exists

    world = dWorldCreate();
    dWorldSetGravity(world, 0.0, 0.0, 0.0);  // z is held by projection, carpet is ours
    dWorldSetERP(world, 0.4);
    dWorldSetCFM(world, 1e-7);
    dWorldSetQuickStepNumIterations(world, 20);
    dWorldSetContactSurfaceLayer(world, 0.0005);
    dWorldSetAutoDisableFlag(world, 0);
    space = dSimpleSpaceCreate(nullptr);
    contact_group = dJointGroupCreate(0);

    buildWalls();
    buildRobots();
    buildBall();
    resetBall();
  }

  ~Impl() {
    dJointGroupDestroy(contact_group);
    dSpaceDestroy(space);  // destroys the geoms too (cleanup mode is on by default)
    dWorldDestroy(world);  // and the bodies
  }

  void addWall(double cx, double cy, double lx, double ly) {
    dGeomID g = dCreateBox(space, lx, ly, config.wall_height_m);
    dGeomSetPosition(g, cx, cy, config.wall_height_m / 2.0);
    dGeomSetData(g, &wall_tag);
    dGeomSetCategoryBits(g, kWallBit);
    dGeomSetCollideBits(g, kRobotBit | kBallBit);
    const Vec2 half(lx / 2.0, ly / 2.0);
    static_boxes.push_back({Vec2(cx, cy) - half, Vec2(cx, cy) + half});
  }

  void buildWalls() {
    const FieldGeometry& f = config.field;
    const double t = config.wall_thickness_m;
    const double span_x = 2.0 * (wall_x_m + t);
    const double span_y = 2.0 * (wall_y_m + t);
    addWall(wall_x_m + t / 2.0, 0.0, t, span_y);
    addWall(-wall_x_m - t / 2.0, 0.0, t, span_y);
    addWall(0.0, wall_y_m + t / 2.0, span_x, t);
    addWall(0.0, -wall_y_m - t / 2.0, span_x, t);
    const double gt = config.goal_wall_thickness_m;
    const double back_start = f.halfLength() + f.goal_depth_m;
    // Fill behind the goal up to the boundary wall (no robot fits in that gap anyway), so
    // the back wall is thick enough that no ball tunnels through it.
    const double back_thickness = std::max(gt, wall_x_m - back_start);
    const double side_y = f.goal_width_m / 2.0 + gt / 2.0;
    for (const double s : {1.0, -1.0}) {
      addWall(s * (back_start + back_thickness / 2.0), 0.0, back_thickness,
              f.goal_width_m + 2.0 * gt);
      const double side_cx = s * (f.halfLength() + f.goal_depth_m / 2.0);
      addWall(side_cx, side_y, f.goal_depth_m, gt);
      addWall(side_cx, -side_y, f.goal_depth_m, gt);
    }
  }

  void buildRobots() {
    const FieldGeometry& f = config.field;
    const int per_team = f.max_robots_per_team;
    robots.resize(static_cast<std::size_t>(2 * per_team));
    dMass mass;
    // Inertia of the real shape (a solid cylinder) even though the collision proxy is a
    // sphere: only the yaw inertia matters in the plane.
    dMassSetCylinderTotal(&mass, config.robot_mass_kg, 3, f.robot_radius_m, f.robot_height_m);
    robot_yaw_inertia_kgm2 = mass.I[10];
    for (int i = 0; i < 2 * per_team; ++i) {
      Robot& r = robots[static_cast<std::size_t>(i)];
      r.key.team = i < per_team ? Team::kBlue : Team::kYellow;
      r.key.id = i % per_team;
      r.active.robot = r.key;
      r.body = dBodyCreate(world);
      dBodySetMass(r.body, &mass);
      // exact rotation over a step at constant rate: headings stay right at 10 rad/s
      dBodySetFiniteRotationMode(r.body, 1);
      dBodySetGravityMode(r.body, 0);
      r.geom = dCreateSphere(space, f.robot_radius_m);
      dGeomSetBody(r.geom, r.body);
      dGeomSetData(r.geom, &r.tag);
      dGeomSetCategoryBits(r.geom, kRobotBit);
      dGeomSetCollideBits(r.geom, kRobotBit | kBallBit | kWallBit);
      dBodySetPosition(r.body, 0.0, 0.0, plane_z_m);
      dBodyDisable(r.body);
      dGeomDisable(r.geom);
    }
  }

  void buildBall() {
    const double radius = config.field.ball_radius_m;
    ball_body = dBodyCreate(world);
    dMass mass;
    dMassSetSphereTotal(&mass, config.ball_mass_kg, radius);
    dBodySetMass(ball_body, &mass);
    dBodySetGravityMode(ball_body, 0);
    ball_geom = dCreateSphere(space, radius);
    dGeomSetBody(ball_geom, ball_body);
    dGeomSetData(ball_geom, &ball_tag);
    dGeomSetCategoryBits(ball_geom, kBallBit);
    dGeomSetCollideBits(ball_geom, kRobotBit | kWallBit);
  }

  void buildWheelModel() {
    const double pi = std::acos(-1.0);
    Eigen::Matrix<double, 3, 4> wheels_to_wrench;
    for (int i = 0; i < 4; ++i) {
      const double a = config.omni.wheel_angles_deg[static_cast<std::size_t>(i)] * pi / 180.0;
      // a wheel at angle a drives tangentially, counter-clockwise about the centre
      wheel_directions.col(i) = Vec2(-std::sin(a), std::cos(a));
      wheels_to_wrench.col(i) << wheel_directions.col(i), config.omni.wheel_distance_m;
    }
    const Eigen::Matrix3d gram = wheels_to_wrench * wheels_to_wrench.transpose();
    if (std::abs(gram.determinant()) < 1e-12) {
      throw std::invalid_argument("WorldConfig.omni.wheel_angles_deg cannot drive all 3 axes");
    }
    wrench_to_wheels = wheels_to_wrench.transpose() * gram.inverse();
  }

  Robot* find(const RobotKey& key) {
    const int per_team = config.field.max_robots_per_team;
    if (key.team != Team::kBlue && key.team != Team::kYellow) return nullptr;
    if (key.id < 0 || key.id >= per_team) return nullptr;
    return &robots[static_cast<std::size_t>(static_cast<int>(key.team) * per_team + key.id)];
  }

  void removeRobot(Robot& r) {
    r.present = false;
    r.pending.clear();
    r.active = RobotCommand{};
    r.active.robot = r.key;
    dBodyDisable(r.body);
    dGeomDisable(r.geom);
  }

  void resetBall() {
    dBodySetPosition(ball_body, 0.0, 0.0, plane_z_m);
    dBodySetLinearVel(ball_body, 0.0, 0.0, 0.0);
    dBodySetAngularVel(ball_body, 0.0, 0.0, 0.0);
    ball_rim_velocity_mps.setZero();
  }

  bool insideWalls(const Vec2& p, double radius) const {
    return std::abs(p.x()) <= wall_x_m - radius && std::abs(p.y()) <= wall_y_m - radius;
  }

  double substepTime(std::int64_t substep_index) const {
    return static_cast<double>(substep_index) /
           (config.frame_rate_hz * static_cast<double>(config.substeps_per_frame));
  }

  // ---- per-substep physics -------------------------------------------------------------

  void applyDueCommands(double now_s) {
    for (Robot& r : robots) {
      while (!r.pending.empty() && r.pending.front().apply_time_s <= now_s + kTimeEpsilonS) {
        r.active = r.pending.front().command;
        r.pending.pop_front();
      }
    }
  }

  void drive(Robot& r, double dt) {
    const RobotLimits& lim = config.limits;
    const double theta = yawOf(r.body);
    const Vec2 velocity = planarVelocity(r.body);
    const double omega = dBodyGetAngularVel(r.body)[2];

    Vec2 target = r.active.frame == CommandFrame::kRobot ? rotate(r.active.velocity_mps, theta)
                                                         : r.active.velocity_mps;
    const double target_speed = target.norm();
    if (target_speed > lim.vmax_mps) target *= lim.vmax_mps / target_speed;
    const double target_omega =
        std::clamp(r.active.omega_radps, -lim.omega_max_radps, lim.omega_max_radps);

    // The setpoint ramp starts from the measured velocity each tick, which is a setpoint
    // ramp that cannot wind up while the robot is blocked by a wall or another robot.
    const Vec2 next_velocity = rampVelocity(velocity, target, lim.accel_mps2, lim.brake_mps2, dt);
    const double next_omega = rampScalar(omega, target_omega, lim.alpha_max_radps2, dt);
    Vec2 force = config.robot_mass_kg * (next_velocity - velocity) / dt;
    double torque = robot_yaw_inertia_kgm2 * (next_omega - omega) / dt;

    if (config.drive == DriveModel::kOmniWheels) {
      wheelLimitedWrench(theta, velocity, omega, force, torque);
    }
    dBodyAddForce(r.body, force.x(), force.y(), 0.0);
    dBodyAddTorque(r.body, 0.0, 0.0, torque);
  }

  // Replaces the wanted body wrench by what four torque- and traction-limited wheels can
  // deliver: split by least squares, clip each wheel, sum back.
  void wheelLimitedWrench(double theta, const Vec2& velocity, double omega, Vec2& force,
                          double& torque) const {
    const OmniWheelConfig& w = config.omni;
    const Vec2 force_robot = rotate(force, -theta);
    const Vec2 velocity_robot = rotate(velocity, -theta);
    const Eigen::Vector4d wanted =
        wrench_to_wheels * Eigen::Vector3d(force_robot.x(), force_robot.y(), torque);
    const double traction_n =
        w.wheel_traction_coefficient * config.robot_mass_kg * kGravityMps2 / 4.0;
    Vec2 total_robot = Vec2::Zero();
    double total_torque = 0.0;
    for (int i = 0; i < 4; ++i) {
      const Vec2 dir = wheel_directions.col(i);
      const double rim_speed_mps = dir.dot(velocity_robot) + w.wheel_distance_m * omega;
      const double wheel_speed_radps = rim_speed_mps / w.wheel_radius_m;
      // A DC motor loses torque linearly with speed while it drives the wheel, and has its
      // full torque available to brake it.
      const bool motoring = wanted[i] * rim_speed_mps > 0.0;
      const double speed_fraction = std::abs(wheel_speed_radps) / w.motor_no_load_speed_radps;
      const double torque_nm = motoring
                                   ? w.motor_stall_torque_nm * std::max(0.0, 1.0 - speed_fraction)
                                   : w.motor_stall_torque_nm;
      const double limit_n = std::min(torque_nm / w.wheel_radius_m, traction_n);
      const double wheel_force_n = std::clamp(wanted[i], -limit_n, limit_n);
      total_robot += wheel_force_n * dir;
      total_torque += wheel_force_n * w.wheel_distance_m;
    }
    force = rotate(total_robot, theta);
    torque = total_torque;
  }

  // Kick and dribble act on a ball touching the robot's front.
  void actOnBall(const Robot& r) {
    if (!(r.active.kick_speed_mps > 0.0) && !r.active.dribble) return;
    const FieldGeometry& f = config.field;
    const double theta = yawOf(r.body);
    const Vec2 offset = planarPosition(ball_body) - planarPosition(r.body);
    const Vec2 local = rotate(offset, -theta);
    const double reach = f.robot_radius_m + f.ball_radius_m + config.kick_touch_margin_m;
    if (local.norm() > reach) return;
    if (std::abs(std::atan2(local.y(), local.x())) >= config.kick_max_bearing_rad) return;
    if (r.active.kick_speed_mps > 0.0) {
      const double speed = std::min(r.active.kick_speed_mps, config.max_kick_speed_mps);
      const Vec2 v = speed * Vec2(std::cos(theta), std::sin(theta));
      dBodySetLinearVel(ball_body, v.x(), v.y(), 0.0);
      ball_rim_velocity_mps.setZero();  // a flat kick leaves the ball without spin
      return;
    }
    const double norm = offset.norm();
    if (norm > 0.0) {
      const Vec2 pull = -config.ball_mass_kg * config.dribble_pull_mps2 * offset / norm;
      dBodyAddForce(ball_body, pull.x(), pull.y(), 0.0);
    }
  }

  // Two-phase carpet friction. Sliding: kinetic friction against the slip decelerates the
  // centre by the sliding value and spins the ball up until rim and centre agree. Rolling:
  // a constant rolling resistance, and the spin follows the ball.
  void ballFriction(double dt) {
    const Vec2 velocity = planarVelocity(ball_body);
    const Vec2 slip = velocity - ball_rim_velocity_mps;
    const double slip_speed = slip.norm();
    Vec2 accel = Vec2::Zero();
    if (slip_speed > config.ball_roll_threshold_mps) {
      const Vec2 dir = slip / slip_speed;
      // finish the slip exactly within this substep rather than overshooting it
      const double decel = std::min(config.ball_sliding_decel_mps2,
                                    slip_speed / (kSolidSphereSlipGain * dt));
      accel = -decel * dir;
      ball_rim_velocity_mps += kSolidSphereRimGain * decel * dt * dir;
    } else {
      const double speed = velocity.norm();
      if (speed > 0.0) {
        accel = -std::min(config.ball_rolling_decel_mps2, speed / dt) * velocity / speed;
      }
      ball_rim_velocity_mps = velocity + accel * dt;
    }
    const Vec2 force = config.ball_mass_kg * accel;
    dBodyAddForce(ball_body, force.x(), force.y(), 0.0);
  }

  static void nearCallback(void* data, dGeomID a, dGeomID b) {
    static_cast<Impl*>(data)->collide(a, b);
  }

  void collide(dGeomID a, dGeomID b) {
    const GeomKind ka = static_cast<const GeomTag*>(dGeomGetData(a))->kind;
    const GeomKind kb = static_cast<const GeomTag*>(dGeomGetData(b))->kind;
    dContact contacts[kMaxContactsPerPair];
    const int n = dCollide(a, b, kMaxContactsPerPair, &contacts[0].geom, sizeof(dContact));
    if (n == 0) return;
    const bool has_ball = ka == GeomKind::kBall || kb == GeomKind::kBall;
    const bool has_wall = ka == GeomKind::kWall || kb == GeomKind::kWall;
    dSurfaceParameters surface{};
    surface.mode = dContactBounce;
    surface.bounce_vel = kBounceThresholdMps;
    if (has_ball) {
      surface.mu = 0.0;
      surface.bounce = has_wall ? config.ball_wall_restitution : config.ball_robot_restitution;
    } else {
      surface.mu = config.robot_friction;
      surface.bounce = config.robot_restitution;
    }
    const dBodyID body_a = dGeomGetBody(a);
    const dBodyID body_b = dGeomGetBody(b);
    for (int i = 0; i < n; ++i) {
      contacts[i].surface = surface;
      const dJointID joint = dJointCreateContact(world, contact_group, &contacts[i]);
      dJointAttach(joint, body_a, body_b);
    }
  }

  // Holds every body in the plane: pure yaw, fixed height, no vertical or tipping motion.
  // This is what keeps robots upright (grSim's robots tip over); ODE never sees a ground.
  void projectToPlane(dBodyID body, bool keep_yaw) {
    const dReal* p = dBodyGetPosition(body);
    dBodySetPosition(body, p[0], p[1], plane_z_m);
    const dReal* v = dBodyGetLinearVel(body);
    dBodySetLinearVel(body, v[0], v[1], 0.0);
    if (keep_yaw) {
      setYaw(body, yawOf(body));
      dBodySetAngularVel(body, 0.0, 0.0, dBodyGetAngularVel(body)[2]);
    } else {
      // the ball's spin is tracked by the carpet model
      dBodySetAngularVel(body, 0.0, 0.0, 0.0);
    }
  }

  // Discrete contacts let a pair that is apart at the start of a step overlap by up to its
  // closing travel in that step (2.7 cm for a 6.5 m/s ball at 240 Hz: more than the ball's
  // radius). When some pair that is not yet touching could close faster than
  // max_step_penetration_m in this substep, the substep is split so that none can; the
  // solver then holds pairs that are already touching. Costs extra steps only near impacts.
  int microStepsNeeded() {
    moving.clear();
    for (const Robot& r : robots) {
      if (r.present) {
        moving.push_back(
            {planarPosition(r.body), planarVelocity(r.body), config.field.robot_radius_m});
      }
    }
    moving.push_back(
        {planarPosition(ball_body), planarVelocity(ball_body), config.field.ball_radius_m});
    const double dt = substep_dt_s;
    const double max_pen = config.max_step_penetration_m;
    double worst_travel_m = 0.0;
    const auto consider = [&](double gap_m, double closing_mps) {
      const double travel_m = closing_mps * dt;
      if (gap_m > 0.0 && travel_m - gap_m > max_pen) {
        worst_travel_m = std::max(worst_travel_m, travel_m);
      }
    };
    for (std::size_t i = 0; i < moving.size(); ++i) {
      const MovingCircle& a = moving[i];
      for (std::size_t j = i + 1; j < moving.size(); ++j) {
        const MovingCircle& b = moving[j];
        const Vec2 d = b.position_m - a.position_m;
        const double dist = d.norm();
        if (dist <= 0.0) continue;
        consider(dist - a.radius_m - b.radius_m, (a.velocity_mps - b.velocity_mps).dot(d) / dist);
      }
      for (const StaticBox& box : static_boxes) {
        const Vec2 nearest = a.position_m.cwiseMax(box.min_m).cwiseMin(box.max_m);
        const Vec2 d = a.position_m - nearest;
        const double dist = d.norm();
        if (dist <= 0.0) continue;  // centre inside a wall: the contact is already there
        consider(dist - a.radius_m, -a.velocity_mps.dot(d) / dist);
      }
    }
    if (worst_travel_m <= 0.0) return 1;
    return std::min(kMaxMicroSteps, static_cast<int>(std::ceil(worst_travel_m / max_pen)));
  }

  void physicsStep(double dt) {
    for (Robot& r : robots) {
      if (r.present) drive(r, dt);
    }
    for (const Robot& r : robots) {
      if (r.present) actOnBall(r);
    }
    ballFriction(dt);
    dSpaceCollide(space, this, &Impl::nearCallback);
    dRandSetSeed(ode_seed);
    dWorldQuickStep(world, dt);
    ode_seed = dRandGetSeed();
    dJointGroupEmpty(contact_group);
    for (Robot& r : robots) {
      if (r.present) projectToPlane(r.body, true);
    }
    projectToPlane(ball_body, false);
  }

  void substep(std::int64_t substep_index) {
    applyDueCommands(substepTime(substep_index));
    const int splits = microStepsNeeded();
    for (int i = 0; i < splits; ++i) physicsStep(substep_dt_s / splits);
  }
};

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
