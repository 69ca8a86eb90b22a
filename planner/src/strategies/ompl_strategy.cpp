// Strategy "ompl" (docs/strategies.md, section "OMPL").
//
// One cycle:
//  1. Start inside an obstacle: escape to the nearest free point first. Goal inside one: use
//     the nearest free point and report goal_moved.
//  2. Reuse the stored waypoints if the target has not moved and the remaining polyline is
//     still free; no OMPL call then.
//  3. Otherwise try the straight line, and only if it is blocked ask OMPL (RRT-Connect or
//     RRT*) for a path against the obstacles at "now", simplified. New paths keep a planning
//     clearance; a stored one stays reusable while it is valid in the hard model.
//  4. Time-parameterise the waypoints with bang-bang segments through via states and check
//     the result against the time-aware obstacles. A path that collides in time with a
//     moving robot is planned once more against the robots swept over a horizon.
//
// Determinism: every random source that shapes the result is an OMPL RNG owned by an object
// this file creates, and each is given a local seed derived from the factory seed and the
// index of the OMPL call (see seedFor). The planner stops on an iteration budget, which does
// not depend on the machine; the wall-clock budget is only a safety cap, and when it fires
// first the result depends on load (counted in OmplStrategyStats::wall_clock_capped).

#include "navbench/planner/strategies/ompl_strategy.hpp"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "navbench/planner/collision_checker.hpp"
#include "navbench/planner/heading.hpp"
#include "navbench/planner/state_predictor.hpp"
#include "navbench/planner/strategy_registry.hpp"
#include "navbench/planner/trajectory_path.hpp"
#include "navbench/planner/visibility_graph.hpp"

namespace navbench::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// A waypoint closer than this to the robot counts as reached and is dropped, m.
constexpr double kWaypointReached_m = 0.05;
// Ring search for a free point when the polygon-based nearest point is not free in our
// model (e.g. it fell outside the planning box): ring spacing, directions per ring, reach.
constexpr double kRingStep_m = 0.01;
constexpr int kRingDirections = 32;
constexpr double kRingReach_m = 3.0;
// Via speeds tried, as fractions of the corner speed; the quickest collision-free one is
// used. The last (0) stops at every corner, so its legs are exactly the validated polyline.
constexpr double kViaSpeedScales[] = {1.0, 0.75, 0.5, 0.25, 0.0};
// Iteration budgets when max_iterations is 0: about 2 ms per call each in the worst cases
// measured (docs/strategies.md, "OMPL").
constexpr int kDefaultRrtConnectIterations = 1000;
constexpr int kDefaultRrtStarIterations = 200;
// Path simplification: shortcut attempts per simplifier round; corner tightening sweeps and
// bisection steps per corner (2^-8 of the way to the chord).
constexpr unsigned int kShortcutAttempts = 64;
// Spacing of the points the string is pulled through after simplification, m.
constexpr double kDensify_m = 0.1;
constexpr int kTightenSweeps = 3;
constexpr int kTightenBisections = 8;
constexpr long kTightenQueryBudget = 4000;
// The minimum motion-check step grows with the obstacles' rounding radius (FreeSpace). The
// bound holds for any radius; the cap keeps the last-valid point OMPL gets back from a
// blocked motion within a few centimetres of the truth, m.
constexpr double kMaxRoundingForStep_m = 0.1;

// ------------------------------------------------------------------------------------------
// Parameters

// `planner` is a name, which the registry's numeric reader does not take: it is read here
// and the rest of the map goes through the shared parseParams (unknown keys, types, ranges).
OmplStrategyParams parseOmplParams(const YAML::Node& node) {
  OmplStrategyParams p;
  if (node && node.IsMap() && node["planner"]) {
    const YAML::Node name = node["planner"];
    if (!name.IsScalar()) {
      throw std::invalid_argument(
          "strategy 'ompl': parameter 'planner' must be rrtconnect or rrtstar");
    }
    p.planner = name.Scalar();
    // A new map: assigning to a node that aliases `node` would rewrite the caller's YAML.
    YAML::Node numeric(YAML::NodeType::Map);
    for (const auto& entry : node) {
      if (entry.first.as<std::string>() != "planner") numeric[entry.first] = entry.second;
    }
    parseParams("ompl", numeric, p);
    return p;
  }
  parseParams("ompl", node, p);
  return p;
}

// ------------------------------------------------------------------------------------------
// Seeds

std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// OMPL seeds are 32-bit; `stream` separates the sampler, simplifier and planner of one call.
std::uint_fast32_t seedFor(std::uint64_t seed, std::uint64_t call, std::uint64_t stream) {
  const std::uint64_t mixed = splitMix64(splitMix64(seed ^ splitMix64(call)) + stream);
  return static_cast<std::uint_fast32_t>(mixed & 0xFFFFFFFFULL);
}

// OMPL's global state is set once per process, before this file creates any RNG. The
// global seed only feeds RNGs we do not reach (e.g. inside OMPL's nearest-neighbour
// structures, whose exact queries do not change results); a second instance with another
// seed cannot change it, which is harmless because everything we reach is seeded locally.
void configureOmplOnce(std::uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    // Before setSeed, so even its "already started" complaint stays off stderr.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(splitMix64(seed) % 2147483646ULL) + 1U);
  });
}

