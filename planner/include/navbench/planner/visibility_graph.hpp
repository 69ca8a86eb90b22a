#pragma once
// Shortest polygonal paths around convex obstacles: visibility graph + Dijkstra (thesis
// chapter 3, strategy VG).

#include <vector>

#include "navbench/common/types.hpp"
#include "navbench/planner/convex_polygon.hpp"
#include "navbench/planner/obstacles.hpp"

namespace navbench::planner {

struct VisibilityGraphParams {
  /// Robots (circles) become regular N-gons that contain them.
  int circle_sides = 8;
  /// Polygons are grown by this much beyond the inflated obstacles, m, so that a path
  /// running along a polygon edge still keeps a sliver of clearance.
  double vertex_margin_m = 0.01;
};

enum class PathStatus {
  kFound,
  kNoPath,  ///< the goal (or its nearest free point) is enclosed
};

struct WaypointPath {
  PathStatus status = PathStatus::kNoPath;
  /// Start first, then any escape point, the turning vertices, and the (possibly moved)
  /// goal last. Empty when status is kNoPath.
  std::vector<Vec2> waypoints_m;
  double length_m = 0.0;
  /// The start was inside an obstacle; waypoints_m[1] is the nearest free point.
  bool start_escaped = false;
  /// The goal was inside an obstacle; the path ends at the nearest free point instead.
  bool goal_moved = false;
};

/// The obstacles of `obstacles` (already inflated) as polygons at time t_s: circles and
/// moving circles as circumscribing N-gons, rectangles as boxes grown by their corner radius.
std::vector<ConvexPolygon> obstaclePolygons(const ObstacleSet& obstacles, double t_s,
                                            const VisibilityGraphParams& params = {});

/// Shortest path from start to goal that enters no polygon's interior. Overlapping polygons
/// need no merging: vertices strictly inside another polygon are dropped, which leaves
/// exactly the convex corners of the union, the only places a shortest path turns.
/// A start or goal inside an obstacle is first moved to its nearest free point
/// (nearestPointOutside, polygon_union.hpp).
WaypointPath planVisibilityPath(const Vec2& start_m, const Vec2& goal_m,
                                const std::vector<ConvexPolygon>& polygons);

}  // namespace navbench::planner
