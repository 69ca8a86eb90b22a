#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "navbench/planner/heading.hpp"
#include "navbench/planner/state_predictor.hpp"
#include "navbench/planner/strategies/tbb.hpp"
#include "navbench/planner/strategy_registry.hpp"
#include "navbench/planner/visibility_graph.hpp"

namespace navbench::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Where a blocked goal is judged: late enough that every moving obstacle sits at the end of
// its prediction, which is where it stays for the rest of any plan.
constexpr double kFarFuture_s = 1e3;
// A moved goal or escape point keeps this much clearance, so that it is free by a margin the
// sampled check cannot miss.
constexpr double kFreeMargin_m = 0.02;
// A remembered pivot this close is reached and dropped, m.
constexpr double kPivotReached_m = 0.05;

Vec2 unitOr(const Vec2& v, const Vec2& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Vec2(v / n) : fallback;
}

Vec2 capSpeed(const Vec2& v, double vmax) {
  const double n = v.norm();
  return n > vmax ? Vec2(v * (vmax / n)) : v;
}

double clearancePenalty(double min_clearance_m, const TbbParams& p) {
  if (!(min_clearance_m < p.clearance_threshold_m)) return 0.0;
  const double shortfall = p.clearance_threshold_m - std::max(min_clearance_m, 0.0);
  return p.clearance_penalty_s * shortfall / p.clearance_threshold_m;
}

}  // namespace

double delayStoppingExcess(double closing_mps, double delay_s, double brake_fraction,
                          double brake_mps2) {
  if (!(closing_mps > 0.0)) return 0.0;
  return closing_mps * delay_s +
         0.5 * closing_mps * closing_mps * (1.0 / brake_fraction - 1.0) / brake_mps2;
}

ObstacleSet withDelayMargin(const ObstacleSet& obstacles, const State2D& state,
                            const TbbParams& params, const MotionLimits& limits) {
  const double radius_m = obstacles.robotRadius();
  ObstacleSet out(radius_m);
  // ObstacleSet::add inflates by the robot radius, so each stored (inflated) obstacle is
  // handed back with that radius taken off again.
  for (const StaticCircle& c : obstacles.circles()) {
    out.add(StaticCircle{c.center_m, c.radius_m - radius_m});
  }
  for (const StaticRectangle& r : obstacles.rectangles()) {
    const Vec2 nearest = state.position_m.cwiseMax(r.min_m).cwiseMin(r.max_m);
    const Vec2 toward = nearest - state.position_m;
    const double gap_m = toward.norm();
    // Inside the box (or on it) there is nothing left to close; the start escapes anyway.
    const double closing_mps =
        gap_m > 1e-9 ? std::max(0.0, state.velocity_mps.dot(toward) / gap_m) : 0.0;
    const double margin_m = delayStoppingExcess(closing_mps, params.margin_delay_s,
                                                params.margin_brake_fraction, limits.brake_mps2);
    out.add(StaticRectangle{r.min_m, r.max_m, r.corner_radius_m - radius_m + margin_m});
  }
  for (const MovingCircle& c : obstacles.movingCircles()) {
    out.add(MovingCircle{c.center_m, c.velocity_mps, c.radius_m - radius_m, c.horizon_s});
  }
  for (const PlannedCircle& c : obstacles.plannedCircles()) {
    out.add(PlannedCircle{c.samples, c.radius_m - radius_m});
  }
  return out;
}

const char* tbbVariantName(TbbVariant variant) {
  switch (variant) {
    case TbbVariant::kTbb:
      return "tbb";
    case TbbVariant::kTbbes:
      return "tbbes";
    case TbbVariant::kTbbesFb:
      return "tbbes_fb";
  }
  return "tbb";
}

