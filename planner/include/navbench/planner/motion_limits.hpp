#pragma once
// Kinematic limits of a robot, shared by every trajectory primitive.

namespace navbench::planner {

/// Translational limits. "Accelerating" means |v| grows; "braking" means |v| shrinks, so a
/// robot moving away from its goal brakes to zero before it accelerates back.
struct MotionLimits {
  double vmax_mps = 3.0;    ///< speed limit, m/s (reference.md "Robot limits")
  double accel_mps2 = 3.0;  ///< limit while |v| increases, m/s^2
  double brake_mps2 = 3.0;  ///< limit while |v| decreases, m/s^2

  /// Each limit multiplied by `factor`; how the 2D primitive splits limits between axes.
  MotionLimits scaled(double factor) const {
    return {vmax_mps * factor, accel_mps2 * factor, brake_mps2 * factor};
  }
};

/// Throws std::invalid_argument naming the offending field unless every limit is finite and
/// positive.
void validate(const MotionLimits& limits);

}  // namespace navbench::planner
