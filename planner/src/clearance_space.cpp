#include "navbench/planner/clearance_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace navbench::planner {
namespace {

// The minimum step grows with the obstacles' rounding radius. The bound holds for any radius;
// the cap keeps the last-valid point a planner gets back from a blocked segment within a few
// centimetres of the truth, m.
constexpr double kMaxRoundingForStep_m = 0.1;

}  // namespace

double roundingRadius(const ObstacleSet& obstacles) {
  double r = std::numeric_limits<double>::infinity();
  for (const auto& c : obstacles.circles()) r = std::min(r, c.radius_m);
  for (const auto& b : obstacles.rectangles()) r = std::min(r, b.corner_radius_m);
  for (const auto& m : obstacles.movingCircles()) r = std::min(r, m.radius_m);
  for (const auto& p : obstacles.plannedCircles()) r = std::min(r, p.radius_m);
  return std::max(r, 0.0);
}

ClearanceSpace::ClearanceSpace(const ObstacleSet& obstacles, const Box& box, double margin_m,
                               double clearance_m, std::vector<Vec2> endpoints_m)
    : hard_(obstacles, 0.0, margin_m, box),
      box_(box),
      margin_m_(margin_m),
      clearance_m_(std::max(margin_m, clearance_m)),
      endpoints_m_(std::move(endpoints_m)) {
  // Two points at distance >= m from a union of discs of radius >= rho see no disc between
  // them when they are at most 2 sqrt(2 rho m + m^2) apart (the disc centres are >= rho + m
  // from both ends). So a step never needs to be shorter than that, which keeps a segment
  // grazing an obstacle from crawling at the margin. Half-planes, like the walls of the box,
  // are unions of discs of any radius.
  const double rho = std::min(roundingRadius(obstacles), kMaxRoundingForStep_m);
  min_step_m_ = 2.0 * std::sqrt(2.0 * rho * margin_m + margin_m * margin_m);
}

double ClearanceSpace::required(const Vec2& p) const {
  double r = clearance_m_;
  for (const Vec2& e : endpoints_m_) r = std::min(r, (p - e).norm());
  return std::max(margin_m_, r);
}

double ClearanceSpace::validFraction(const Vec2& a, const Vec2& b) const {
  const double length_m = (b - a).norm();
  if (length_m == 0.0) return valid(a) ? 1.0 : 0.0;
  double s_m = 0.0;
  double last_valid_m = 0.0;
  while (true) {
    const Vec2 p = a + (b - a) * (s_m / length_m);
    const double d = distance(p);
    if (d < required(p)) return last_valid_m / length_m;
    last_valid_m = s_m;
    if (s_m >= length_m) return 1.0;
    s_m = std::min(length_m, s_m + std::max(d, min_step_m_));
  }
}

}  // namespace navbench::planner