void TbbParams::validate(const std::string& s) const {
  requireParam(random_samples >= 0, s, "random_samples", ">= 0", random_samples);
  requireParam(perturbations >= 0, s, "perturbations", ">= 0", perturbations);
  requireParam(evade_samples >= 0, s, "evade_samples", ">= 0", evade_samples);
  requireParam(perturb_position_sigma_m >= 0.0, s, "perturb_position_sigma_m", ">= 0",
               perturb_position_sigma_m);
  requireParam(perturb_velocity_sigma_mps >= 0.0, s, "perturb_velocity_sigma_mps", ">= 0",
               perturb_velocity_sigma_mps);
  requireParam(random_lateral_fraction >= 0.0, s, "random_lateral_fraction", ">= 0",
               random_lateral_fraction);
  requireParam(collision_dt_s > 0.0, s, "collision_dt_s", "> 0", collision_dt_s);
  requireParam(hold_end_s >= 0.0, s, "hold_end_s", ">= 0", hold_end_s);
  requireParam(clearance_threshold_m > 0.0, s, "clearance_threshold_m", "> 0",
               clearance_threshold_m);
  requireParam(clearance_penalty_s >= 0.0, s, "clearance_penalty_s", ">= 0",
               clearance_penalty_s);
  requireParam(inside_penalty >= 0.0, s, "inside_penalty", ">= 0", inside_penalty);
  requireParam(hysteresis_s >= 0.0, s, "hysteresis_s", ">= 0", hysteresis_s);
  requireParam(goal_search_radius_m > 0.0, s, "goal_search_radius_m", "> 0",
               goal_search_radius_m);
  requireParam(sample_dt_s > 0.0, s, "sample_dt_s", "> 0", sample_dt_s);
  requireParam(command_lookahead_cycles >= 0.0, s, "command_lookahead_cycles", ">= 0",
               command_lookahead_cycles);
  requireParam(margin_delay_s >= 0.0 && margin_delay_s <= 1.0, s, "margin_delay_s", "in [0, 1]",
               margin_delay_s);
  requireParam(margin_brake_fraction > 0.0 && margin_brake_fraction <= 1.0, s,
               "margin_brake_fraction", "in (0, 1]", margin_brake_fraction);
  requireParam(delay_s >= 0.0 && delay_s <= 1.0, s, "delay_s", "in [0, 1]", delay_s);
  requireParam(position_gain_per_s >= 0.0, s, "position_gain_per_s", ">= 0",
               position_gain_per_s);
  requireParam(velocity_gain >= 0.0, s, "velocity_gain", ">= 0", velocity_gain);
  requireParam(resync_position_error_m >= 0.0, s, "resync_position_error_m", ">= 0",
               resync_position_error_m);
  requireParam(resync_velocity_error_mps >= 0.0, s, "resync_velocity_error_mps", ">= 0",
               resync_velocity_error_mps);
}

