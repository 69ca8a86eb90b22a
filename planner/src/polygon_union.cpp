#include "navbench/planner/polygon_union.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace navbench::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A boundary point is nudged off the boundary by this much when that keeps it free, m; the
// other polygons are grown by as much when their covered parts of an edge are cut out.
constexpr double kEscapeNudge_m = 1e-6;

using Interval = std::pair<double, double>;

// The parts of edge a-b (as parameters in [0, 1]) that no polygon but `own` covers.
std::vector<Interval> uncoveredParts(const Vec2& a, const Vec2& b, std::size_t own,
                                     const std::vector<ConvexPolygon>& polygons) {
  std::vector<Interval> parts(1, {0.0, 1.0});
  std::vector<Interval> next_parts;
  for (std::size_t j = 0; j < polygons.size() && !parts.empty(); ++j) {
    double lo = 0.0;
    double hi = 0.0;
    // Grown by a hair, so the surviving parts keep off the other polygon's boundary.
    if (j == own || !polygons[j].interiorInterval(a, b, lo, hi, -kEscapeNudge_m)) continue;
    next_parts.clear();
    for (const auto& [u0, u1] : parts) {
      if (lo > u0) next_parts.emplace_back(u0, std::min(lo, u1));
      if (hi < u1) next_parts.emplace_back(std::max(hi, u0), u1);
    }
    parts.swap(next_parts);
  }
  return parts;
}

}  // namespace

bool insideAny(const Vec2& p, const std::vector<ConvexPolygon>& polygons) {
  for (const auto& polygon : polygons) {
    if ((p - polygon.boundingCenter()).norm() < polygon.boundingRadius() &&
        polygon.containsStrictly(p)) {
      return true;
    }
  }
  return false;
}

std::optional<Vec2> nearestPointOutside(const Vec2& point,
                                        const std::vector<ConvexPolygon>& polygons) {
  if (!insideAny(point, polygons)) return point;
  // The nearest free point lies on the boundary of the union: on some polygon edge, in a
  // part of it that no other polygon covers.
  double best = kInf;
  Vec2 best_point = point;
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const ConvexPolygon& polygon = polygons[i];
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const Vec2& a = polygon.vertex(k);
      const Vec2& b = polygon.vertex(k + 1);
      const Vec2 d = b - a;
      if (pointSegmentDistance(point, a, b) >= best) continue;
      const double u_point = (point - a).dot(d) / d.squaredNorm();
      for (const auto& [u0, u1] : uncoveredParts(a, b, i, polygons)) {
        const Vec2 q = a + std::clamp(u_point, u0, u1) * d;
        const double dist = (q - point).norm();
        if (dist < best) {
          best = dist;
          const Vec2 nudged = q + kEscapeNudge_m * Vec2(d.y(), -d.x()).normalized();
          best_point = insideAny(nudged, polygons) ? q : nudged;
        }
      }
    }
  }
  if (best == kInf) return std::nullopt;
  return best_point;
}

}  // namespace navbench::planner