// ------------------------------------------------------------------------------------------
// Our collision model as the geometric planner sees it

struct Box {
  Vec2 lo_m = Vec2::Zero();
  Vec2 hi_m = Vec2::Zero();
  bool contains(const Vec2& p) const {
    return p.x() >= lo_m.x() && p.x() <= hi_m.x() && p.y() >= lo_m.y() && p.y() <= hi_m.y();
  }
  // Distance to the nearest side from inside (negative outside along an axis), m.
  double insideDistance(const Vec2& p) const {
    return std::min({p.x() - lo_m.x(), hi_m.x() - p.x(), p.y() - lo_m.y(), hi_m.y() - p.y()});
  }
  Vec2 clamp(const Vec2& p, double inset_m) const {
    return {std::clamp(p.x(), lo_m.x() + inset_m, hi_m.x() - inset_m),
            std::clamp(p.y(), lo_m.y() + inset_m, hi_m.y() - inset_m)};
  }
};

// The field plus its run-off area: the robot can physically be nowhere else.
Box planningBox(const FieldGeometry& field) {
  const Vec2 half(field.halfLength() + field.boundary_width_m,
                  field.halfWidth() + field.boundary_width_m);
  return {-half, half};
}

// Every inflated obstacle is a union of discs of at least this radius (a circle of its own
// radius, a box rounded by its corner radius); half-planes, like the walls of the planning
// box, are unions of discs of any radius.
double roundingRadius(const ObstacleSet& obstacles) {
  double r = std::numeric_limits<double>::infinity();
  for (const auto& c : obstacles.circles()) r = std::min(r, c.radius_m);
  for (const auto& b : obstacles.rectangles()) r = std::min(r, b.corner_radius_m);
  for (const auto& m : obstacles.movingCircles()) r = std::min(r, m.radius_m);
  for (const auto& p : obstacles.plannedCircles()) r = std::min(r, p.radius_m);
  return std::max(r, 0.0);
}

// The obstacles at one instant plus the planning box. A point is valid when its distance is
// at least the required clearance: `clearance_m` in general, shrinking to the hard margin
// near the given endpoints (a start or goal close to an obstacle stays reachable, along a
// cone that leaves it no closer than it already is). With clearance = margin this is the
// hard model: our obstacles, up to the margin that bounds the step count.
class FreeSpace {
 public:
  FreeSpace(const ObstacleSet& obstacles, const Box& box, double margin_m,
            double clearance_m = 0.0, std::vector<Vec2> endpoints_m = {})
      : obstacles_(&obstacles),
        box_(box),
        margin_m_(margin_m),
        clearance_m_(std::max(margin_m, clearance_m)),
        endpoints_m_(std::move(endpoints_m)) {
    // Two points at distance >= m from a union of discs of radius >= rho see no disc
    // between them when they are at most 2 sqrt(2 rho m + m^2) apart (the disc centres are
    // >= rho + m from both ends). So a step never needs to be shorter than that, which keeps
    // a segment grazing an obstacle from crawling at the margin.
    const double rho = std::min(roundingRadius(obstacles), kMaxRoundingForStep_m);
    min_step_m_ = 2.0 * std::sqrt(2.0 * rho * margin_m + margin_m * margin_m);
  }

  double required(const Vec2& p) const {
    double r = clearance_m_;
    for (const Vec2& e : endpoints_m_) r = std::min(r, (p - e).norm());
    return std::max(margin_m_, r);
  }

  // A lower bound on the Euclidean distance to the nearest obstacle or box side at t = 0;
  // like each obstacle's distance, it changes by at most 1 m per metre moved.
  double distance(const Vec2& p) const {
    ++queries_;
    return std::min(obstacles_->distance(p, 0.0), box_.insideDistance(p));
  }
  /// Distance queries so far: a machine-independent measure of work, for budgets.
  long queries() const { return queries_; }
  bool valid(const Vec2& p) const { return distance(p) >= required(p); }

  // Walks a -> b checking that points are valid (so at least the margin away). A step is the
  // local distance
  // (every point within it is free, the distance being 1-Lipschitz) or the minimum step
  // (free by the disc argument above), whichever is longer; so a motion this accepts never
  // enters an obstacle, between steps included. Returns the fraction of the segment known
  // valid (1 when valid).
  double validFraction(const Vec2& a, const Vec2& b) const {
    const double length_m = (b - a).norm();
    if (length_m == 0.0) return valid(a) ? 1.0 : 0.0;
    double s_m = 0.0;
    double last_valid_m = 0.0;
    while (true) {
      const Vec2 p = a + (b - a) * (s_m / length_m);
      const double d = distance(p);
      if (d < required(p)) return last_valid_m / length_m;
      last_valid_m = s_m;
      if (s_m >= length_m) return 1.0;
      s_m = std::min(length_m, s_m + std::max(d, min_step_m_));
    }
  }
  bool segmentValid(const Vec2& a, const Vec2& b) const { return validFraction(a, b) >= 1.0; }

