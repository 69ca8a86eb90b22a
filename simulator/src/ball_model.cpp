// The ball on the carpet: kick and dribble at a robot's front, sliding and rolling friction
// (docs/simulator.md, "Ball carpet friction", "Kick / dribble").

#include <algorithm>
#include <cmath>

#include "world_impl.hpp"

namespace navbench::sim {

using namespace internal;  // the world's private parts (world_impl.hpp)

namespace {

// For a solid sphere (I = 2/5 m r^2) carpet friction that slows the centre by a speeds the
// rim up by 5/2 a, so the slip closes at 7/2 a.
constexpr double kSolidSphereRimGain = 2.5;
constexpr double kSolidSphereSlipGain = 3.5;

}  // namespace

// Kick and dribble act on a ball touching the robot's front.
void World::Impl::actOnBall(const Robot& r) {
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
void World::Impl::ballFriction(double dt) {
  const Vec2 velocity = planarVelocity(ball_body);
  const Vec2 slip = velocity - ball_rim_velocity_mps;
  const double slip_speed = slip.norm();
  Vec2 accel = Vec2::Zero();
  if (slip_speed > config.ball_roll_threshold_mps) {
    const Vec2 dir = slip / slip_speed;
    // finish the slip exactly within this substep rather than overshooting it
    const double decel =
        std::min(config.ball_sliding_decel_mps2, slip_speed / (kSolidSphereSlipGain * dt));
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

}  // namespace navbench::sim