CandidateScore scoreCandidate(const TrajectoryPath& path, const ObstacleSet& obstacles,
                              const TbbParams& params, bool start_inside) {
  CandidateScore score;
  score.min_clearance_m = kInf;
  const double t_end_s = path.duration() + params.hold_end_s;
  const auto steps = static_cast<long>(std::ceil(t_end_s / params.collision_dt_s));
  bool escaping = start_inside;
  for (long i = 0; i <= steps; ++i) {
    const double t_s = std::min(static_cast<double>(i) * params.collision_dt_s, t_end_s);
    const double d = obstacles.distance(path.position(t_s), t_s);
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

bool nearestFreePosition(const ObstacleSet& obstacles, const Vec2& point, double t_s,
                         double max_radius_m, double margin_m, Vec2& free) {
  if (obstacles.distance(point, t_s) >= margin_m) {
    free = point;
    return true;
  }
  // Rings 1 cm apart near the point (where blocked goals usually are: just inside a robot),
  // 5 cm apart beyond half a metre; about 2 cm between the points of a ring.
  double r = 0.0;
  while (r < max_radius_m) {
    r = std::min(max_radius_m, r + (r < 0.5 ? 0.01 : 0.05));
    const int n = std::clamp(static_cast<int>(std::ceil(2.0 * M_PI * r / 0.02)), 8, 128);
    double best_d = -kInf;
    Vec2 best = point;
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * M_PI * k / n;
      const Vec2 q = point + r * Vec2(std::cos(a), std::sin(a));
      const double d = obstacles.distance(q, t_s);
      if (d >= margin_m && d > best_d) {
        best_d = d;
        best = q;
      }
    }
    if (best_d > -kInf) {
      free = best;
      return true;
    }
  }
  return false;
}

BangBangSampler::BangBangSampler(const TbbParams& params, std::uint64_t seed)
    : params_(params), seed_(seed), rng_(seed) {}

void BangBangSampler::reset() {
  rng_.seed(seed_);
  last_via_.reset();
}

SamplerResult BangBangSampler::plan(const State2D& start, const State2D& goal_in,
                                    const ObstacleSet& obstacles, const MotionLimits& limits) {
  validate(limits);
  const TbbParams& p = params_;
  const double vmax = limits.vmax_mps;
  SamplerResult result;
  const bool start_inside = obstacles.distance(start.position_m, 0.0) < 0.0;
  result.start_escaped = start_inside;

  State2D goal = goal_in;
  if (obstacles.distance(goal.position_m, kFarFuture_s) < 0.0) {
    Vec2 free;
    if (nearestFreePosition(obstacles, goal.position_m, kFarFuture_s, p.goal_search_radius_m,
                            kFreeMargin_m, free)) {
      goal = {free, Vec2::Zero()};
      result.goal_moved = true;
    }
  }
  result.goal = goal;

  // --- candidates (pivot lists); index 0 is the direct trajectory ---
  std::vector<std::vector<State2D>> cands;
  const int sampled = p.perturbations + p.evade_samples + p.random_samples;
  cands.reserve(16 + static_cast<std::size_t>(sampled));
  cands.emplace_back();
  std::vector<TrajectoryPath> paths;
  paths.reserve(cands.capacity());
  paths.push_back(TrajectoryPath::through(start, {}, goal, limits));
  std::vector<std::optional<CandidateScore>> scores(1);
  scores[0] = scoreCandidate(paths[0], obstacles, p, start_inside);

  const Vec2 to_goal = goal.position_m - start.position_m;
  const double distance_m = to_goal.norm();
  const Vec2 dir = unitOr(to_goal, Vec2::UnitX());
  const Vec2 normal(-dir.y(), dir.x());
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);

  if (start_inside) {
    Vec2 exit;
    if (nearestFreePosition(obstacles, start.position_m, 0.0, p.goal_search_radius_m,
                            kFreeMargin_m, exit)) {
      cands.push_back({{exit, Vec2::Zero()}});
      cands.push_back({{exit, unitOr(goal.position_m - exit, dir) * (0.5 * vmax)}});
    }
  }

  // Last cycle's choice: index `previous`, followed by its variants.
  std::optional<std::size_t> previous;
  if (last_via_) {
    std::vector<State2D> via = *last_via_;
    while (!via.empty()) {
      const State2D& pivot = via.front();
      const Vec2 ahead = pivot.position_m - start.position_m;
      const bool passed =
          ahead.norm() < kPivotReached_m ||
          (pivot.velocity_mps.norm() > 0.1 && ahead.dot(pivot.velocity_mps) < 0.0);
      if (!passed) break;
      via.erase(via.begin());
    }
    if (via.empty()) {
      previous = 0;  // the direct trajectory
    } else {
      previous = cands.size();
      cands.push_back(via);
      if (via.size() > 1) cands.emplace_back(via.begin() + 1, via.end());
      for (int k = 0; k < p.perturbations; ++k) {
        std::vector<State2D> q = via;
        q.front().position_m += p.perturb_position_sigma_m * Vec2(gauss(rng_), gauss(rng_));
        q.front().velocity_mps = capSpeed(
            q.front().velocity_mps + p.perturb_velocity_sigma_mps * Vec2(gauss(rng_), gauss(rng_)),
            vmax);
        cands.push_back(std::move(q));
      }
    }
  }

  if (scores[0]->collides) {
    // Evade the first obstacle the direct trajectory meets: pivots beside that point.
    const Vec2 hit = paths[0].position(scores[0]->first_collision_s);
    for (int k = 0; k < p.evade_samples; ++k) {
      const double side = (k % 2 == 0) ? 1.0 : -1.0;
      const double offset_m = 0.25 * static_cast<double>(k / 2 + 1);
      const double speed = (0.3 + 0.7 * unit01(rng_)) * vmax;
      cands.push_back({{hit + side * offset_m * normal, dir * speed}});
    }
    if (p.graph_pivots) {
      // The visibility graph knows a way around the polygons as they are now; its corners,
      // passed at rest, give straight segments that stay out of every static obstacle.
      const WaypointPath graph =
          planVisibilityPath(start.position_m, goal.position_m, obstaclePolygons(obstacles, 0.0));
      if (graph.status == PathStatus::kFound && graph.waypoints_m.size() > 2) {
        const auto& w = graph.waypoints_m;
        std::vector<State2D> corners;
        std::vector<Vec2> tangents;
        for (std::size_t i = 1; i + 1 < w.size(); ++i) {
          corners.push_back({w[i], Vec2::Zero()});
          const Vec2 in = unitOr(w[i] - w[i - 1], dir);
          const Vec2 out = unitOr(w[i + 1] - w[i], dir);
          tangents.push_back(unitOr(in + out, out));
        }
        cands.push_back(corners);
        for (const double f : {0.3, 0.6}) {
          std::vector<State2D> moving = corners;
          for (std::size_t i = 0; i < moving.size(); ++i) {
            moving[i].velocity_mps = tangents[i] * (f * vmax);
          }
          cands.push_back(moving);
        }
        for (const double f : {0.3, 0.6, 1.0}) {
          cands.push_back({{corners.front().position_m, tangents.front() * (f * vmax)}});
        }
      }
    }
  }

  // Fresh pivots in a band around the start-goal line, scaled with the distance.
  const double lateral_m = std::max(0.3, p.random_lateral_fraction * distance_m);
  for (int k = 0; k < p.random_samples; ++k) {
    const double along = 0.1 + 0.8 * unit01(rng_);
    const double beside = (2.0 * unit01(rng_) - 1.0) * lateral_m;
    const Vec2 pivot = start.position_m + along * to_goal + beside * normal;
    const Vec2 heading = unitOr(goal.position_m - pivot, dir);
    const double turn = (2.0 * unit01(rng_) - 1.0) * 0.6;
    const Vec2 v_dir(std::cos(turn) * heading.x() - std::sin(turn) * heading.y(),
                     std::sin(turn) * heading.x() + std::cos(turn) * heading.y());
    cands.push_back({{pivot, v_dir * (unit01(rng_) * vmax)}});
  }

  // --- time-optimal durations, then collision checks in order of duration ---
  for (std::size_t i = 1; i < cands.size(); ++i) {
    paths.push_back(TrajectoryPath::through(start, cands[i], goal, limits));
  }
  scores.resize(cands.size());
  result.candidates = static_cast<int>(cands.size());
  result.checked = 1;
  const auto check = [&](std::size_t i) -> const CandidateScore& {
    if (!scores[i]) {
      scores[i] = scoreCandidate(paths[i], obstacles, p, start_inside);
      ++result.checked;
    }
    return *scores[i];
  };

  // Hysteresis: a new choice must beat last cycle's by hysteresis_s.
  double bound_s = kInf;
  if (previous) {
    const CandidateScore& s = check(*previous);
    if (!s.collides) bound_s = s.score_s - p.hysteresis_s;
  }
  std::vector<std::size_t> order(cands.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return paths[a].duration() < paths[b].duration();
  });
  std::optional<std::size_t> best;
  double best_s = kInf;
  for (const std::size_t i : order) {
    if (previous && i == *previous) continue;
    // Every penalty is >= 0, so a duration at or above the bound cannot win; nor can any
    // later (longer) candidate.
    if (paths[i].duration() >= std::min(bound_s, best_s)) break;
    const CandidateScore& s = check(i);
    if (!s.collides && s.score_s < std::min(bound_s, best_s)) {
      best = i;
      best_s = s.score_s;
    }
  }

  std::size_t chosen = 0;
  if (best) {
    chosen = *best;
    result.valid = true;
  } else if (previous && !scores[*previous]->collides) {
    chosen = *previous;
    result.valid = true;
    result.kept_previous = true;
  } else {
    // Nothing is free: every candidate was checked (no bound applied). Take the one that
    // collides latest, which leaves the most time for the next cycles to find a way.
    double latest_s = -kInf;
    for (std::size_t i = 0; i < cands.size(); ++i) {
      const CandidateScore& s = check(i);
      if (s.first_collision_s > latest_s + 1e-9) {
        latest_s = s.first_collision_s;
        chosen = i;
      }
    }
  }
  result.path = paths[chosen];
  result.via = cands[chosen];
  result.check = *scores[chosen];
  result.score_s = result.valid ? scores[chosen]->score_s : kInf;
  last_via_ = cands[chosen];
  return result;
}