  const Box& box() const { return box_; }
  const ObstacleSet& obstacles() const { return *obstacles_; }
  double margin() const { return margin_m_; }

 private:
  const ObstacleSet* obstacles_;
  Box box_;
  double margin_m_;
  double clearance_m_;
  std::vector<Vec2> endpoints_m_;
  double min_step_m_ = 0.0;
  mutable long queries_ = 0;
};

// ------------------------------------------------------------------------------------------
// OMPL glue: our model behind OMPL's interfaces, and locally seeded random sources

Vec2 toVec(const ob::State* state) {
  const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  return {s->values[0], s->values[1]};
}

class ModelValidityChecker : public ob::StateValidityChecker {
 public:
  ModelValidityChecker(const ob::SpaceInformationPtr& si, const FreeSpace& free)
      : ob::StateValidityChecker(si), free_(free) {}
  bool isValid(const ob::State* state) const override { return free_.valid(toVec(state)); }
  double clearance(const ob::State* state) const override { return free_.distance(toVec(state)); }

 private:
  const FreeSpace& free_;
};

class ModelMotionValidator : public ob::MotionValidator {
 public:
  ModelMotionValidator(const ob::SpaceInformationPtr& si, const FreeSpace& free)
      : ob::MotionValidator(si), free_(free) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = free_.segmentValid(toVec(s1), toVec(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const double fraction = free_.validFraction(toVec(s1), toVec(s2));
    const bool ok = fraction >= 1.0;
    if (!ok) {
      last_valid.second = fraction;
      if (last_valid.first != nullptr) {
        si_->getStateSpace()->interpolate(s1, s2, fraction, last_valid.first);
      }
    }
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

 private:
  const FreeSpace& free_;
};

class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

// RRT-Connect draws its randomness from the sampler; its own member RNG is seeded too so
// that nothing it might use comes from the process-wide seed.
class SeededRrtConnect : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

// RRT* uses its member RNG for goal biasing.
class SeededRrtStar : public og::RRTstar {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::RRTstar(si) {
    rng_.setLocalSeed(seed);
  }
};

struct GeometricResult {
  bool found = false;
  bool wall_clock_capped = false;
  /// After the start: turning points, then the goal.
  std::vector<Vec2> waypoints_m;
};

// Drops the waypoints the path can skip with a free straight segment. From each kept point
// it jumps to the last point if it is visible, otherwise bisects for a visible one as far
// as possible: visibility along a path is nearly monotonic, and where it is not this only
// keeps a few more corners, while a full scan costs O(n^2) motion checks.
std::vector<Vec2> pullString(const std::vector<Vec2>& points, const FreeSpace& free) {
  std::vector<Vec2> out{points.front()};
  std::size_t i = 0;
  while (i + 1 < points.size()) {
    std::size_t visible = i + 1;  // consecutive points are connected by the path itself
    std::size_t hidden = points.size() - 1;
    if (hidden > visible && free.segmentValid(points[i], points[hidden])) visible = hidden;
    while (hidden > visible + 1) {
      const std::size_t mid = visible + (hidden - visible) / 2;
      (free.segmentValid(points[i], points[mid]) ? visible : hidden) = mid;
    }
    out.push_back(points[visible]);
    i = visible;
  }
  return out;
}

// Extra points every `spacing_m` along the polyline, so that pulling the string can cut
// from the middle of one leg to the middle of another, not only between OMPL's states.
std::vector<Vec2> densify(const std::vector<Vec2>& points, double spacing_m) {
  std::vector<Vec2> out{points.front()};
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec2 a = points[i - 1];
    const Vec2 b = points[i];
    const auto pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing_m)));
    for (int k = 1; k <= pieces; ++k) {
      out.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
    }
  }
  return out;
}

// Slides each corner toward the chord of its neighbours as far as both legs stay free
// (bisection), a few sweeps, then pulls the string again. The simplifier's shortcuts are
// random and end at random points of the old path; this pulls the corners onto the
// obstacles (at the required clearance). It works within a budget of distance queries:
// work, not time, so the result does not depend on the machine.
std::vector<Vec2> tightenCorners(std::vector<Vec2> points, const FreeSpace& free) {
  const long budget_end = free.queries() + kTightenQueryBudget;
  for (int sweep = 0; sweep < kTightenSweeps && free.queries() < budget_end; ++sweep) {
    for (std::size_t i = 1; i + 1 < points.size() && free.queries() < budget_end; ++i) {
      const Vec2 a = points[i - 1];
      const Vec2 b = points[i + 1];
      const Vec2 v = points[i];
      const Vec2 ab = b - a;
      const double len_sq = ab.squaredNorm();
      const double u = len_sq > 0.0 ? std::clamp((v - a).dot(ab) / len_sq, 0.0, 1.0) : 0.0;
      const Vec2 target = a + u * ab;
      auto legsFree = [&](double lambda) {
        const Vec2 moved = v + lambda * (target - v);
        return free.segmentValid(a, moved) && free.segmentValid(moved, b);
      };
      double lo = 0.0;
      double hi = 1.0;
      if (legsFree(1.0)) {
        lo = 1.0;
      } else {
        for (int k = 0; k < kTightenBisections; ++k) {
          const double mid = 0.5 * (lo + hi);
          (legsFree(mid) ? lo : hi) = mid;
        }
      }
      points[i] = v + lo * (target - v);
    }
    points = pullString(points, free);
  }
  return points;
}

