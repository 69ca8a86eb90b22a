#include "navbench/planner/trajectory_path.hpp"

#include <algorithm>

namespace navbench::planner {

TrajectoryPath TrajectoryPath::through(const State2D& start, const std::vector<State2D>& via,
                                       const State2D& goal, const MotionLimits& limits) {
  TrajectoryPath path(start);
  for (const State2D& pivot : via) path.appendTo(pivot, limits);
  path.appendTo(goal, limits);
  return path;
}

void TrajectoryPath::appendTo(const State2D& target, const MotionLimits& limits) {
  const State2D from = endState();
  Segment segment{BangBang2D(from, target, limits), duration(), 0.0};
  segment.length_s = segment.trajectory.duration();
  segments_.push_back(segment);
}

void TrajectoryPath::cutLastAt(double local_t_s) {
  if (segments_.empty()) return;
  Segment& last = segments_.back();
  last.length_s = std::clamp(local_t_s, 0.0, last.length_s);
}

double TrajectoryPath::duration() const {
  return segments_.empty() ? 0.0 : segments_.back().t_begin_s + segments_.back().length_s;
}

State2D TrajectoryPath::endState() const {
  if (segments_.empty()) return start_;
  const Segment& last = segments_.back();
  const TrajectoryPoint p = last.trajectory.at(last.length_s);
  return {p.position_m, p.velocity_mps};
}

TrajectoryPoint TrajectoryPath::at(double t_s) const {
  if (segments_.empty()) {
    // Constant velocity from the start state, like every trajectory after its end.
    const double t = std::max(t_s, 0.0);
    return {t_s, start_.position_m + start_.velocity_mps * t, start_.velocity_mps, Vec2::Zero()};
  }
  // Few segments (a start, a pivot or two, a goal): a linear scan beats a binary search.
  std::size_t i = 0;
  while (i + 1 < segments_.size() && t_s >= segments_[i + 1].t_begin_s) ++i;
  const Segment& seg = segments_[i];
  TrajectoryPoint p = seg.trajectory.at(t_s - seg.t_begin_s);
  // A cut last segment is followed by nothing; continue at the velocity it was cut with.
  if (i + 1 == segments_.size() && seg.length_s < seg.trajectory.duration() &&
      t_s > seg.t_begin_s + seg.length_s) {
    const TrajectoryPoint cut = seg.trajectory.at(seg.length_s);
    p.position_m = cut.position_m + cut.velocity_mps * (t_s - seg.t_begin_s - seg.length_s);
    p.velocity_mps = cut.velocity_mps;
    p.acceleration_mps2 = Vec2::Zero();
  }
  p.t_s = t_s;
  return p;
}

}  // namespace navbench::planner