TbbStrategy::TbbStrategy(const TbbParams& params, std::uint64_t seed)
    : params_(params), sampler_(params, seed) {
  params_.validate(tbbVariantName(params_.variant));
}

void TbbStrategy::reset() {
  sampler_.reset();
  last_ = SamplerResult();
  reference_path_.reset();
  reference_t0_s_ = 0.0;
}

PlanningOutput TbbStrategy::plan(const PlanningInput& input) {
  validatePlanningInput(input, name());
  const ActuatorModel model{input.limits, input.angular};
  // The thesis's TBB takes the vision state as the current one; TBBES replays the commands
  // still in flight on the filtered state (state_predictor.hpp).
  const RobotState source =
      params_.variant == TbbVariant::kTbb
          ? input.vision
          : predictState(input.filtered, input.recent_commands, input.now_s, params_.delay_s,
                         model);
  const State2D measured{source.position_m, source.velocity_mps};
  State2D start = measured;

  // TBBES-FB plans on from where its last plan says the robot should be now, as long as the
  // robot is close to it, and corrects the difference with feedback. Re-planning from the
  // measured state every cycle instead would make the reference equal the measurement and
  // leave nothing to correct.
  bool tracking = false;
  if (params_.variant == TbbVariant::kTbbesFb && reference_path_) {
    const TrajectoryPoint ref = reference_path_->at(input.now_s - reference_t0_s_);
    if ((ref.position_m - measured.position_m).norm() <= params_.resync_position_error_m &&
        (ref.velocity_mps - measured.velocity_mps).norm() <= params_.resync_velocity_error_mps) {
      start = {ref.position_m, ref.velocity_mps};
      tracking = true;
    }
  }

  // Plain TBB cannot see where the robot really is, but it knows its loop stops late: the
  // static obstacles grow by that excess (withDelayMargin), the others plan on them as given.
  std::optional<ObstacleSet> grown;
  if (params_.variant == TbbVariant::kTbb && params_.delay_margin) {
    grown = withDelayMargin(input.obstacles, measured, params_, input.limits);
  }
  last_ = sampler_.plan(start, {input.target_position_m, input.target_velocity_mps},
                        grown ? *grown : input.obstacles, input.limits);

  PlanningOutput out;
  // The command is the plan one cycle ahead, not at t = 0: the robot's controller ramps
  // from its current velocity toward the command at its acceleration limit, so commanding
  // v(0) (the velocity it already has) would never accelerate it, while v(cycle) makes it
  // follow the planned acceleration until the next command replaces this one.
  const double lookahead_s = params_.command_lookahead_cycles * input.cycle_dt_s;
  out.command_velocity_mps = last_.path.velocity(lookahead_s);
  if (tracking) {
    const Vec2 position_error = start.position_m - measured.position_m;
    const Vec2 velocity_error = start.velocity_mps - measured.velocity_mps;
    out.command_velocity_mps +=
        params_.position_gain_per_s * position_error + params_.velocity_gain * velocity_error;
    out.command_velocity_mps = capSpeed(out.command_velocity_mps, input.limits.vmax_mps);
  }
  out.command_omega_radps = headingCommand(source.heading_rad, source.yaw_rate_radps,
                                           input.target_heading_rad, input.angular, lookahead_s);
  out.planned_from = start;
  out.samples = sampleTrajectory(last_.path, params_.sample_dt_s);
  out.reference_position_m = start.position_m;
  out.reference_velocity_mps = start.velocity_mps;
  out.estimated_time_to_goal_s = last_.path.duration();
  out.goal_moved = last_.goal_moved;
  out.start_escaped = last_.start_escaped;

  if (params_.variant == TbbVariant::kTbbesFb) {
    reference_path_ = last_.path;
    reference_t0_s_ = input.now_s;
  }
  return out;
}

