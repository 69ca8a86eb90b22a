#include "navbench/planner/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

namespace navbench::planner {

double StaticCircle::distance(const Vec2& point, double /*t_s*/) const {
  return (point - center_m).norm() - radius_m;
}

double StaticRectangle::distance(const Vec2& point, double /*t_s*/) const {
  // Per-axis distance outside the box (negative when inside along that axis).
  const Vec2 center = 0.5 * (min_m + max_m);
  const Vec2 half = 0.5 * (max_m - min_m);
  const Vec2 q = (point - center).cwiseAbs() - half;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(std::max(q.x(), q.y()), 0.0);
  return outside + inside - corner_radius_m;
}

Vec2 MovingCircle::centerAt(double t_s) const {
  return center_m + velocity_mps * std::clamp(t_s, 0.0, horizon_s);
}

double MovingCircle::distance(const Vec2& point, double t_s) const {
  return (point - centerAt(t_s)).norm() - radius_m;
}

Vec2 PlannedCircle::centerAt(double t_s) const {
  if (samples.empty()) return Vec2::Zero();
  if (!(t_s > samples.front().t_s)) return samples.front().position_m;
  if (t_s >= samples.back().t_s) return samples.back().position_m;
  // First sample strictly after t_s; it has a predecessor because t_s > front's time.
  const auto next =
      std::upper_bound(samples.begin(), samples.end(), t_s,
                       [](double t, const TrajectoryPoint& sample) { return t < sample.t_s; });
  const auto prev = std::prev(next);
  const double span_s = next->t_s - prev->t_s;
  const double u = span_s > 0.0 ? (t_s - prev->t_s) / span_s : 1.0;
  return prev->position_m + u * (next->position_m - prev->position_m);
}

double PlannedCircle::distance(const Vec2& point, double t_s) const {
  return (point - centerAt(t_s)).norm() - radius_m;
}

ObstacleSet::ObstacleSet(double robot_radius_m) : robot_radius_m_(robot_radius_m) {
  if (!std::isfinite(robot_radius_m) || robot_radius_m < 0.0) {
    throw std::invalid_argument("ObstacleSet: robot_radius_m must be finite and >= 0, got " +
                                std::to_string(robot_radius_m));
  }
}

void ObstacleSet::add(const StaticCircle& physical) {
  circles_.push_back(physical.inflated(robot_radius_m_));
}
void ObstacleSet::add(const StaticRectangle& physical) {
  rectangles_.push_back(physical.inflated(robot_radius_m_));
}
void ObstacleSet::add(const MovingCircle& physical) {
  moving_.push_back(physical.inflated(robot_radius_m_));
}

void ObstacleSet::add(const PlannedCircle& physical) {
  if (physical.samples.empty()) {
    throw std::invalid_argument("ObstacleSet::add(PlannedCircle): no samples");
  }
  double previous_t_s = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < physical.samples.size(); ++i) {
    const TrajectoryPoint& sample = physical.samples[i];
    if (!std::isfinite(sample.t_s) || !sample.position_m.allFinite() || sample.t_s < previous_t_s) {
      throw std::invalid_argument(
          "ObstacleSet::add(PlannedCircle): sample " + std::to_string(i) +
          " is not finite or goes back in time (t=" + std::to_string(sample.t_s) + " s)");
    }
    previous_t_s = sample.t_s;
  }
  planned_.push_back(physical.inflated(robot_radius_m_));
}

double ObstacleSet::distance(const Vec2& point, double t_s) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& c : circles_) d = std::min(d, c.distance(point, t_s));
  for (const auto& r : rectangles_) d = std::min(d, r.distance(point, t_s));
  for (const auto& m : moving_) d = std::min(d, m.distance(point, t_s));
  for (const auto& p : planned_) d = std::min(d, p.distance(point, t_s));
  return d;
}

}  // namespace navbench::planner
