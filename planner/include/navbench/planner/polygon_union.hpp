#pragma once
// Queries on a union of convex polygons (the visibility graph's obstacle model), without
// merging them: overlaps are handled by testing against every polygon.

#include <algorithm>
#include <optional>
#include <vector>

#include "navbench/common/types.hpp"
#include "navbench/planner/convex_polygon.hpp"

namespace navbench::planner {

/// True when `point` is strictly inside one of `polygons` (their boundaries are free).
bool insideAny(const Vec2& point, const std::vector<ConvexPolygon>& polygons);

/// The point nearest to `point` that is strictly inside no polygon: `point` itself when it is
/// free, otherwise the closest point of the union's boundary (on some polygon edge, in a part
/// no other polygon covers), nudged 1 um outward when that keeps it free. nullopt only when no
/// boundary point is free, which cannot happen for finitely many bounded polygons but is
/// reported rather than assumed.
std::optional<Vec2> nearestPointOutside(const Vec2& point,
                                        const std::vector<ConvexPolygon>& polygons);

/// Distance from `p` to the segment a-b, m. Inline: the visibility test's hot path.
inline double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len_sq = d.squaredNorm();
  const double u = len_sq > 0.0 ? std::clamp((p - a).dot(d) / len_sq, 0.0, 1.0) : 0.0;
  return (a + u * d - p).norm();
}

}  // namespace navbench::planner
