#include "navbench/planner/strategies/tbb_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "navbench/planner/free_space.hpp"
#include "navbench/planner/strategies/tbb_candidates.hpp"

namespace navbench::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Where a blocked goal is judged: late enough that every moving obstacle sits at the end of
// its prediction, which is where it stays for the rest of any plan, s.
constexpr double kFarFuture_s = 1e3;
// A moved goal keeps this much clearance, so that it is free by a margin the sampled check
// cannot miss, m.
constexpr double kGoalMargin_m = 0.02;

double clearancePenalty(double min_clearance_m, const TbbSamplerParams& p) {
  if (!(min_clearance_m < p.clearance_threshold_m)) return 0.0;
  const double shortfall = p.clearance_threshold_m - std::max(min_clearance_m, 0.0);
  return p.clearance_penalty_s * shortfall / p.clearance_threshold_m;
}

bool inside(const DrivableBox& box, const Vec2& p) {
  return p.x() >= box.min_m.x() && p.x() <= box.max_m.x() && p.y() >= box.min_m.y() &&
         p.y() <= box.max_m.y();
}

// `pivot` moved into `box`; a pivot moved onto a face keeps no speed out through it.
State2D keepInside(State2D pivot, const DrivableBox& box) {
  for (int axis = 0; axis < 2; ++axis) {
    double& p = pivot.position_m[axis];
    double& v = pivot.velocity_mps[axis];
    if (p <= box.min_m[axis]) {
      p = box.min_m[axis];
      v = std::max(v, 0.0);
    } else if (p >= box.max_m[axis]) {
      p = box.max_m[axis];
      v = std::min(v, 0.0);
    }
  }
  return pivot;
}

}  // namespace

CandidateScore scoreCandidate(const TrajectoryPath& path, const ObstacleSet& obstacles,
                              const TbbSamplerParams& params, bool start_inside,
                              const DrivableBox* drivable) {
  CandidateScore score;
  score.min_clearance_m = kInf;
  const double t_end_s = path.duration() + params.hold_end_s;
  const auto steps = static_cast<long>(std::ceil(t_end_s / params.collision_dt_s));
  bool escaping = start_inside;
  for (long i = 0; i <= steps; ++i) {
    const double t_s = std::min(static_cast<double>(i) * params.collision_dt_s, t_end_s);
    const Vec2 p = path.position(t_s);
    if (drivable && !inside(*drivable, p)) {
      score.collides = true;
      score.first_collision_s = t_s;
      return score;
    }
    const double d = obstacles.distance(p, t_s);
    if (escaping) {
      if (d < 0.0) {
        score.time_inside_s = t_s;
        continue;
      }
      escaping = false;
    }
    score.min_clearance_m = std::min(score.min_clearance_m, d);
    if (d < 0.0) {
      score.collides = true;
      score.first_collision_s = t_s;
      return score;
    }
  }
  if (escaping) {
    // Never got out: as bad as colliding, but as late as possible.
    score.collides = true;
    score.first_collision_s = t_end_s;
    return score;
  }
  score.score_s = path.duration() + params.inside_penalty * score.time_inside_s +
                  clearancePenalty(score.min_clearance_m, params);
  return score;
}

// This cycle's candidates; index 0 is the direct trajectory. Scores are computed on demand.
struct BangBangSampler::Pool {
  Pool(const ObstacleSet& obstacles_in, const TbbSamplerParams& params_in, bool inside)
      : obstacles(obstacles_in), params(params_in), start_inside(inside) {}

  const ObstacleSet& obstacles;
  const TbbSamplerParams& params;
  bool start_inside = false;
  // Where samples may go: the drivable box, grown to hold the start and the goal (a robot
  // that vision shows a little outside it is not stuck; nor is a goal given there).
  std::optional<DrivableBox> bounds;
  std::vector<Pivots> pivots;
  std::vector<TrajectoryPath> paths;
  std::vector<std::optional<CandidateScore>> scores;
  int checked = 0;

  const DrivableBox* boundsOrNull() const { return bounds ? &*bounds : nullptr; }
  void add(std::vector<Pivots> more) {
    for (Pivots& p : more) pivots.push_back(std::move(p));
  }
  const CandidateScore& check(std::size_t i) {
    if (!scores[i]) {
      scores[i] = scoreCandidate(paths[i], obstacles, params, start_inside, boundsOrNull());
      ++checked;
    }
    return *scores[i];
  }
};

BangBangSampler::BangBangSampler(const TbbSamplerParams& params, std::uint64_t seed)
    : params_(params), seed_(seed), rng_(seed) {}

void BangBangSampler::reset() {
  rng_.seed(seed_);
  last_via_.reset();
}

State2D BangBangSampler::freeGoal(const State2D& goal, const ObstacleSet& obstacles,
                                  SamplerResult& result) const {
  if (!(obstacles.distance(goal.position_m, kFarFuture_s) < 0.0)) return goal;
  NearestFreeSearch search;
  search.rings.max_radius_m = params_.goal_search_radius_m;
  const auto free =
      nearestFree(FreeSpace(obstacles, kFarFuture_s, kGoalMargin_m), goal.position_m, search);
  if (!free) return goal;
  result.goal_moved = true;
  return {*free, Vec2::Zero()};
}

