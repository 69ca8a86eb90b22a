#pragma once
// The one free-space query: where a point robot may stand at one instant, and the free point
// nearest to a blocked one (a start to escape from, a goal to move off an obstacle). TBB and
// OMPL ask nearestFree, each with its own NearestFreeSearch; VG's own model is the polygon
// union, whose exact nearest point (nearestPointOutside) is also nearestFree's first stage.

#include <optional>
#include <utility>

#include "navbench/common/field.hpp"
#include "navbench/common/types.hpp"
#include "navbench/planner/obstacles.hpp"
#include "navbench/planner/visibility_graph.hpp"

namespace navbench::planner {

/// An axis-aligned box, e.g. the field plus its run-off (planningBox).
struct Box {
  Vec2 lo_m = Vec2::Zero();
  Vec2 hi_m = Vec2::Zero();
  bool contains(const Vec2& p) const {
    return p.x() >= lo_m.x() && p.x() <= hi_m.x() && p.y() >= lo_m.y() && p.y() <= hi_m.y();
  }
  /// Distance to the nearest side from inside (negative outside along an axis), m.
  double insideDistance(const Vec2& p) const;
  /// `p` moved into the box shrunk by inset_m on every side.
  Vec2 clamp(const Vec2& p, double inset_m) const;
};

/// The field plus its run-off area: the robot can physically be nowhere else.
Box planningBox(const FieldGeometry& field);

/// Free space at one instant: at least `margin_m` from every (inflated) obstacle at time t_s
/// and, when bounded, at least as far inside the bounds.
class FreeSpace {
 public:
  FreeSpace(const ObstacleSet& obstacles, double t_s, double margin_m,
            std::optional<Box> bounds = std::nullopt)
      : obstacles_(&obstacles), t_s_(t_s), margin_m_(margin_m), bounds_(std::move(bounds)) {}

  /// Distance to the nearest obstacle or side of the bounds, m; negative inside one.
  double clearance(const Vec2& p) const;
  bool isFree(const Vec2& p) const { return clearance(p) >= margin_m_; }
  /// `p` moved inside the bounds by inset_m (unchanged without bounds).
  Vec2 intoBounds(const Vec2& p, double inset_m) const {
    return bounds_ ? bounds_->clamp(p, inset_m) : p;
  }

  const ObstacleSet& obstacles() const { return *obstacles_; }
  double time() const { return t_s_; }
  double margin() const { return margin_m_; }

 private:
  const ObstacleSet* obstacles_;
  double t_s_;
  double margin_m_;
  std::optional<Box> bounds_;
};

/// Rings around the blocked point, nearest first; the first ring with a free point answers.
struct RingSearch {
  double max_radius_m = 3.0;      ///< the last ring, m
  double ring_step_m = 0.01;      ///< spacing of the rings near the point, m
  double far_ring_step_m = 0.05;  ///< spacing of the rings from far_from_m on, m
  double far_from_m = 0.5;        ///< where the far spacing starts, m
  double point_spacing_m = 0.02;  ///< about this far apart along a ring, m
  int min_points = 8;             ///< points per ring, at least...
  int max_points = 128;           ///< ...and at most
  /// Which free point of the first ring with one: the clearest, or the first counted
  /// counter-clockwise from +x.
  enum class Pick { kClearest, kFirst };
  Pick pick = Pick::kClearest;
};

/// How nearestFree searches. The stages run in order until one finds a free point.
struct NearestFreeSearch {
  /// 0. The point is first moved this far inside the bounds (a bounded space only), m.
  double bounds_inset_m = 0.0;
  /// 1. The exact nearest point outside the obstacles' polygons (obstaclePolygons at the
  ///    space's time, with these parameters), moved into the bounds; skipped when unset.
  std::optional<VisibilityGraphParams> polygons;
  /// 2. Rings around the point (max_radius_m 0: none).
  RingSearch rings;
};

/// The free point nearest to `point` by `search`: `point` (moved into the bounds) when that
/// is free; nullopt when no stage finds one.
std::optional<Vec2> nearestFree(const FreeSpace& space, const Vec2& point,
                                const NearestFreeSearch& search);

}  // namespace navbench::planner