namespace {

// Plain TBB plans from the vision state, which shows the robot as it was one vision latency
// (about 45 ms: 35 ms delay + 10 ms processing) ago, so "now" on its plan lies about three
// cycles in; the fourth is the cycle the command is meant for. The estimator variants plan
// from the present (the Smith prediction), so for them "now" is t = 0 and one cycle ahead is
// right. With one cycle, TBB on navbench-sim accelerates at about a/6 and does not settle
// (docs/strategies.md, "TBB and the delay").
// Even so its loop brakes late and weakly (0.45 of the limit with noisy vision), so
// near a defense area or wall it overshoots into it; the delay margin keeps that overshoot
// out of static obstacles (withDelayMargin; docs/strategies.md, "TBB's delay margin").
TbbParams defaultsFor(TbbVariant variant) {
  TbbParams p;
  p.variant = variant;
  if (variant == TbbVariant::kTbb) {
    p.command_lookahead_cycles = 4.0;
    p.delay_margin = true;
  }
  return p;
}

}  // namespace

std::unique_ptr<NavigationStrategy> makeTbbStrategy(TbbVariant variant, const YAML::Node& params,
                                                    std::uint64_t seed) {
  TbbParams p = defaultsFor(variant);
  parseParams(tbbVariantName(variant), params, p);
  return std::make_unique<TbbStrategy>(p, seed);
}

std::string tbbDefaultsYaml(TbbVariant variant) { return paramsYaml(defaultsFor(variant));
}

}  // namespace navbench::planner
