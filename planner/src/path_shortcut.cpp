#include "navbench/planner/path_shortcut.hpp"

#include <algorithm>
#include <cmath>

namespace navbench::planner {
namespace {

// Point i of `points` moved toward the chord of its neighbours as far as both legs stay free.
Vec2 tightenedCorner(const std::vector<Vec2>& points, std::size_t i, const SegmentCheck& free,
                     int bisections) {
  const Vec2& a = points[i - 1];
  const Vec2& b = points[i + 1];
  const Vec2& v = points[i];
  const Vec2 ab = b - a;
  const double len_sq = ab.squaredNorm();
  const double u = len_sq > 0.0 ? std::clamp((v - a).dot(ab) / len_sq, 0.0, 1.0) : 0.0;
  const Vec2 target = a + u * ab;
  auto legsFree = [&](double lambda) {
    const Vec2 moved = v + lambda * (target - v);
    return free.segmentFree(a, moved) && free.segmentFree(moved, b);
  };
  double lo = 0.0;
  double hi = 1.0;
  if (legsFree(1.0)) {
    lo = 1.0;
  } else {
    for (int k = 0; k < bisections; ++k) {
      const double mid = 0.5 * (lo + hi);
      (legsFree(mid) ? lo : hi) = mid;
    }
  }
  return v + lo * (target - v);
}

}  // namespace

std::vector<Vec2> pullString(const std::vector<Vec2>& points, const SegmentCheck& free) {
  std::vector<Vec2> out{points.front()};
  std::size_t i = 0;
  while (i + 1 < points.size()) {
    std::size_t visible = i + 1;  // consecutive points are connected by the path itself
    std::size_t hidden = points.size() - 1;
    if (hidden > visible && free.segmentFree(points[i], points[hidden])) visible = hidden;
    while (hidden > visible + 1) {
      const std::size_t mid = visible + (hidden - visible) / 2;
      (free.segmentFree(points[i], points[mid]) ? visible : hidden) = mid;
    }
    out.push_back(points[visible]);
    i = visible;
  }
  return out;
}

std::vector<Vec2> densify(const std::vector<Vec2>& points, double spacing_m) {
  std::vector<Vec2> out{points.front()};
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec2& a = points[i - 1];
    const Vec2& b = points[i];
    const auto pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing_m)));
    for (int k = 1; k <= pieces; ++k) {
      out.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
    }
  }
  return out;
}

std::vector<Vec2> tightenCorners(std::vector<Vec2> points, const SegmentCheck& free,
                                 const CornerTightening& tightening) {
  const long budget_end = free.work() + tightening.work_budget;
  for (int sweep = 0; sweep < tightening.sweeps && free.work() < budget_end; ++sweep) {
    for (std::size_t i = 1; i + 1 < points.size() && free.work() < budget_end; ++i) {
      points[i] = tightenedCorner(points, i, free, tightening.bisections);
    }
    points = pullString(points, free);
  }
  return points;
}

std::vector<Vec2> shortcutPath(const std::vector<Vec2>& points, const SegmentCheck& free,
                               const PathShortcut& shortcut) {
  return tightenCorners(pullString(densify(points, shortcut.densify_m), free), free,
                        shortcut.tightening);
}

}  // namespace navbench::planner