GeometricResult planWithOmpl(const FreeSpace& free, const Vec2& start_m, const Vec2& goal_m,
                             const OmplStrategyParams& params, std::uint64_t seed,
                             std::uint64_t call) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, free.box().lo_m.x());
  bounds.setHigh(0, free.box().hi_m.x());
  bounds.setLow(1, free.box().lo_m.y());
  bounds.setHigh(1, free.box().hi_m.y());
  space->setBounds(bounds);
  const std::uint_fast32_t sampler_seed = seedFor(seed, call, 1);
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, sampler_seed);
  });

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<ModelValidityChecker>(si, free));
  si->setMotionValidator(std::make_shared<ModelMotionValidator>(si, free));
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  start[0] = start_m.x();
  start[1] = start_m.y();
  goal[0] = goal_m.x();
  goal[1] = goal_m.y();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);

  ob::PlannerPtr planner;
  if (params.planner == "rrtstar") {
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    auto rrt = std::make_shared<SeededRrtStar>(si, seedFor(seed, call, 3));
    if (params.range_m > 0.0) rrt->setRange(params.range_m);
    planner = rrt;
  } else {
    auto rrt = std::make_shared<SeededRrtConnect>(si, seedFor(seed, call, 3));
    if (params.range_m > 0.0) rrt->setRange(params.range_m);
    planner = rrt;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();

  // The iteration count is the budget; the clock is only read as a safety cap. RRT* keeps
  // improving until the budget ends and costs more per iteration, hence its lower default.
  const int max_iterations = params.max_iterations > 0 ? params.max_iterations
                             : params.planner == "rrtstar" ? kDefaultRrtStarIterations
                                                           : kDefaultRrtConnectIterations;
  GeometricResult result;
  int evaluations = 0;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                             std::chrono::duration<double>(params.time_budget_s));
  const ob::PlannerTerminationCondition ptc([&]() {
    if (++evaluations > max_iterations) return true;
    if (params.time_budget_s > 0.0 && std::chrono::steady_clock::now() >= deadline) {
      result.wall_clock_capped = true;
      return true;
    }
    return false;
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) return result;

  og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
  SeededSimplifier simplifier(si, seedFor(seed, call, 2));
  for (int pass = 0; pass < params.simplify_rounds; ++pass) {
    // Range ratio 1: connections may be tried between any two states of the path. A fixed
    // number of attempts, because OMPL's default (the number of states) is a handful here.
    simplifier.reduceVertices(path, 0, 0, 1.0);
    simplifier.shortcutPath(path, kShortcutAttempts, kShortcutAttempts, 1.0);
  }
  simplifier.collapseCloseVertices(path);

  std::vector<Vec2> points;
  points.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) points.push_back(toVec(path.getState(i)));
  // The path starts and ends at our exact start and goal; pin them against rounding.
  points.front() = start_m;
  points.back() = goal_m;
  points = tightenCorners(pullString(densify(points, kDensify_m), free), free);
  result.waypoints_m.assign(points.begin() + 1, points.end());
  result.found = !result.waypoints_m.empty();
  return result;
}

// ------------------------------------------------------------------------------------------
// Free points for starts and goals inside obstacles

std::optional<Vec2> nearestValidPoint(const Vec2& point_m, const FreeSpace& free) {
  const Vec2 in_box = free.box().clamp(point_m, 2.0 * free.margin());
  if (free.valid(in_box)) return in_box;
  const std::vector<ConvexPolygon> polygons = obstaclePolygons(free.obstacles(), 0.0);
  Vec2 candidate = in_box;
  if (nearestFreePoint(in_box, polygons, candidate)) {
    candidate = free.box().clamp(candidate, 2.0 * free.margin());
    if (free.valid(candidate)) return candidate;
  }
  // The polygons are circumscribing approximations and ignore the box; search our own
  // model outward in rings, nearest ring first, directions in a fixed order.
  const double two_pi = 2.0 * std::acos(-1.0);
  for (double r_m = kRingStep_m; r_m <= kRingReach_m; r_m += kRingStep_m) {
    for (int k = 0; k < kRingDirections; ++k) {
      const double a = two_pi * k / kRingDirections;
      const Vec2 q = in_box + r_m * Vec2(std::cos(a), std::sin(a));
      if (free.box().contains(q) && free.valid(q)) return q;
    }
  }
  return std::nullopt;
}

// ------------------------------------------------------------------------------------------
// Time parameterisation

