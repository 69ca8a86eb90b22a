#pragma once
// Path shortcutting: a polyline made shorter with free straight segments. Deterministic and
// bounded by work (segment queries), not time, so a result never depends on the machine.

#include <vector>

#include "navbench/common/types.hpp"

namespace navbench::planner {

/// What shortcutting asks of free space.
class SegmentCheck {
 public:
  virtual ~SegmentCheck() = default;
  /// Whether the straight segment a -> b is free.
  virtual bool segmentFree(const Vec2& a, const Vec2& b) const = 0;
  /// Work done so far (e.g. distance queries), for budgets.
  virtual long work() const = 0;
};

/// Drops the points the path can skip with a free straight segment. From each kept point it
/// jumps to the last point if it is visible, otherwise bisects for a visible one as far as
/// possible: visibility along a path is nearly monotonic, and where it is not this only keeps
/// a few more corners, while a full scan costs O(n^2) segment checks. Consecutive points are
/// taken as connected (the path itself).
std::vector<Vec2> pullString(const std::vector<Vec2>& points, const SegmentCheck& free);

/// Extra points every `spacing_m` (at most) along the polyline, so that pulling the string
/// can cut from the middle of one leg to the middle of another.
std::vector<Vec2> densify(const std::vector<Vec2>& points, double spacing_m);

struct CornerTightening {
  int sweeps = 3;           ///< passes over the corners, each followed by pullString
  int bisections = 8;       ///< per corner: it moves to within 2^-8 of the free limit
  long work_budget = 4000;  ///< stops once this much SegmentCheck::work() is spent
};

/// Slides each corner toward the chord of its neighbours as far as both legs stay free
/// (bisection), a few sweeps, pulling the string after each. A random shortcutter ends its
/// shortcuts at random points of the old path; this pulls the corners onto the obstacles.
std::vector<Vec2> tightenCorners(std::vector<Vec2> points, const SegmentCheck& free,
                                 const CornerTightening& tightening = {});

struct PathShortcut {
  double densify_m = 0.1;  ///< spacing of the points the string is pulled through, m
  CornerTightening tightening;
};

/// densify, pullString, then tightenCorners: the finish after OMPL's simplifier.
std::vector<Vec2> shortcutPath(const std::vector<Vec2>& points, const SegmentCheck& free,
                               const PathShortcut& shortcut = {});

}  // namespace navbench::planner
