#pragma once
// A trajectory made of BangBang2D segments chained through intermediate states.

#include <vector>

#include "navbench/planner/bang_bang_2d.hpp"

namespace navbench::planner {

/// Segments played one after another. Each segment starts from the state its predecessor
/// has when it is left, which is either the predecessor's end (a pivot state, ER-Force style)
/// or an earlier instant (cut, TIGERs style: head for a sub-destination, switch to the goal
/// after a while). Time t is seconds since the path start; after the end the last segment
/// continues at its target velocity.
class TrajectoryPath {
 public:
  struct Segment {
    BangBang2D trajectory;
    double t_begin_s = 0.0;  ///< path time at which this segment starts
    double length_s = 0.0;   ///< how long it is played (<= trajectory.duration())
  };

  /// An empty path stays at `start`.
  explicit TrajectoryPath(const State2D& start = {}) : start_(start) {}

  /// Start -> each via state -> goal, every leg time-optimal.
  static TrajectoryPath through(const State2D& start, const std::vector<State2D>& via,
                                const State2D& goal, const MotionLimits& limits);

  /// Appends a segment from the current end state to `target`.
  void appendTo(const State2D& target, const MotionLimits& limits);
  /// Shortens the last segment to its first `local_t_s` seconds (no-op if longer than it), so
  /// that the next appendTo starts from the state at that instant.
  void cutLastAt(double local_t_s);

  double duration() const;
  TrajectoryPoint at(double t_s) const;
  Vec2 position(double t_s) const { return at(t_s).position_m; }
  Vec2 velocity(double t_s) const { return at(t_s).velocity_mps; }
  /// The state at which the next appended segment would start.
  State2D endState() const;
  const std::vector<Segment>& segments() const { return segments_; }
  bool empty() const { return segments_.empty(); }

 private:
  State2D start_;
  std::vector<Segment> segments_;
};

}  // namespace navbench::planner
