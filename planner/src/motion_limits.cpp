#include "navbench/planner/motion_limits.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace navbench::planner {
namespace {

void requirePositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("MotionLimits.") + name +
                                " must be finite and > 0, got " + std::to_string(value));
  }
}

}  // namespace

void validate(const MotionLimits& limits) {
  requirePositive(limits.vmax_mps, "vmax_mps");
  requirePositive(limits.accel_mps2, "accel_mps2");
  requirePositive(limits.brake_mps2, "brake_mps2");
}

}  // namespace navbench::planner