// Via velocities. A corner is passed along the bisector of its two legs, so the trajectory
// stays on the outside of a turn around the obstacle that caused it. Its speed is the least
// of three limits:
//  - the turn: factor * vmax * (1 + cos theta) / 2 (full speed straight on, half at 90 deg,
//    zero for a reversal);
//  - the curvature: a corner with turn theta and a shorter leg of length L bends like an arc
//    of radius L / theta at most, so v <= sqrt(a * L / theta) keeps the centripetal
//    acceleration within a (this is what slows down short legs wrapping a round obstacle);
//  - reachability along the polyline: from the current speed forward at the acceleration
//    limit, and from the goal velocity backward at the braking limit.
// a is the smaller of the acceleration and braking limits. `scale` multiplies the corner
// speeds (the rungs of timeParameterise).
std::vector<State2D> viaStates(const Vec2& from_m, double from_speed_mps,
                               const std::vector<Vec2>& waypoints_m, double goal_speed_mps,
                               const MotionLimits& limits, double factor, double scale) {
  const std::size_t n = waypoints_m.size();
  std::vector<State2D> via;
  if (n < 2) return via;
  const double a_mps2 = std::min(limits.accel_mps2, limits.brake_mps2);
  std::vector<double> speed(n, 0.0);  // index i: at waypoints_m[i]; the last is the goal
  std::vector<Vec2> direction(n, Vec2::Zero());
  std::vector<double> leg_in(n, 0.0);  // length of the leg arriving at waypoints_m[i]
  for (std::size_t i = 0; i < n; ++i) {
    leg_in[i] = (waypoints_m[i] - (i == 0 ? from_m : waypoints_m[i - 1])).norm();
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double l_in = leg_in[i];
    const double l_out = leg_in[i + 1];
    if (l_in < 1e-9 || l_out < 1e-9 || factor * scale <= 0.0) continue;
    const Vec2 in = (waypoints_m[i] - (i == 0 ? from_m : waypoints_m[i - 1])) / l_in;
    const Vec2 out = (waypoints_m[i + 1] - waypoints_m[i]) / l_out;
    const Vec2 bisector = in + out;
    if (bisector.norm() < 1e-9) continue;  // a reversal: stop there
    const double cos_turn = std::clamp(in.dot(out), -1.0, 1.0);
    const double turn_rad = std::acos(cos_turn);
    double v = factor * limits.vmax_mps * 0.5 * (1.0 + cos_turn);
    if (turn_rad > 1e-9) v = std::min(v, std::sqrt(a_mps2 * std::min(l_in, l_out) / turn_rad));
    speed[i] = scale * v;
    direction[i] = bisector.normalized();
  }
  speed[n - 1] = goal_speed_mps;
  double reachable = from_speed_mps;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    reachable = std::sqrt(reachable * reachable + 2.0 * limits.accel_mps2 * leg_in[i]);
    speed[i] = std::min(speed[i], reachable);
    reachable = speed[i];
  }
  double brakeable = goal_speed_mps;
  for (std::size_t i = n - 1; i-- > 0;) {
    brakeable = std::sqrt(brakeable * brakeable + 2.0 * limits.brake_mps2 * leg_in[i + 1]);
    speed[i] = std::min(speed[i], brakeable);
    brakeable = speed[i];
  }
  for (std::size_t i = 0; i + 1 < n; ++i) via.push_back({waypoints_m[i], speed[i] * direction[i]});
  return via;
}

// The part of a trajectory after t0, seen with its own clock, for checkTrajectory.
struct TrajectoryTail {
  const TrajectoryPath* path;
  double t0_s;
  double duration() const { return std::max(0.0, path->duration() - t0_s); }
  Vec2 position(double t_s) const { return path->position(t_s + t0_s); }
};

// The obstacles as they will be t0 seconds from now, with a clock starting then.
ObstacleSet advancedBy(const ObstacleSet& obstacles, double t0_s) {
  ObstacleSet out(0.0);  // members are already inflated
  for (const auto& c : obstacles.circles()) out.add(c);
  for (const auto& r : obstacles.rectangles()) out.add(r);
  for (const auto& m : obstacles.movingCircles()) {
    out.add(MovingCircle{m.centerAt(t0_s), m.velocity_mps, m.radius_m,
                         std::max(0.0, m.horizon_s - t0_s)});
  }
  for (const auto& planned : obstacles.plannedCircles()) {
    PlannedCircle shifted = planned;
    for (auto& sample : shifted.samples) sample.t_s -= t0_s;
    out.add(shifted);
  }
  return out;
}

// Moving robots replaced by static copies along their predicted motion.
ObstacleSet sweptObstacles(const ObstacleSet& obstacles, double horizon_s, double dt_s) {
  ObstacleSet out(0.0);
  for (const auto& c : obstacles.circles()) out.add(c);
  for (const auto& r : obstacles.rectangles()) out.add(r);
  for (const auto& m : obstacles.movingCircles()) {
    const double until_s = std::min(horizon_s, m.horizon_s);
    const auto steps = static_cast<int>(std::ceil(until_s / dt_s));
    for (int k = 0; k <= steps; ++k) {
      out.add(StaticCircle{m.centerAt(std::min(k * dt_s, until_s)), m.radius_m});
    }
  }
  for (const auto& planned : obstacles.plannedCircles()) {
    const auto steps = static_cast<int>(std::ceil(horizon_s / dt_s));
    for (int k = 0; k <= steps; ++k) {
      out.add(StaticCircle{planned.centerAt(std::min(k * dt_s, horizon_s)), planned.radius_m});
    }
  }
  return out;
}

struct TimedPlan {
  TrajectoryPath path;
  bool collides = true;
};

