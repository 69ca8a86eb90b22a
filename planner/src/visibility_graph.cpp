#include "navbench/planner/visibility_graph.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "navbench/planner/polygon_union.hpp"

namespace navbench::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Side tests treat |cross| below this as collinear, m^2.
constexpr double kCollinear_m2 = 1e-12;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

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

// Dijkstra over start, goal and the free polygon corners, with edges generated when a node
// is settled, so pairs beyond the goal's distance are never tested for visibility. Empty
// when the goal is enclosed.
std::vector<Vec2> shortestRoute(const Vec2& start, const Vec2& goal,
                                const std::vector<ConvexPolygon>& polygons) {
  std::vector<Node> nodes{{start, -1, 0}, {goal, -1, 0}};
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    for (std::size_t k = 0; k < polygons[i].size(); ++k) {
      const Vec2& v = polygons[i].vertex(k);
      if (!insideAny(v, polygons)) nodes.push_back({v, static_cast<int>(i), k});
    }
  }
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
  std::vector<Vec2> route;
  if (dist[1] == kInf) return route;
  for (std::size_t v = 1; v != n; v = prev[v]) route.push_back(nodes[v].p);
  std::reverse(route.begin(), route.end());
  return route;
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

WaypointPath planVisibilityPath(const Vec2& start_m, const Vec2& goal_m,
                                const std::vector<ConvexPolygon>& polygons) {
  WaypointPath result;
  Vec2 start = start_m;
  Vec2 goal = goal_m;
  if (insideAny(start, polygons)) {
    const auto free = nearestPointOutside(start_m, polygons);
    if (!free) return result;
    start = *free;
    result.start_escaped = true;
  }
  if (insideAny(goal, polygons)) {
    const auto free = nearestPointOutside(goal_m, polygons);
    if (!free) return result;
    goal = *free;
    result.goal_moved = true;
  }

  std::vector<Vec2> route;  // from the (escaped) start to the goal
  if (visible(start, goal, polygons)) {
    route = {start, goal};
  } else {
    route = shortestRoute(start, goal, polygons);
    if (route.empty()) return result;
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
