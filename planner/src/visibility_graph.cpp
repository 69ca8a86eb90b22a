#include "navbench/planner/visibility_graph.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace navbench::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Side tests treat |cross| below this as collinear, m^2.
constexpr double kCollinear_m2 = 1e-12;
// An escape point is nudged off the boundary by this much when that keeps it free, m.
constexpr double kEscapeNudge_m = 1e-6;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len_sq = d.squaredNorm();
  const double u = len_sq > 0.0 ? std::clamp((p - a).dot(d) / len_sq, 0.0, 1.0) : 0.0;
  return (a + u * d - p).norm();
}

bool insideAny(const Vec2& p, const std::vector<ConvexPolygon>& polygons) {
  for (const auto& polygon : polygons) {
    if ((p - polygon.boundingCenter()).norm() < polygon.boundingRadius() &&
        polygon.containsStrictly(p)) {
      return true;
    }
  }
  return false;
}

bool visible(const Vec2& a, const Vec2& b, const std::vector<ConvexPolygon>& polygons) {
  for (const auto& polygon : polygons) {
    if (pointSegmentDistance(polygon.boundingCenter(), a, b) >= polygon.boundingRadius()) {
      continue;
    }
    if (polygon.segmentCrossesInterior(a, b)) return false;
  }
  return true;
}

// A graph node: a free point (polygon < 0) or vertex `index` of polygon `polygon`.
struct Node {
  Vec2 p;
  int polygon = -1;
  std::size_t index = 0;
};

// A shortest path only turns at a vertex along a supporting line of that vertex's polygon,
// i.e. one that leaves both neighbouring vertices on the same side. Edges that fail this at
// either end can never be on a shortest path, which prunes most vertex pairs before the
// (expensive) visibility test.
bool supportsAt(const Node& node, const Vec2& other, const std::vector<ConvexPolygon>& polygons) {
  if (node.polygon < 0) return true;
  const ConvexPolygon& polygon = polygons[static_cast<std::size_t>(node.polygon)];
  const Vec2 dir = other - node.p;
  const double c_prev = cross(dir, polygon.vertex(node.index + polygon.size() - 1) - node.p);
  const double c_next = cross(dir, polygon.vertex(node.index + 1) - node.p);
  return !((c_prev > kCollinear_m2 && c_next < -kCollinear_m2) ||
           (c_prev < -kCollinear_m2 && c_next > kCollinear_m2));
}

}  // namespace

std::vector<ConvexPolygon> obstaclePolygons(const ObstacleSet& obstacles, double t_s,
                                            const VisibilityGraphParams& params) {
  std::vector<ConvexPolygon> polygons;
  polygons.reserve(obstacles.size());
  const double margin = params.vertex_margin_m;
  for (const auto& c : obstacles.circles()) {
    if (c.radius_m + margin > 0.0) {
      polygons.push_back(
          ConvexPolygon::circumscribing(c.center_m, c.radius_m + margin, params.circle_sides));
    }
  }
  for (const auto& m : obstacles.movingCircles()) {
    if (m.radius_m + margin > 0.0) {
      polygons.push_back(
          ConvexPolygon::circumscribing(m.centerAt(t_s), m.radius_m + margin, params.circle_sides));
    }
  }
  for (const auto& p : obstacles.plannedCircles()) {
    if (p.radius_m + margin > 0.0) {
      polygons.push_back(
          ConvexPolygon::circumscribing(p.centerAt(t_s), p.radius_m + margin, params.circle_sides));
    }
  }
  for (const auto& r : obstacles.rectangles()) {
    const Vec2 grow = Vec2::Constant(r.corner_radius_m + margin);
    const Vec2 lo = r.min_m - grow;
    const Vec2 hi = r.max_m + grow;
    if (hi.x() > lo.x() && hi.y() > lo.y()) polygons.push_back(ConvexPolygon::rectangle(lo, hi));
  }
  return polygons;
}

