#pragma once
// TBB, TBBES and TBBES-FB: bang-bang trajectories through sampled intermediate states
// (thesis sections 3.3-3.4, ER-Force-style sampling), composed from three parts:
//
//   * BangBangSampler: the motion planner. Builds candidates (direct, last cycle's best,
//     perturbations of it, evasions of the direct trajectory's first collision, pivots
//     from the visibility graph, fresh random pivots), checks each against every obstacle
//     over time, scores it (time + clearance penalty) and keeps last cycle's choice unless
//     a new one is better by the hysteresis.
//   * the state source: the raw vision state (TBB), or the Smith prediction over the
//     commands in flight (TBBES, TBBES-FB; state_predictor.hpp). Plain TBB, which cannot see
//     where its late-braking loop will really stop, plans against static obstacles grown by
//     that excess (withDelayMargin).
//   * the navigator: the planned velocity one cycle ahead (TBB, TBBES), plus a feedback
//     term on the error to the tracked reference (TBBES-FB).
//
// One class, three registered names; each name accepts only its own parameters.

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "navbench/planner/obstacles.hpp"
#include "navbench/planner/strategy.hpp"
#include "navbench/planner/trajectory_path.hpp"

namespace navbench::planner {

enum class TbbVariant {
  kTbb,      ///< plans from the vision state, commands the plan ("tbb")
  kTbbes,    ///< plans from the Smith-predicted state ("tbbes")
  kTbbesFb,  ///< TBBES plus feedback to a tracked reference ("tbbes_fb")
};
const char* tbbVariantName(TbbVariant variant);

struct TbbParams {
  TbbVariant variant = TbbVariant::kTbb;  ///< not a parameter: fixed by the registered name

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
  // Output.
  double sample_dt_s = 0.05;
  double command_lookahead_cycles = 1.0;
  // Delay margin (tbb only): static obstacles grow by the extra stopping distance of the
  // delayed loop at the speed the robot closes on each (see withDelayMargin). Off here, on in
  // the registered tbb's defaults.
  bool delay_margin = false;
  double margin_delay_s = 0.082;
  double margin_brake_fraction = 0.4;
  // Smith predictor (tbbes, tbbes_fb).
  double delay_s = 0.082;
  // Feedback (tbbes_fb).
  double position_gain_per_s = 2.0;
  double velocity_gain = 0.3;
  double resync_position_error_m = 0.15;
  double resync_velocity_error_mps = 0.8;

