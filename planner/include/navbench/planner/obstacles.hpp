#pragma once
// Obstacles with a time-aware signed distance query.
//
// Where inflation happens: ObstacleSet::add takes an obstacle's physical geometry and stores
// it grown by the planning robot's radius, once. Everything downstream (collision checker,
// visibility-graph polygons, samplers) treats the robot as a point against the stored,
// inflated obstacles. The obstacle types themselves never inflate on their own.

#include <limits>
#include <vector>

#include "navbench/common/types.hpp"
#include "navbench/planner/bang_bang_2d.hpp"

namespace navbench::planner {

/// A disc that does not move, e.g. a robot treated as static.
struct StaticCircle {
  Vec2 center_m = Vec2::Zero();
  double radius_m = 0.0;

  /// Signed distance from `point` to the boundary, negative inside; m. Time is ignored.
  double distance(const Vec2& point, double t_s = 0.0) const;
  StaticCircle inflated(double margin_m) const { return {center_m, radius_m + margin_m}; }
};

/// An axis-aligned rectangle, optionally with rounded corners: the set of points within
/// `corner_radius_m` of the box [min_m, max_m]. Defense areas are boxes with radius 0; an
/// inflated box is exactly a rounded one.
struct StaticRectangle {
  Vec2 min_m = Vec2::Zero();
  Vec2 max_m = Vec2::Zero();
  double corner_radius_m = 0.0;

  double distance(const Vec2& point, double t_s = 0.0) const;
  StaticRectangle inflated(double margin_m) const {
    return {min_m, max_m, corner_radius_m + margin_m};
  }
};

/// A disc moving at constant velocity from its position at t = 0. It is predicted up to
/// `horizon_s` and then stays where the prediction ends, so an obstacle never disappears
/// from a long trajectory's future.
struct MovingCircle {
  Vec2 center_m = Vec2::Zero();  ///< at t = 0
  Vec2 velocity_mps = Vec2::Zero();
  double radius_m = 0.0;
  double horizon_s = 0.8;  ///< ER-Force's opponent prediction horizon (reference.md)

  Vec2 centerAt(double t_s) const;
  double distance(const Vec2& point, double t_s) const;
  MovingCircle inflated(double margin_m) const {
    return {center_m, velocity_mps, radius_m + margin_m, horizon_s};
  }
};

/// A disc following a planned trajectory, e.g. a teammate whose plan of this cycle is known.
/// Between samples the centre moves linearly; before the first sample it is at the first,
/// after the last it stays at the last (the teammate has arrived, or its plan ends there).
/// Sample times are seconds since planning started (t = 0 is now), non-decreasing.
struct PlannedCircle {
  std::vector<TrajectoryPoint> samples;
  double radius_m = 0.0;

  Vec2 centerAt(double t_s) const;
  double distance(const Vec2& point, double t_s) const;
  PlannedCircle inflated(double margin_m) const { return {samples, radius_m + margin_m}; }
};

/// Every obstacle one robot plans against, in configuration space (inflated by its radius).
class ObstacleSet {
 public:
  /// Throws std::invalid_argument if robot_radius_m is negative or not finite.
  explicit ObstacleSet(double robot_radius_m = 0.0);

  // Each takes physical geometry and stores it inflated by robotRadius().
  void add(const StaticCircle& physical);
  void add(const StaticRectangle& physical);
  void add(const MovingCircle& physical);
  /// Throws std::invalid_argument when the samples are empty, not finite, or go back in time.
  void add(const PlannedCircle& physical);

  /// Smallest signed distance from a point robot at `point` to any inflated obstacle at time
  /// t_s (seconds since planning started); +infinity when the set is empty.
  double distance(const Vec2& point, double t_s) const;
  bool collides(const Vec2& point, double t_s) const { return distance(point, t_s) < 0.0; }

  double robotRadius() const { return robot_radius_m_; }
  const std::vector<StaticCircle>& circles() const { return circles_; }
  const std::vector<StaticRectangle>& rectangles() const { return rectangles_; }
  const std::vector<MovingCircle>& movingCircles() const { return moving_; }
  const std::vector<PlannedCircle>& plannedCircles() const { return planned_; }
  std::size_t size() const {
    return circles_.size() + rectangles_.size() + moving_.size() + planned_.size();
  }
  bool empty() const { return size() == 0; }

 private:
  double robot_radius_m_;
  std::vector<StaticCircle> circles_;
  std::vector<StaticRectangle> rectangles_;
  std::vector<MovingCircle> moving_;
  std::vector<PlannedCircle> planned_;
};

}  // namespace navbench::planner
