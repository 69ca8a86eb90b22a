#pragma once
// The TBB family's motion planner (thesis sections 3.3-3.4, ER-Force-style sampling): bang-bang
// trajectories through sampled pivot states. Each cycle it builds candidates
// (tbb_candidates.hpp), checks each against every obstacle over time, scores it (time +
// clearance penalty) and keeps last cycle's choice unless a new one is better by the
// hysteresis.

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "navbench/common/params.hpp"
#include "navbench/planner/obstacles.hpp"
#include "navbench/planner/trajectory_path.hpp"

namespace navbench::planner {

struct TbbSamplerParams {
  // Sampling (reference.md "Sampling (ER-Force)").
  int random_samples = 30;
  int perturbations = 20;
  int evade_samples = 8;
  bool graph_pivots = true;
  double perturb_position_sigma_m = 0.15;
  double perturb_velocity_sigma_mps = 0.4;
  double random_lateral_fraction = 0.6;
  // Checking and scoring.
  double collision_dt_s = 0.025;
  double hold_end_s = 0.5;
  double clearance_threshold_m = 0.1;
  double clearance_penalty_s = 0.3;
  double inside_penalty = 2.0;
  double hysteresis_s = 0.05;
  double goal_search_radius_m = 3.0;

  template <class V>
  void declare(V& v) {
    using params::above;
    using params::atLeast;
    v.integer("random_samples", random_samples, "", atLeast(0), "fresh random pivots per cycle");
    v.integer("perturbations", perturbations, "", atLeast(0),
              "perturbations of last cycle's best pivot per cycle");
    v.integer("evade_samples", evade_samples, "", atLeast(0),
              "pivots beside the direct trajectory's first collision, per cycle (when it "
              "collides)");
    v.flag("graph_pivots", graph_pivots,
           "also try the visibility-graph waypoints as pivots when the direct trajectory collides");
    v.number("perturb_position_sigma_m", perturb_position_sigma_m, "m", atLeast(0.0),
             "perturbation of a pivot position");
    v.number("perturb_velocity_sigma_mps", perturb_velocity_sigma_mps, "m/s", atLeast(0.0),
             "perturbation of a pivot velocity");
    v.number("random_lateral_fraction", random_lateral_fraction, "", atLeast(0.0),
             "fresh pivots lie up to this fraction of the start-goal distance beside the line");
    v.number("collision_dt_s", collision_dt_s, "s", above(0.0), "spacing of the collision samples");
    v.number("hold_end_s", hold_end_s, "s", atLeast(0.0),
             "the end state is also checked this long after arrival");
    v.number("clearance_threshold_m", clearance_threshold_m, "m", above(0.0),
             "clearances below this are penalised");
    v.number("clearance_penalty_s", clearance_penalty_s, "s", atLeast(0.0),
             "penalty at zero clearance, falling linearly to 0 at the threshold");
    v.number("inside_penalty", inside_penalty, "s/s", atLeast(0.0),
             "seconds of score per second spent inside an obstacle while escaping");
    v.number("hysteresis_s", hysteresis_s, "s", atLeast(0.0),
             "a new best must beat last cycle's by this much");
    v.number("goal_search_radius_m", goal_search_radius_m, "m", above(0.0),
             "how far from a blocked goal (or start) a free point is searched");
  }
};

/// How one candidate fared against the obstacles.
struct CandidateScore {
  bool collides = false;
  double first_collision_s = 0.0;  ///< meaningful when collides
  double min_clearance_m = 0.0;    ///< over the samples checked after leaving the start obstacle
  double time_inside_s = 0.0;      ///< time spent inside the obstacle the start is in
  double score_s = 0.0;            ///< duration + penalties (meaningful when !collides)
};

/// Where the robot's centre can be: inside the field's boundary walls by its radius, m.
/// Pivots are kept in it, so no candidate is drawn through a wall toward a point off the
/// field, and a remembered pivot cannot drift out of the field cycle after cycle.
struct DrivableBox {
  Vec2 min_m = Vec2::Zero();
  Vec2 max_m = Vec2::Zero();
};

/// Checks `path` at t = 0, dt, ... and duration() + hold_end_s against `obstacles` at the
/// same times (checkTrajectory's sampling). With `start_inside`, samples before the path
/// first reaches free space are not collisions; they count as time_inside_s.
/// A sample outside `drivable` (when given) is a collision, escaping or not: an escape
/// from an obstacle at the field's edge (a defense area reaches the boundary wall behind
/// the goal line) must not count the wall as the same obstacle and come out beyond it.
CandidateScore scoreCandidate(const TrajectoryPath& path, const ObstacleSet& obstacles,
                              const TbbSamplerParams& params, bool start_inside,
                              const DrivableBox* drivable = nullptr);

struct SamplerResult {
  TrajectoryPath path{State2D{}};
  std::vector<State2D> via;  ///< the chosen pivots
  State2D goal;              ///< the goal planned to (moved when the requested one is blocked)
  bool valid = false;        ///< false: every candidate collides; path is the latest-colliding
  double score_s = 0.0;
  CandidateScore check;
  bool start_escaped = false;
  bool goal_moved = false;
  bool kept_previous = false;  ///< hysteresis kept last cycle's choice
  int candidates = 0;          ///< built this cycle
  int checked = 0;             ///< collision-checked this cycle (the rest were bounded out)
};

/// The sampling motion planner; keeps its last choice and its RNG between cycles.
class BangBangSampler {
 public:
  BangBangSampler(const TbbSamplerParams& params, std::uint64_t seed);
  SamplerResult plan(const State2D& start, const State2D& goal, const ObstacleSet& obstacles,
                     const MotionLimits& limits,
                     const std::optional<DrivableBox>& drivable = std::nullopt);
  /// Forgets the last choice and re-seeds, so the next plan equals a fresh sampler's.
  void reset();
  const TbbSamplerParams& params() const { return params_; }

 private:
  struct Pool;  // this cycle's candidates, their trajectories and (lazy) scores

  State2D freeGoal(const State2D& goal, const ObstacleSet& obstacles, SamplerResult& result) const;
  std::optional<std::size_t> addPrevious(const State2D& start, double vmax, Pool& pool);
  std::size_t choose(Pool& pool, const std::optional<std::size_t>& previous,
                     SamplerResult& result) const;

  TbbSamplerParams params_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  std::optional<std::vector<State2D>> last_via_;
};

}  // namespace navbench::planner
