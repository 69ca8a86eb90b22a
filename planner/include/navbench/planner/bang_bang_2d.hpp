#pragma once
// Time-optimal 2D bang-bang motion with both axes synchronised to end together.

#include <vector>

#include "navbench/common/types.hpp"
#include "navbench/planner/bang_bang_1d.hpp"
#include "navbench/planner/motion_limits.hpp"

namespace navbench::planner {

/// A planar kinematic state in the field frame.
struct State2D {
  Vec2 position_m = Vec2::Zero();
  Vec2 velocity_mps = Vec2::Zero();
};

/// One evaluated instant of a trajectory (field frame, t in seconds since its start).
struct TrajectoryPoint {
  double t_s = 0.0;
  Vec2 position_m = Vec2::Zero();
  Vec2 velocity_mps = Vec2::Zero();
  Vec2 acceleration_mps2 = Vec2::Zero();
};

/// Two BangBang1D profiles, x with the share cos(alpha) of every limit and y with sin(alpha),
/// where alpha is found by bisection so that both axes take the same time. The speed and
/// acceleration norms therefore stay within the limits (except an initial |v0| > vmax,
/// which is braked down first).
///
/// When no alpha equalises the times (possible with non-zero target velocities), the
/// closest one is used and the faster axis finishes early and continues at its target
/// velocity.
class BangBang2D {
 public:
  BangBang2D() = default;
  /// Throws std::invalid_argument on invalid limits.
  BangBang2D(const State2D& start, const State2D& target, const MotionLimits& limits);

  double duration() const { return duration_s_; }
  TrajectoryPoint at(double t_s) const;
  Vec2 position(double t_s) const { return {x_.position(t_s), y_.position(t_s)}; }
  Vec2 velocity(double t_s) const { return {x_.velocity(t_s), y_.velocity(t_s)}; }
  Vec2 acceleration(double t_s) const { return {x_.acceleration(t_s), y_.acceleration(t_s)}; }

  const BangBang1D& x() const { return x_; }
  const BangBang1D& y() const { return y_; }
  /// The limit split angle alpha, rad in (0, pi/2).
  double splitAngle() const { return alpha_rad_; }

 private:
  BangBang1D x_;
  BangBang1D y_;
  double duration_s_ = 0.0;
  double alpha_rad_ = 0.0;
};

/// Samples any trajectory with at(t) and duration() every dt_s from 0, always including the
/// end point. Throws std::invalid_argument unless dt_s > 0.
template <class Trajectory>
std::vector<TrajectoryPoint> sampleTrajectory(const Trajectory& trajectory, double dt_s);

}  // namespace navbench::planner

#include "navbench/planner/detail/sample_trajectory.hpp"