// start -> (escape point) -> waypoints, timed at every via-speed rung and checked against
// the time-aware obstacles. An escape leg starts inside an obstacle by definition,
// so the check begins where it ends.
TimedPlan timeParameterise(const State2D& start, const std::vector<Vec2>& waypoints_m,
                           const Vec2& goal_velocity_mps, bool escaping,
                           const PlanningInput& input, const OmplStrategyParams& params) {
  const bool has_corners = waypoints_m.size() > 1 && params.corner_speed_factor > 0.0;
  std::vector<TrajectoryPath> candidates;
  for (const double scale : kViaSpeedScales) {
    const std::vector<State2D> via =
        viaStates(start.position_m, start.velocity_mps.norm(), waypoints_m,
                  goal_velocity_mps.norm(), input.limits, params.corner_speed_factor, scale);
    candidates.push_back(TrajectoryPath::through(
        start, via, {waypoints_m.back(), goal_velocity_mps}, input.limits));
    if (!has_corners) break;  // without corners every rung is the same trajectory
  }
  // Faster corners are not always faster overall (a bulge can cost more than it saves), so
  // the quickest collision-free rung wins: timing is cheap, checking is not, so check in
  // order of duration and stop at the first that passes. Stable, so ties keep rung order.
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return candidates[a].duration() < candidates[b].duration();
  });
  const CollisionCheckParams check{params.check_dt_s, 0.0, true};
  for (const std::size_t i : order) {
    const TrajectoryPath& path = candidates[i];
    bool collides = false;
    if (escaping) {
      const double escape_end_s = path.segments().front().length_s;
      collides = checkTrajectory(TrajectoryTail{&path, escape_end_s},
                                 advancedBy(input.obstacles, escape_end_s), check)
                     .collides;
    } else {
      collides = checkTrajectory(path, input.obstacles, check).collides;
    }
    if (!collides) return {path, false};
  }
  // All collide: the one that stops at every corner follows the validated polyline.
  return {candidates.back(), true};
}

// ------------------------------------------------------------------------------------------
// The strategy

class OmplStrategy final : public NavigationStrategy {
 public:
  OmplStrategy(OmplStrategyParams params, std::uint64_t seed)
      : params_(std::move(params)), seed_(seed) {}

  PlanningOutput plan(const PlanningInput& input) override;
  void reset() override {
    stored_ = StoredPlan();
    stats_ = {};
    ompl_call_index_ = 0;
  }
  std::string name() const override { return "ompl"; }
  const OmplStrategyStats& stats() const { return stats_; }

 private:
  struct StoredPlan {
    bool valid = false;
    Vec2 target_m = Vec2::Zero();  ///< the task target it was planned to
    std::vector<Vec2> waypoints_m;  ///< after the start, goal last
  };

  GeometricResult callOmpl(const FreeSpace& free, const Vec2& from_m, const Vec2& goal_m) {
    ++stats_.ompl_calls;
    GeometricResult r = planWithOmpl(free, from_m, goal_m, params_, seed_, ++ompl_call_index_);
    if (r.wall_clock_capped) ++stats_.wall_clock_capped;
    if (!r.found) ++stats_.ompl_failures;
    return r;
  }

  std::optional<std::vector<Vec2>> reusableWaypoints(const FreeSpace& hard,
                                                     const FreeSpace& planning,
                                                     const Vec2& anchor_m, const Vec2& goal_m,
                                                     const Vec2& target_m) const;

  OmplStrategyParams params_;
  std::uint64_t seed_;
  std::uint64_t ompl_call_index_ = 0;
  StoredPlan stored_;
  OmplStrategyStats stats_;
};

std::optional<std::vector<Vec2>> OmplStrategy::reusableWaypoints(const FreeSpace& hard,
                                                                 const FreeSpace& planning,
                                                                 const Vec2& anchor_m,
                                                                 const Vec2& goal_m,
                                                                 const Vec2& target_m) const {
  const double threshold = params_.replan_target_threshold_m;
  if (!stored_.valid || (target_m - stored_.target_m).norm() > threshold ||
      (goal_m - stored_.waypoints_m.back()).norm() > threshold) {
    return std::nullopt;
  }
  std::vector<Vec2> waypoints = stored_.waypoints_m;
  waypoints.back() = goal_m;  // follows a target drift below the threshold
  // Progress: drop corners that are reached, or that can already be cut with the planning
  // clearance. What remains only has to be valid in the hard model: a robot a little off
  // its path keeps it, which avoids replanning (and flicker) on every tracking error.
  while (waypoints.size() > 1 && ((waypoints.front() - anchor_m).norm() < kWaypointReached_m ||
                                  planning.segmentValid(anchor_m, waypoints[1]))) {
    waypoints.erase(waypoints.begin());
  }
  Vec2 from = anchor_m;
  for (const Vec2& w : waypoints) {
    if (!hard.segmentValid(from, w)) return std::nullopt;
    from = w;
  }
  return waypoints;
}

