#pragma once
// The candidates BangBangSampler checks each cycle, one generator per kind. A candidate is a
// list of pivot states (position and velocity); its trajectory is
// TrajectoryPath::through(start, pivots, goal). The generators that draw random numbers take
// the sampler's RNG, and the sampler calls them in a fixed order, so a seed fixes the plan.

#include <random>
#include <vector>

#include "navbench/planner/obstacles.hpp"
#include "navbench/planner/strategies/tbb_sampler.hpp"

namespace navbench::planner {

using Pivots = std::vector<State2D>;

/// The start-goal line every generator works along.
struct CandidateFrame {
  State2D start;
  State2D goal;
  Vec2 to_goal = Vec2::Zero();  ///< goal - start position, m
  double distance_m = 0.0;
  Vec2 dir = Vec2::UnitX();     ///< unit vector along to_goal (+x when start = goal)
  Vec2 normal = Vec2::UnitY();  ///< dir turned by +90 degrees
  double vmax_mps = 0.0;

  CandidateFrame(const State2D& start, const State2D& goal, double vmax_mps);
};

/// `v` as a unit vector, or `fallback` when it is (nearly) zero.
Vec2 unitOr(const Vec2& v, const Vec2& fallback);

/// A start inside an obstacle: its nearest free point (kept kFreeMargin_m clear, searched up
/// to search_radius_m) as a pivot, at rest and moving toward the goal at half the speed limit.
/// Empty when no free point is found.
std::vector<Pivots> escapePivots(const CandidateFrame& frame, const ObstacleSet& obstacles,
                                 double search_radius_m);

/// Last cycle's pivots without those the robot at `start_m` has passed: within 5 cm, or
/// behind it along a pivot velocity above 0.1 m/s.
Pivots remainingPivots(Pivots via, const Vec2& start_m);

/// `via` itself, the same without its first pivot (when it has more), and `perturbations`
/// Gaussian perturbations of its first pivot (velocity capped at vmax_mps).
std::vector<Pivots> previousVariants(const Pivots& via, const TbbSamplerParams& params,
                                     double vmax_mps, std::mt19937_64& rng);

/// `count` pivots beside `hit` (the direct trajectory's first collision), alternately left and
/// right, 0.25 m further out every pair, moving along the line at 0.3-1 of the speed limit.
std::vector<Pivots> evasionPivots(const Vec2& hit_m, const CandidateFrame& frame, int count,
                                  std::mt19937_64& rng);

/// The corners of the visibility-graph path around the obstacles as they are now: all of them
/// at rest, all moving along their tangents (0.3 and 0.6 of vmax), and the first alone at 0.3,
/// 0.6 and 1 of vmax. Empty when the graph finds no path with a corner.
std::vector<Pivots> graphPivots(const CandidateFrame& frame, const ObstacleSet& obstacles);

/// `random_samples` single pivots in a band around the start-goal line (0.1-0.9 along it, up
/// to random_lateral_fraction of the distance beside it, at least 0.3 m), heading toward the
/// goal within +-0.6 rad at a random fraction of vmax.
std::vector<Pivots> randomPivots(const CandidateFrame& frame, const TbbSamplerParams& params,
                                 std::mt19937_64& rng);

}  // namespace navbench::planner