bool nearestFreePoint(const Vec2& point, const std::vector<ConvexPolygon>& polygons, Vec2& free) {
  if (!insideAny(point, polygons)) {
    free = point;
    return true;
  }
  // The nearest free point lies on the boundary of the union: on some polygon edge, in a
  // part of it that no other polygon covers.
  double best = kInf;
  Vec2 best_point = point;
  std::vector<std::pair<double, double>> parts;
  std::vector<std::pair<double, double>> next_parts;
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const ConvexPolygon& polygon = polygons[i];
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const Vec2 a = polygon.vertex(k);
      const Vec2 b = polygon.vertex(k + 1);
      const Vec2 d = b - a;
      if (pointSegmentDistance(point, a, b) >= best) continue;
      parts.assign(1, {0.0, 1.0});
      for (std::size_t j = 0; j < polygons.size() && !parts.empty(); ++j) {
        double lo = 0.0;
        double hi = 0.0;
        // Grown by a hair, so the surviving parts keep off the other polygon's boundary.
        if (j == i || !polygons[j].interiorInterval(a, b, lo, hi, -kEscapeNudge_m)) continue;
        next_parts.clear();
        for (const auto& [u0, u1] : parts) {
          if (lo > u0) next_parts.emplace_back(u0, std::min(lo, u1));
          if (hi < u1) next_parts.emplace_back(std::max(hi, u0), u1);
        }
        parts.swap(next_parts);
      }
      const double u_point = (point - a).dot(d) / d.squaredNorm();
      for (const auto& [u0, u1] : parts) {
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
  if (best == kInf) return false;
  free = best_point;
  return true;
}

WaypointPath planVisibilityPath(const Vec2& start_m, const Vec2& goal_m,
                                const std::vector<ConvexPolygon>& polygons) {
  WaypointPath result;
  Vec2 start = start_m;
  Vec2 goal = goal_m;
  if (insideAny(start, polygons)) {
    if (!nearestFreePoint(start_m, polygons, start)) return result;
    result.start_escaped = true;
  }
  if (insideAny(goal, polygons)) {
    if (!nearestFreePoint(goal_m, polygons, goal)) return result;
    result.goal_moved = true;
  }

  std::vector<Vec2> route;  // from the (escaped) start to the goal
  if (visible(start, goal, polygons)) {
    route = {start, goal};
  } else {
    std::vector<Node> nodes{{start, -1, 0}, {goal, -1, 0}};
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      for (std::size_t k = 0; k < polygons[i].size(); ++k) {
        const Vec2& v = polygons[i].vertex(k);
        if (!insideAny(v, polygons)) nodes.push_back({v, static_cast<int>(i), k});
      }
    }
    // Dijkstra with edges generated when a node is settled, so pairs beyond the goal's
    // distance are never tested for visibility.
    const std::size_t n = nodes.size();
    std::vector<double> dist(n, kInf);
    std::vector<std::size_t> prev(n, n);
    std::vector<bool> settled(n, false);
    using Entry = std::pair<double, std::size_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    dist[0] = 0.0;
    open.emplace(0.0, 0);
    while (!open.empty()) {
      const auto [d_u, u] = open.top();
      open.pop();
      if (settled[u]) continue;
      settled[u] = true;
      if (u == 1) break;
      for (std::size_t w = 1; w < n; ++w) {
        if (settled[w]) continue;
        const double candidate = d_u + (nodes[w].p - nodes[u].p).norm();
        if (candidate >= dist[w]) continue;
        if (!supportsAt(nodes[u], nodes[w].p, polygons) ||
            !supportsAt(nodes[w], nodes[u].p, polygons) ||
            !visible(nodes[u].p, nodes[w].p, polygons)) {
          continue;
        }
        dist[w] = candidate;
        prev[w] = u;
        open.emplace(candidate, w);
      }
    }
    if (dist[1] == kInf) return result;
    for (std::size_t v = 1; v != n; v = prev[v]) route.push_back(nodes[v].p);
    std::reverse(route.begin(), route.end());
  }

  if (result.start_escaped) result.waypoints_m.push_back(start_m);
  result.waypoints_m.insert(result.waypoints_m.end(), route.begin(), route.end());
  for (std::size_t i = 1; i < result.waypoints_m.size(); ++i) {
    result.length_m += (result.waypoints_m[i] - result.waypoints_m[i - 1]).norm();
  }
  result.status = PathStatus::kFound;
  return result;
}

}  // namespace navbench::planner
