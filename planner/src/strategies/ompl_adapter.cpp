// The thin OMPL adapter (ompl_adapter.hpp): the only file that includes OMPL.
#include "navbench/planner/ompl_adapter.hpp"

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

#include <memory>
#include <mutex>
#include <utility>

#include "navbench/planner/path_shortcut.hpp"

namespace navbench::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// Iteration budgets when max_iterations is 0: about 2 ms per call each in the worst cases
// measured (docs/strategies.md, "OMPL").
constexpr int kDefaultRrtConnectIterations = 1000;
constexpr int kDefaultRrtStarIterations = 200;
// Shortcut attempts per simplifier round: OMPL's default (the number of states) is a handful
// here.
constexpr unsigned int kShortcutAttempts = 64;

std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

Vec2 toVec(const ob::State* state) {
  const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  return {s->values[0], s->values[1]};
}

// Our collision model behind OMPL's two validity interfaces.
class ModelValidityChecker : public ob::StateValidityChecker {
 public:
  ModelValidityChecker(const ob::SpaceInformationPtr& si, const ClearanceSpace& space)
      : ob::StateValidityChecker(si), space_(space) {}
  bool isValid(const ob::State* state) const override { return space_.valid(toVec(state)); }
  double clearance(const ob::State* state) const override { return space_.distance(toVec(state)); }

 private:
  const ClearanceSpace& space_;
};

class ModelMotionValidator : public ob::MotionValidator {
 public:
  ModelMotionValidator(const ob::SpaceInformationPtr& si, const ClearanceSpace& space)
      : ob::MotionValidator(si), space_(space) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = space_.segmentValid(toVec(s1), toVec(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const double fraction = space_.validFraction(toVec(s1), toVec(s2));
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
  const ClearanceSpace& space_;
};

// Locally seeded random sources: subclasses that reach OMPL's protected member RNGs.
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

// The plane bounded by the planning box, our validity model, and the seeded sampler.
ob::SpaceInformationPtr spaceInformation(const ClearanceSpace& space, std::uint_fast32_t seed) {
  auto plane = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, space.box().lo_m.x());
  bounds.setHigh(0, space.box().hi_m.x());
  bounds.setLow(1, space.box().lo_m.y());
  bounds.setHigh(1, space.box().hi_m.y());
  plane->setBounds(bounds);
  plane->setStateSamplerAllocator([seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(plane);
  si->setStateValidityChecker(std::make_shared<ModelValidityChecker>(si, space));
  si->setMotionValidator(std::make_shared<ModelMotionValidator>(si, space));
  si->setup();
  return si;
}

ob::PlannerPtr makePlanner(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
                           const OmplSolveParams& params, std::uint_fast32_t seed) {
  ob::PlannerPtr planner;
  if (params.planner == OmplPlanner::kRrtStar) {
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    auto rrt = std::make_shared<SeededRrtStar>(si, seed);
    if (params.range_m > 0.0) rrt->setRange(params.range_m);
    planner = rrt;
  } else {
    auto rrt = std::make_shared<SeededRrtConnect>(si, seed);
    if (params.range_m > 0.0) rrt->setRange(params.range_m);
    planner = rrt;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  return planner;
}

// Simplified by OMPL, then our deterministic finish; start and goal pinned exactly.
std::vector<Vec2> simplified(og::PathGeometric path, const ob::SpaceInformationPtr& si,
                             const ClearanceSpace& space, const Vec2& start_m, const Vec2& goal_m,
                             int rounds, std::uint_fast32_t seed) {
  SeededSimplifier simplifier(si, seed);
  for (int pass = 0; pass < rounds; ++pass) {
    // Range ratio 1: connections may be tried between any two states of the path.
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
  return shortcutPath(points, space);
}

}  // namespace

std::uint32_t omplSeed(std::uint64_t seed, std::uint64_t call, std::uint64_t stream) {
  const std::uint64_t mixed = splitMix64(splitMix64(seed ^ splitMix64(call)) + stream);
  return static_cast<std::uint32_t>(mixed & 0xFFFFFFFFULL);
}

void configureOmplOnce(std::uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    // Before setSeed, so even its "already started" complaint stays off stderr.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(splitMix64(seed) % 2147483646ULL) + 1U);
  });
}

GeometricPath solveWithOmpl(const ClearanceSpace& space, const Vec2& start_m, const Vec2& goal_m,
                            const OmplSolveParams& params, std::uint64_t seed, std::uint64_t call,
                            const MonotonicClock& clock) {
  const ob::SpaceInformationPtr si = spaceInformation(space, omplSeed(seed, call, 1));
  ob::ScopedState<ob::RealVectorStateSpace> start(si->getStateSpace()), goal(si->getStateSpace());
  start[0] = start_m.x();
  start[1] = start_m.y();
  goal[0] = goal_m.x();
  goal[1] = goal_m.y();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);
  const ob::PlannerPtr planner = makePlanner(si, pdef, params, omplSeed(seed, call, 3));

  // The iteration count is the budget; the clock is only read as a safety cap. RRT* keeps
  // improving until the budget ends and costs more per iteration, hence its lower default.
  const int max_iterations = params.max_iterations > 0 ? params.max_iterations
                             : params.planner == OmplPlanner::kRrtStar
                                 ? kDefaultRrtStarIterations
                                 : kDefaultRrtConnectIterations;
  const bool capped_by_clock = clock && params.time_budget_s > 0.0;
  const double deadline_s = capped_by_clock ? clock() + params.time_budget_s : 0.0;
  GeometricPath result;
  int evaluations = 0;
  const ob::PlannerTerminationCondition ptc([&]() {
    if (++evaluations > max_iterations) return true;
    if (capped_by_clock && clock() >= deadline_s) {
      result.wall_clock_capped = true;
      return true;
    }
    return false;
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) return result;

  const og::PathGeometric& solution = *pdef->getSolutionPath()->as<og::PathGeometric>();
  const std::vector<Vec2> points = simplified(solution, si, space, start_m, goal_m,
                                              params.simplify_rounds, omplSeed(seed, call, 2));
  result.waypoints_m.assign(points.begin() + 1, points.end());
  result.found = !result.waypoints_m.empty();
  return result;
}

}  // namespace navbench::planner