PlanningOutput OmplStrategy::plan(const PlanningInput& input) {
  validatePlanningInput(input, "ompl");
  ++stats_.cycles;
  // Like TBBES, plan from where the robot will be when this cycle's command acts: the
  // delayed state with the commands still in flight replayed on it. Without it the
  // plan's braking starts one loop delay late and the robot overshoots every goal
  // (measured on navbench-sim: about 1 m at 1 m/s).
  const RobotState& seen = params_.plan_from_vision ? input.vision : input.filtered;
  const RobotState from =
      params_.predict_delay_s > 0.0
          ? predictState(seen, input.recent_commands, input.now_s, params_.predict_delay_s,
                         ActuatorModel{input.limits, input.angular})
          : seen;
  const State2D start{from.position_m, from.velocity_mps};
  // The hard model decides what is inside and what can be reused; new paths are planned
  // with the preferred clearance (see FreeSpace).
  const FreeSpace free(input.obstacles, planningBox(input.field), params_.validity_margin_m);

  const double lookahead_s = params_.command_lookahead_cycles * input.cycle_dt_s;

  PlanningOutput out;
  out.planned_from = start;
  out.command_omega_radps = headingCommand(from.heading_rad, from.yaw_rate_radps,
                                          input.target_heading_rad, input.angular,
                                          lookahead_s);

  // Escape and goal relocation, in our model. A point within the validity margin but not
  // inside (0 <= distance < margin) is moved the same way, without being reported.
  const bool start_inside = !free.box().contains(start.position_m) ||
                            input.obstacles.distance(start.position_m, 0.0) < 0.0;
  std::optional<Vec2> anchor = start.position_m;
  if (!free.valid(start.position_m)) anchor = nearestValidPoint(start.position_m, free);
  const bool escaping = anchor && *anchor != start.position_m;
  out.start_escaped = start_inside && escaping;

  const bool goal_inside = !free.box().contains(input.target_position_m) ||
                           input.obstacles.distance(input.target_position_m, 0.0) < 0.0;
  std::optional<Vec2> goal = input.target_position_m;
  if (!free.valid(input.target_position_m)) goal = nearestValidPoint(input.target_position_m, free);
  out.goal_moved = goal_inside;
  // A goal velocity above the limit could never be reached; keep its direction.
  Vec2 goal_velocity = input.target_velocity_mps;
  if (goal_velocity.norm() > input.limits.vmax_mps) {
    goal_velocity *= input.limits.vmax_mps / goal_velocity.norm();
  }

  std::optional<TimedPlan> chosen;
  std::vector<Vec2> chosen_waypoints;
  bool fresh = true;
  if (anchor && goal) {
    const FreeSpace planning(input.obstacles, free.box(), params_.validity_margin_m,
                             params_.planning_clearance_m, {*anchor, *goal});
    auto waypointsWithEscape = [&](std::vector<Vec2> w) {
      if (escaping) w.insert(w.begin(), *anchor);
      return w;
    };
    auto timed = [&](const std::vector<Vec2>& w) {
      return timeParameterise(start, waypointsWithEscape(w), goal_velocity, escaping, input,
                              params_);
    };

    // 1. The stored path, if it still holds.
    if (auto reuse = reusableWaypoints(free, planning, *anchor, *goal, input.target_position_m)) {
      TimedPlan plan = timed(*reuse);
      if (!plan.collides) {
        chosen = std::move(plan);
        chosen_waypoints = *reuse;
        fresh = false;
        ++stats_.reused_cycles;
      }
    }

    // 2. A fresh path: the straight line if free now, otherwise OMPL.
    std::optional<TimedPlan> best_effort;
    std::vector<Vec2> best_effort_waypoints;
    if (!chosen) {
      std::vector<Vec2> waypoints;
      if (planning.segmentValid(*anchor, *goal)) {
        ++stats_.straight_line_plans;
        waypoints = {*goal};
      } else {
        GeometricResult r = callOmpl(planning, *anchor, *goal);
        // A gap narrower than twice the clearance is closed to the first call; try again
        // with the margin alone before giving up.
        if (!r.found && params_.planning_clearance_m > params_.validity_margin_m) {
          r = callOmpl(free, *anchor, *goal);
        }
        if (r.found) waypoints = std::move(r.waypoints_m);
      }
      if (!waypoints.empty()) {
        TimedPlan plan = timed(waypoints);
        if (!plan.collides) {
          chosen = std::move(plan);
          chosen_waypoints = waypoints;
        } else {
          best_effort = std::move(plan);
          best_effort_waypoints = waypoints;
        }
      }
    }

    // 3. It collides in time with a moving robot: plan around where the robots will be.
    if (!chosen && params_.sweep_horizon_s > 0.0 && (!input.obstacles.movingCircles().empty() ||
                                                 !input.obstacles.plannedCircles().empty())) {
      const ObstacleSet swept =
          sweptObstacles(input.obstacles, params_.sweep_horizon_s, params_.sweep_dt_s);
      const FreeSpace swept_free(swept, free.box(), params_.validity_margin_m,
                                 params_.planning_clearance_m, {*anchor, *goal});
      if (swept_free.valid(*anchor) && swept_free.valid(*goal)) {
        ++stats_.swept_replans;
        GeometricResult r = swept_free.segmentValid(*anchor, *goal)
                                ? GeometricResult{true, false, {*goal}}
                                : callOmpl(swept_free, *anchor, *goal);
        if (r.found) {
          TimedPlan plan = timed(r.waypoints_m);
          if (!plan.collides) {
            chosen = std::move(plan);
            chosen_waypoints = r.waypoints_m;
          }
        }
      }
    }

    // 4. Free now but predicted to collide: drive it anyway and replan next cycle.
    if (!chosen && best_effort) {
      ++stats_.unchecked_plans;
      chosen = std::move(best_effort);
      chosen_waypoints = best_effort_waypoints;
    }
  }

  if (!chosen) {
    // No path at all (enclosed goal, or the budget ran out): brake to a stop where we are
    // heading, and try again next cycle. The time estimate is then the obstacle-free
    // bang-bang time, a lower bound.
    stored_ = StoredPlan();
    const double speed = start.velocity_mps.norm();
    const Vec2 stop = start.position_m +
                      start.velocity_mps * (speed / (2.0 * input.limits.brake_mps2));
    TrajectoryPath brake(start);
    brake.appendTo({stop, Vec2::Zero()}, input.limits);
    out.samples = sampleTrajectory(brake, params_.sample_dt_s);
    out.command_velocity_mps = brake.velocity(lookahead_s);
    out.reference_position_m = start.position_m;
    out.reference_velocity_mps = start.velocity_mps;
    out.estimated_time_to_goal_s =
        BangBang2D(start, {goal.value_or(input.target_position_m), goal_velocity}, input.limits)
            .duration();
    return out;
  }

  if (fresh) {
    stored_.valid = true;
    // The replan threshold is measured from the target planned to, so a slow drift still
    // triggers a replan once it adds up.
    stored_.target_m = input.target_position_m;
  }
  stored_.waypoints_m = chosen_waypoints;

  const TrajectoryPath& path = chosen->path;
  out.samples = sampleTrajectory(path, params_.sample_dt_s);
  // The robot's controller ramps toward the command, so the plan's velocity some cycles
  // ahead (docs/strategies.md, "Commands one cycle ahead"); at t = 0 it would never speed up.
  out.command_velocity_mps = path.velocity(lookahead_s);
  // The plan at t = 0, as for every strategy: the path is re-timed from the current state
  // each cycle, so this is that state.
  const TrajectoryPoint reference = path.at(0.0);
  out.reference_position_m = reference.position_m;
  out.reference_velocity_mps = reference.velocity_mps;
  out.estimated_time_to_goal_s = path.duration();
  return out;
}

}  // namespace

