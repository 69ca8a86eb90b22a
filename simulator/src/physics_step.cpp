// One substep: due commands, then as many micro-steps as the splitter asks for, each
// driving the robots, acting on the ball, colliding and projecting back to the plane.

#include "world_impl.hpp"

namespace navbench::sim {

using namespace internal;  // the world's private parts (world_impl.hpp)

// Holds every body in the plane: pure yaw, fixed height, no vertical or tipping motion.
// This is what keeps robots upright (grSim's robots tip over); ODE never sees a ground.
void World::Impl::projectToPlane(dBodyID body, bool keep_yaw) {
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

void World::Impl::physicsStep(double dt) {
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

void World::Impl::substep(std::int64_t substep_index) {
  applyDueCommands(substepTime(substep_index));
  const int splits = microStepsNeeded();
  for (int i = 0; i < splits; ++i) physicsStep(substep_dt_s / splits);
}

}  // namespace navbench::sim
