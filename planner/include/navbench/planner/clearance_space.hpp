#pragma once
// Free space as a geometric planner (OMPL) sees it: the obstacles at t = 0 inside the planning
// box, a point valid at a required clearance, and segments checked by stepping along them.
//
// A point is valid when its distance (FreeSpace::clearance) is at least the required
// clearance: `clearance_m` in general, shrinking to the hard margin near the given endpoints
// (a start or goal close to an obstacle stays reachable, along a cone that leaves it no
// closer than it already is). With clearance = margin this is the hard model.

#include <vector>

#include "navbench/planner/free_space.hpp"
#include "navbench/planner/path_shortcut.hpp"

namespace navbench::planner {

class ClearanceSpace final : public SegmentCheck {
 public:
  ClearanceSpace(const ObstacleSet& obstacles, const Box& box, double margin_m,
                 double clearance_m = 0.0, std::vector<Vec2> endpoints_m = {});

  /// The clearance point p must keep, m.
  double required(const Vec2& p) const;
  /// A lower bound on the distance to the nearest obstacle or box side at t = 0; like each
  /// obstacle's distance, it changes by at most 1 m per metre moved. Counts a query.
  double distance(const Vec2& p) const {
    ++queries_;
    return hard_.clearance(p);
  }
  bool valid(const Vec2& p) const { return distance(p) >= required(p); }

  /// Walks a -> b checking that points are valid. A step is the local distance (every point
  /// within it is free, the distance being 1-Lipschitz) or the minimum step (free by the disc
  /// argument, see the constructor), whichever is longer; so a segment this accepts never
  /// enters an obstacle, between steps included. Returns the fraction of the segment known
  /// valid (1 when valid).
  double validFraction(const Vec2& a, const Vec2& b) const;
  bool segmentValid(const Vec2& a, const Vec2& b) const { return validFraction(a, b) >= 1.0; }

  // SegmentCheck, for path shortcutting.
  bool segmentFree(const Vec2& a, const Vec2& b) const override { return segmentValid(a, b); }
  /// Distance queries so far: a machine-independent measure of work, for budgets.
  long work() const override { return queries_; }

  /// The hard model (margin only, no endpoints) as the one free-space query sees it.
  const FreeSpace& hard() const { return hard_; }
  const Box& box() const { return box_; }
  const ObstacleSet& obstacles() const { return hard_.obstacles(); }
  double margin() const { return margin_m_; }
  double minStep() const { return min_step_m_; }

 private:
  FreeSpace hard_;
  Box box_;
  double margin_m_;
  double clearance_m_;
  std::vector<Vec2> endpoints_m_;
  double min_step_m_ = 0.0;
  mutable long queries_ = 0;
};

/// The smallest radius of the discs every inflated obstacle is a union of (a circle its own
/// radius, a box rounded by its corner radius), m; +infinity for an empty set.
double roundingRadius(const ObstacleSet& obstacles);

}  // namespace navbench::planner