std::unique_ptr<NavigationStrategy> makeOmplStrategy(const YAML::Node& params,
                                                     std::uint64_t seed) {
  OmplStrategyParams parsed = parseOmplParams(params);
  configureOmplOnce(seed);
  return std::make_unique<OmplStrategy>(std::move(parsed), seed);
}

std::string omplDefaultsYaml() {
  const OmplStrategyParams defaults;
  return "planner: " + defaults.planner + "  # rrtconnect or rrtstar\n" + paramsYaml(defaults);
}

void OmplStrategyParams::validate(const std::string& strategy) const {
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("strategy '" + strategy + "': " + what);
  };
  require(planner == "rrtconnect" || planner == "rrtstar",
          "parameter 'planner' must be rrtconnect or rrtstar, got '" + planner + "'");
  require(max_iterations >= 0, "parameter 'max_iterations' must be >= 0");
  require(time_budget_s >= 0.0, "parameter 'time_budget_s' must be >= 0");
  require(range_m >= 0.0, "parameter 'range_m' must be >= 0");
  require(validity_margin_m > 0.0, "parameter 'validity_margin_m' must be > 0");
  require(planning_clearance_m >= validity_margin_m,
          "parameter 'planning_clearance_m' must be >= validity_margin_m");
  require(simplify_rounds >= 0, "parameter 'simplify_rounds' must be >= 0");
  require(replan_target_threshold_m >= 0.0, "parameter 'replan_target_threshold_m' must be >= 0");
  require(corner_speed_factor >= 0.0 && corner_speed_factor <= 1.0,
          "parameter 'corner_speed_factor' must be in [0, 1]");
  require(sample_dt_s > 0.0, "parameter 'sample_dt_s' must be > 0");
  require(command_lookahead_cycles >= 1, "parameter 'command_lookahead_cycles' must be >= 1");
  require(predict_delay_s >= 0.0 && predict_delay_s <= 1.0,
          "parameter 'predict_delay_s' must be in [0, 1] s");
  require(check_dt_s > 0.0, "parameter 'check_dt_s' must be > 0");
  require(sweep_horizon_s >= 0.0, "parameter 'sweep_horizon_s' must be >= 0");
  require(sweep_dt_s > 0.0, "parameter 'sweep_dt_s' must be > 0");
}

OmplStrategyStats omplStrategyStats(const NavigationStrategy& strategy) {
  const auto* ompl = dynamic_cast<const OmplStrategy*>(&strategy);
  if (ompl == nullptr) {
    throw std::invalid_argument("omplStrategyStats: strategy '" + strategy.name() +
                                "' is not an OMPL strategy");
  }
  return ompl->stats();
}

}  // namespace navbench::planner
