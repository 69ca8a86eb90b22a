#include "navbench/planner/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "navbench/planner/polygon_union.hpp"

namespace navbench::planner {
namespace {

std::optional<Vec2> nearestOnPolygons(const FreeSpace& space, const Vec2& center,
                                      const NearestFreeSearch& search) {
  const std::vector<ConvexPolygon> polygons =
      obstaclePolygons(space.obstacles(), space.time(), *search.polygons);
  const auto outside = nearestPointOutside(center, polygons);
  if (!outside) return std::nullopt;
  const Vec2 candidate = space.intoBounds(*outside, search.bounds_inset_m);
  if (space.isFree(candidate)) return candidate;
  return std::nullopt;
}

std::optional<Vec2> nearestOnRings(const FreeSpace& space, const Vec2& center,
                                   const RingSearch& rings) {
  const double two_pi = 2.0 * M_PI;
  double r = 0.0;
  while (r < rings.max_radius_m) {
    r = std::min(rings.max_radius_m,
                 r + (r < rings.far_from_m ? rings.ring_step_m : rings.far_ring_step_m));
    const int n = std::clamp(static_cast<int>(std::ceil(two_pi * r / rings.point_spacing_m)),
                             rings.min_points, rings.max_points);
    double best_d = -std::numeric_limits<double>::infinity();
    std::optional<Vec2> best;
    for (int k = 0; k < n; ++k) {
      const double a = two_pi * k / n;
      const Vec2 q = center + r * Vec2(std::cos(a), std::sin(a));
      const double d = space.clearance(q);
      if (!(d >= space.margin())) continue;
      if (rings.pick == RingSearch::Pick::kFirst) return q;
      if (d > best_d) {
        best_d = d;
        best = q;
      }
    }
    if (best) return best;
  }
  return std::nullopt;
}

}  // namespace

double Box::insideDistance(const Vec2& p) const {
  return std::min({p.x() - lo_m.x(), hi_m.x() - p.x(), p.y() - lo_m.y(), hi_m.y() - p.y()});
}

Vec2 Box::clamp(const Vec2& p, double inset_m) const {
  return {std::clamp(p.x(), lo_m.x() + inset_m, hi_m.x() - inset_m),
          std::clamp(p.y(), lo_m.y() + inset_m, hi_m.y() - inset_m)};
}

Box planningBox(const FieldGeometry& field) {
  const Vec2 half(field.halfLength() + field.boundary_width_m,
                  field.halfWidth() + field.boundary_width_m);
  return {-half, half};
}

double FreeSpace::clearance(const Vec2& p) const {
  const double d = obstacles_->distance(p, t_s_);
  return bounds_ ? std::min(d, bounds_->insideDistance(p)) : d;
}

std::optional<Vec2> nearestFree(const FreeSpace& space, const Vec2& point,
                                const NearestFreeSearch& search) {
  const Vec2 center = space.intoBounds(point, search.bounds_inset_m);
  if (space.isFree(center)) return center;
  if (search.polygons) {
    if (auto found = nearestOnPolygons(space, center, search)) return found;
  }
  return nearestOnRings(space, center, search.rings);
}

}  // namespace navbench::planner
