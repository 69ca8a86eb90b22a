// Building the world: ODE setup, walls and goals, the robot and ball bodies, the omni
// wheel model; and the small helpers placement and reset use.

#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "world_impl.hpp"

namespace navbench::sim {

using namespace internal;  // the world's private parts (world_impl.hpp)

namespace {

// ODE keeps global state; initialise it once per process and never close it, because
// worlds may be created and destroyed in any order.
void initOdeOnce() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  dAllocateODEDataForThread(dAllocateMaskAll);
}

}  // namespace

World::Impl::Impl(const WorldConfig& cfg) : config(cfg) {
  params::check(config, "WorldConfig");
  config.validate();  // on the config itself too: a field built in code has no division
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

World::Impl::~Impl() {
  dJointGroupDestroy(contact_group);
  dSpaceDestroy(space);  // destroys the geoms too (cleanup mode is on by default)
  dWorldDestroy(world);  // and the bodies
}

void World::Impl::addWall(double cx, double cy, double lx, double ly) {
  dGeomID g = dCreateBox(space, lx, ly, config.wall_height_m);
  dGeomSetPosition(g, cx, cy, config.wall_height_m / 2.0);
  dGeomSetData(g, &wall_tag);
  dGeomSetCategoryBits(g, kWallBit);
  dGeomSetCollideBits(g, kRobotBit | kBallBit);
  const Vec2 half(lx / 2.0, ly / 2.0);
  static_boxes.push_back({Vec2(cx, cy) - half, Vec2(cx, cy) + half});
}

void World::Impl::buildWalls() {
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

void World::Impl::buildRobots() {
  const FieldGeometry& f = config.field;
  const int per_team = f.max_robots_per_team;
  robots.resize(2 * static_cast<std::size_t>(per_team));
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

void World::Impl::buildBall() {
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

void World::Impl::buildWheelModel() {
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
    throw std::invalid_argument("WorldConfig: omni.wheel_angles_deg cannot drive all 3 axes");
  }
  wrench_to_wheels = wheels_to_wrench.transpose() * gram.inverse();
}

World::Impl::Robot* World::Impl::find(const RobotKey& key) {
  const int per_team = config.field.max_robots_per_team;
  if (key.team != Team::kBlue && key.team != Team::kYellow) return nullptr;
  if (key.id < 0 || key.id >= per_team) return nullptr;
  return &robots[static_cast<std::size_t>(static_cast<int>(key.team)) *
                     static_cast<std::size_t>(per_team) +
                 static_cast<std::size_t>(key.id)];
}

void World::Impl::removeRobot(Robot& r) {
  r.present = false;
  r.pending.clear();
  r.active = RobotCommand{};
  r.active.robot = r.key;
  dBodyDisable(r.body);
  dGeomDisable(r.geom);
}

void World::Impl::resetBall() {
  dBodySetPosition(ball_body, 0.0, 0.0, plane_z_m);
  dBodySetLinearVel(ball_body, 0.0, 0.0, 0.0);
  dBodySetAngularVel(ball_body, 0.0, 0.0, 0.0);
  ball_rim_velocity_mps.setZero();
}

bool World::Impl::insideWalls(const Vec2& p, double radius) const {
  return std::abs(p.x()) <= wall_x_m - radius && std::abs(p.y()) <= wall_y_m - radius;
}

double World::Impl::substepTime(std::int64_t substep_index) const {
  return static_cast<double>(substep_index) /
         (config.frame_rate_hz * static_cast<double>(config.substeps_per_frame));
}

}  // namespace navbench::sim
