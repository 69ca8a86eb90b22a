// Contacts: one ODE contact joint per touching pair, and the substep splitter that keeps
// fast bodies from tunnelling (docs/simulator.md, "Contacts", "No tunnelling").

#include <algorithm>
#include <cmath>

#include "world_impl.hpp"

namespace navbench::sim {

using namespace internal;  // the world's private parts (world_impl.hpp)

namespace {

// Sphere-sphere and sphere-box give one contact point; two leaves room and costs nothing.
constexpr int kMaxContactsPerPair = 2;
// Below this approach speed contacts do not bounce, so resting contacts stay quiet.
constexpr double kBounceThresholdMps = 0.05;
// Upper bound on the split of one substep, so a pathological state cannot stall a run.
constexpr int kMaxMicroSteps = 32;

}  // namespace

void World::Impl::nearCallback(void* data, dGeomID a, dGeomID b) {
  static_cast<Impl*>(data)->collide(a, b);
}

void World::Impl::collide(dGeomID a, dGeomID b) {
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

// Discrete contacts let a pair that is apart at the start of a step overlap by up to its
// closing travel in that step (2.7 cm for a 6.5 m/s ball at 240 Hz: more than the ball's
// radius). When some pair that is not yet touching could close faster than
// max_step_penetration_m in this substep, the substep is split so that none can; the
// solver then holds pairs that are already touching. Costs extra steps only near impacts.
int World::Impl::microStepsNeeded() {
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

}  // namespace navbench::sim
