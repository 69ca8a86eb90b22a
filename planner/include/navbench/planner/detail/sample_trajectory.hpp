#pragma once
// Template definition for sampleTrajectory (declared in bang_bang_2d.hpp).

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace navbench::planner {

template <class Trajectory>
std::vector<TrajectoryPoint> sampleTrajectory(const Trajectory& trajectory, double dt_s) {
  if (!(dt_s > 0.0)) {
    throw std::invalid_argument("sampleTrajectory: dt_s must be > 0, got " + std::to_string(dt_s));
  }
  const double duration_s = trajectory.duration();
  // Integer steps so that rounding never drops or duplicates a sample.
  const auto steps = static_cast<long>(std::floor(duration_s / dt_s));
  std::vector<TrajectoryPoint> points;
  points.reserve(static_cast<std::size_t>(steps) + 2);
  for (long i = 0; i <= steps; ++i) points.push_back(trajectory.at(static_cast<double>(i) * dt_s));
  if (points.back().t_s < duration_s) points.push_back(trajectory.at(duration_s));
  return points;
}

}  // namespace navbench::planner