  template <class F>
  void forEachParam(F&& f) {
    f("random_samples", random_samples, "fresh random pivots per cycle");
    f("perturbations", perturbations, "perturbations of last cycle's best pivot per cycle");
    f("evade_samples", evade_samples,
      "pivots beside the direct trajectory's first collision, per cycle (when it collides)");
    f("graph_pivots", graph_pivots,
      "also try the visibility-graph waypoints as pivots when the direct trajectory collides");
    f("perturb_position_sigma_m", perturb_position_sigma_m, "perturbation of a pivot position, m");
    f("perturb_velocity_sigma_mps", perturb_velocity_sigma_mps,
      "perturbation of a pivot velocity, m/s");
    f("random_lateral_fraction", random_lateral_fraction,
      "fresh pivots lie up to this fraction of the start-goal distance beside the line");
    f("collision_dt_s", collision_dt_s, "spacing of the collision samples, s");
    f("hold_end_s", hold_end_s, "the end state is also checked this long after arrival, s");
    f("clearance_threshold_m", clearance_threshold_m,
      "clearances below this are penalised, m");
    f("clearance_penalty_s", clearance_penalty_s,
      "penalty at zero clearance, falling linearly to 0 at the threshold, s");
    f("inside_penalty", inside_penalty,
      "seconds of score per second spent inside an obstacle while escaping");
    f("hysteresis_s", hysteresis_s, "a new best must beat last cycle's by this much, s");
    f("goal_search_radius_m", goal_search_radius_m,
      "how far from a blocked goal (or start) a free point is searched, m");
    f("sample_dt_s", sample_dt_s, "spacing of the output samples, s");
    f("command_lookahead_cycles", command_lookahead_cycles,
      "the command is the planned velocity this many cycles ahead");
    if (variant == TbbVariant::kTbb) {
      f("delay_margin", delay_margin,
        "grow the static obstacles (defense areas, walls) by the extra stopping distance of "
        "the delayed loop toward each");
      f("margin_delay_s", margin_delay_s,
        "delay margin: vision + actuation delay the robot runs on unseen before its braking "
        "starts, s (thesis: 0.082)");
      f("margin_brake_fraction", margin_brake_fraction,
        "delay margin: the fraction of the braking limit the delayed loop achieves (measured "
        "0.45 with noisy vision, docs/strategies.md)");
      return;
    }
    f("delay_s", delay_s, "Smith predictor window: command-to-vision delay, s (thesis: 0.082)");
    if (variant == TbbVariant::kTbbes) return;
    f("position_gain_per_s", position_gain_per_s,
      "feedback: command per metre of position error to the reference, 1/s");
    f("velocity_gain", velocity_gain, "feedback: command per m/s of velocity error");
    f("resync_position_error_m", resync_position_error_m,
      "beyond this position error the reference is dropped and planning restarts from the "
      "predicted state, m");
    f("resync_velocity_error_mps", resync_velocity_error_mps,
      "likewise for the velocity error, m/s");
  }
  void validate(const std::string& strategy) const;
};

/// How one candidate fared against the obstacles.
struct CandidateScore {
  bool collides = false;
  double first_collision_s = 0.0;  ///< meaningful when collides
  double min_clearance_m = 0.0;    ///< over the samples checked after leaving the start obstacle
  double time_inside_s = 0.0;      ///< time spent inside the obstacle the start is in
  double score_s = 0.0;            ///< duration + penalties (meaningful when !collides)
};

/// Checks `path` at t = 0, dt, ... and duration() + hold_end_s against `obstacles` at the
/// same times (checkTrajectory's sampling). With `start_inside`, samples before the path
/// first reaches free space are not collisions; they count as time_inside_s.
CandidateScore scoreCandidate(const TrajectoryPath& path, const ObstacleSet& obstacles,
                              const TbbParams& params, bool start_inside);

/// The free point (distance >= margin_m at time t_s) nearest to `point` on rings of 1 cm
/// spacing up to max_radius_m; `point` itself when it is free. False when none is found.
bool nearestFreePosition(const ObstacleSet& obstacles, const Vec2& point, double t_s,
                         double max_radius_m, double margin_m, Vec2& free);

/// How much further than its plan a robot closing on an obstacle at closing_mps stops when
/// it starts braking delay_s late and then brakes at brake_fraction of brake_mps2:
/// v * delay + v^2 / 2 * (1 / (fraction * brake) - 1 / brake), m; 0 for v <= 0.
double delayStoppingExcess(double closing_mps, double delay_s, double brake_fraction,
                          double brake_mps2);

/// `obstacles` with every static rectangle grown by delayStoppingExcess at the speed at which
/// `state` closes on it (its velocity toward the rectangle's nearest point; 0 when moving
/// away, or inside). Circles, moving and planned obstacles are unchanged.
ObstacleSet withDelayMargin(const ObstacleSet& obstacles, const State2D& state,
                            const TbbParams& params, const MotionLimits& limits);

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
  BangBangSampler(const TbbParams& params, std::uint64_t seed);
  SamplerResult plan(const State2D& start, const State2D& goal, const ObstacleSet& obstacles,
                     const MotionLimits& limits);
  /// Forgets the last choice and re-seeds, so the next plan equals a fresh sampler's.
  void reset();

 private:
  TbbParams params_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  std::optional<std::vector<State2D>> last_via_;
};

class TbbStrategy final : public NavigationStrategy {
 public:
  TbbStrategy(const TbbParams& params, std::uint64_t seed);
  PlanningOutput plan(const PlanningInput& input) override;
  void reset() override;
  std::string name() const override { return tbbVariantName(params_.variant); }
  const TbbParams& params() const { return params_; }
  /// The sampler's outcome of the last plan() (for tests and telemetry).
  const SamplerResult& lastResult() const { return last_; }

 private:
  TbbParams params_;
  BangBangSampler sampler_;
  SamplerResult last_;
  // TBBES-FB's tracked reference: the last plan and the time its t = 0 was.
  std::optional<TrajectoryPath> reference_path_;
  double reference_t0_s_ = 0.0;
};

/// Registry hooks (strategy_registry.cpp).
std::unique_ptr<NavigationStrategy> makeTbbStrategy(TbbVariant variant, const YAML::Node& params,
                                                    std::uint64_t seed);
std::string tbbDefaultsYaml(TbbVariant variant);

}  // namespace navbench::planner
