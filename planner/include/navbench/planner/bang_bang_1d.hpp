#pragma once
// Time-optimal, acceleration-limited 1D motion (no jerk limit): the closed form of
// reference.md "Bang-bang trajectories", extended to a separate braking limit.

#include <array>

#include "navbench/planner/motion_limits.hpp"

namespace navbench::planner {

/// Position, velocity and acceleration of a 1D profile at one instant (m, m/s, m/s^2).
struct State1D {
  double s_m = 0.0;
  double v_mps = 0.0;
  double a_mps2 = 0.0;
};

/// The fastest motion from (s0, v0) to (s1, v1) under MotionLimits, as at most five phases
/// of constant acceleration: ramp to a peak velocity (through zero if needed, which splits
/// it into a braking and an accelerating phase), cruise at vmax, ramp to v1.
///
/// Inputs may have |v0| > vmax: the profile then brakes to vmax first (or straight to v1
/// when that is shorter), so |v| <= max(vmax, |v0|) holds throughout. A target speed
/// |v1| > vmax is accepted and raises the cruise cap to |v1|.
///
/// Time t is seconds since the start. Before 0 the start state is returned; after
/// duration() the profile continues at constant velocity v1 (it holds still when v1 = 0).
class BangBang1D {
 public:
  /// A profile that stays at s = 0 with zero duration.
  BangBang1D() = default;
  /// Throws std::invalid_argument on non-positive or non-finite limits.
  BangBang1D(double s0_m, double v0_mps, double s1_m, double v1_mps, const MotionLimits& limits);

  double duration() const { return duration_s_; }
  State1D at(double t_s) const;
  double position(double t_s) const { return at(t_s).s_m; }
  double velocity(double t_s) const { return at(t_s).v_mps; }
  double acceleration(double t_s) const { return at(t_s).a_mps2; }

  /// Largest |v| reached; the cruise speed when the profile cruises.
  double peakSpeed() const;
  /// Number of constant-acceleration phases (0 to 5); exposed for tests and docs.
  int phaseCount() const { return phase_count_; }

 private:
  struct Phase {
    double t0_s;
    double s0_m;
    double v0_mps;
    double a_mps2;
  };
  void push(double duration_s, double a_mps2);
  void rampTo(double v_mps, const MotionLimits& limits);

  std::array<Phase, 5> phases_{};
  int phase_count_ = 0;
  double duration_s_ = 0.0;
  // Running end state while building; afterwards the exact target.
  double s_end_m_ = 0.0;
  double v_end_mps_ = 0.0;
  double s_start_m_ = 0.0;
  double v_start_mps_ = 0.0;
};

/// Distance covered while changing velocity monotonically from va to vb at the limits
/// (braking while |v| shrinks, accelerating while it grows), m. Signed like the velocities.
double rampDistance(double va_mps, double vb_mps, const MotionLimits& limits);

}  // namespace navbench::planner