// Last cycle's choice, followed by its variants; returns its index (0: the direct trajectory,
// when every remembered pivot is passed), or nothing without a last choice.
std::optional<std::size_t> BangBangSampler::addPrevious(const State2D& start, double vmax,
                                                        Pool& pool) {
  if (!last_via_) return std::nullopt;
  const Pivots via = remainingPivots(*last_via_, start.position_m);
  if (via.empty()) return 0;
  const std::size_t index = pool.pivots.size();
  pool.add(previousVariants(via, params_, vmax, rng_));
  return index;
}

// The candidate to drive: the best that beats the hysteresis bound, else last cycle's if it is
// still free, else (nothing free) the one that collides latest.
std::size_t BangBangSampler::choose(Pool& pool, const std::optional<std::size_t>& previous,
                                    SamplerResult& result) const {
  double bound_s = kInf;
  if (previous) {
    const CandidateScore& s = pool.check(*previous);
    if (!s.collides) bound_s = s.score_s - params_.hysteresis_s;
  }
  std::vector<std::size_t> order(pool.pivots.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return pool.paths[a].duration() < pool.paths[b].duration();
  });
  std::optional<std::size_t> best;
  double best_s = kInf;
  for (const std::size_t i : order) {
    if (previous && i == *previous) continue;
    // Every penalty is >= 0, so a duration at or above the bound cannot win; nor can any
    // later (longer) candidate.
    if (pool.paths[i].duration() >= std::min(bound_s, best_s)) break;
    const CandidateScore& s = pool.check(i);
    if (!s.collides && s.score_s < std::min(bound_s, best_s)) {
      best = i;
      best_s = s.score_s;
    }
  }
  result.valid = true;
  if (best) return *best;
  if (previous && !pool.scores[*previous]->collides) {
    result.kept_previous = true;
    return *previous;
  }
  // Nothing is free: every candidate was checked (no bound applied). Take the one that
  // collides latest, which leaves the most time for the next cycles to find a way.
  result.valid = false;
  std::size_t chosen = 0;
  double latest_s = -kInf;
  for (std::size_t i = 0; i < pool.pivots.size(); ++i) {
    const CandidateScore& s = pool.check(i);
    if (s.first_collision_s > latest_s + 1e-9) {
      latest_s = s.first_collision_s;
      chosen = i;
    }
  }
  return chosen;
}

SamplerResult BangBangSampler::plan(const State2D& start, const State2D& goal_in,
                                    const ObstacleSet& obstacles, const MotionLimits& limits,
                                    const std::optional<DrivableBox>& drivable) {
  validate(limits);
  SamplerResult result;
  Pool pool(obstacles, params_, obstacles.distance(start.position_m, 0.0) < 0.0);
  result.start_escaped = pool.start_inside;
  result.goal = freeGoal(goal_in, obstacles, result);
  const CandidateFrame frame(start, result.goal, limits.vmax_mps);

  // The direct trajectory first: whether it collides decides which candidates follow.
  pool.pivots.reserve(16 + static_cast<std::size_t>(params_.perturbations + params_.evade_samples +
                                                    params_.random_samples));
  pool.pivots.emplace_back();
  pool.paths.push_back(TrajectoryPath::through(start, {}, result.goal, limits));
  if (drivable) {
    DrivableBox bounds = *drivable;
    for (const Vec2& p : {start.position_m, result.goal.position_m}) {
      bounds.min_m = bounds.min_m.cwiseMin(p);
      bounds.max_m = bounds.max_m.cwiseMax(p);
    }
    pool.bounds = bounds;
  }
  pool.scores.push_back(
      scoreCandidate(pool.paths[0], obstacles, params_, pool.start_inside, pool.boundsOrNull()));
  pool.checked = 1;
  if (pool.start_inside) {
    pool.add(escapePivots(frame, obstacles, params_.goal_search_radius_m));
  }
  const std::optional<std::size_t> previous = addPrevious(start, limits.vmax_mps, pool);
  if (pool.scores[0]->collides) {
    const Vec2 hit = pool.paths[0].position(pool.scores[0]->first_collision_s);
    pool.add(evasionPivots(hit, frame, params_.evade_samples, rng_));
    if (params_.graph_pivots) pool.add(graphPivots(frame, obstacles));
  }
  pool.add(randomPivots(frame, params_, rng_));

  if (drivable) {
    for (Pivots& via : pool.pivots) {
      for (State2D& pivot : via) pivot = keepInside(pivot, *drivable);
    }
  }
  // Time-optimal durations, then collision checks in order of duration.
  for (std::size_t i = 1; i < pool.pivots.size(); ++i) {
    pool.paths.push_back(TrajectoryPath::through(start, pool.pivots[i], result.goal, limits));
  }
  pool.scores.resize(pool.pivots.size());
  const std::size_t chosen = choose(pool, previous, result);
  result.candidates = static_cast<int>(pool.pivots.size());
  result.checked = pool.checked;
  result.path = pool.paths[chosen];
  result.via = pool.pivots[chosen];
  result.check = *pool.scores[chosen];
  result.score_s = result.valid ? pool.scores[chosen]->score_s : kInf;
  last_via_ = pool.pivots[chosen];
  return result;
}

}  // namespace navbench::planner
