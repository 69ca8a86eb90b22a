// The "ompl" strategy per planning cycle: a fresh plan where the straight line is blocked
// (one OMPL call: solve, simplify, time-parameterise, check), a fresh plan where it is free
// (no OMPL call), and a cycle that reuses the stored path. Each also reports the median and
// p99 of its iterations (counters median_us, p99_us), since OMPL's times are skewed.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "navbench/planner/strategies/ompl_strategy.hpp"

namespace navbench::planner {
namespace {

// The wall clock the node gives the strategies (OMPL's safety cap), as in a real run.
double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Robots every 0.15 m on x = 0 for |y| <= 1.5, merged into a wall by inflation, plus both
// defense areas and eleven random robots elsewhere: the line (-2, 0) -> (2, 0) is blocked.
ObstacleSet blockedWorld(std::mt19937& rng) {
  ObstacleSet set(0.09);
  for (int k = -10; k <= 10; ++k) set.add(StaticCircle{Vec2(0.0, 0.15 * k), 0.09});
  std::uniform_real_distribution<double> px(-3.5, 3.5), py(-2.8, 2.8);
  for (int k = 0; k < 11; ++k) {
    Vec2 c(px(rng), py(rng));
    // Keep start and goal free.
    if ((c - Vec2(-2, 0)).norm() < 0.4 || (c - Vec2(2, 0)).norm() < 0.4) c.y() += 1.0;
    set.add(StaticCircle{c, 0.09});
  }
  set.add(StaticRectangle{Vec2(-4.5, -1.0), Vec2(-3.5, 1.0)});
  set.add(StaticRectangle{Vec2(3.5, -1.0), Vec2(4.5, 1.0)});
  return set;
}

PlanningInput inputFor(const ObstacleSet& obstacles, const Vec2& start, const Vec2& goal) {
  PlanningInput in;
  in.vision.position_m = in.filtered.position_m = start;
  in.target_position_m = goal;
  in.obstacles = obstacles;
  in.field = FieldGeometry::divisionB();
  return in;
}

void reportQuantiles(benchmark::State& state, std::vector<double>& us) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
}

template <class F>
void timed(benchmark::State& state, F&& cycle) {
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    cycle();
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  reportQuantiles(state, us);
}

void BM_OmplBlockedFreshPlan(benchmark::State& state) {
  std::mt19937 rng(1);
  std::vector<PlanningInput> inputs;
  for (int i = 0; i < 32; ++i) inputs.push_back(inputFor(blockedWorld(rng), {-2, 0}, {2, 0}));
  std::uint64_t seed = 0;
  timed(state, [&] {
    // A new instance has no stored path, so every iteration plans with OMPL.
    auto strategy = std::make_unique<OmplStrategy>(OmplStrategyParams{}, ++seed, steadySeconds);
    benchmark::DoNotOptimize(strategy->plan(inputs[seed & 31]).estimated_time_to_goal_s);
  });
}
BENCHMARK(BM_OmplBlockedFreshPlan);

void BM_OmplFreeFreshPlan(benchmark::State& state) {
  // The wall and both defense areas, start and goal on the same side: the line is free.
  ObstacleSet wall(0.09);
  for (int k = -10; k <= 10; ++k) wall.add(StaticCircle{Vec2(0.0, 0.15 * k), 0.09});
  wall.add(StaticRectangle{Vec2(-4.5, -1.0), Vec2(-3.5, 1.0)});
  wall.add(StaticRectangle{Vec2(3.5, -1.0), Vec2(4.5, 1.0)});
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> px(-3.2, -0.5), py(-2.5, 2.5);
  std::vector<PlanningInput> inputs;
  for (int i = 0; i < 32; ++i) inputs.push_back(inputFor(wall, {-2, -1}, {px(rng), py(rng)}));
  std::uint64_t seed = 0;
  timed(state, [&] {
    auto strategy = std::make_unique<OmplStrategy>(OmplStrategyParams{}, ++seed, steadySeconds);
    benchmark::DoNotOptimize(strategy->plan(inputs[seed & 31]).estimated_time_to_goal_s);
  });
}
BENCHMARK(BM_OmplFreeFreshPlan);

void BM_OmplBlockedReusedCycle(benchmark::State& state) {
  std::mt19937 rng(3);
  const PlanningInput in = inputFor(blockedWorld(rng), {-2, 0}, {2, 0});
  auto strategy = std::make_unique<OmplStrategy>(OmplStrategyParams{}, 1, steadySeconds);
  strategy->plan(in);  // plans once; every timed cycle re-checks and re-times that path
  timed(state, [&] { benchmark::DoNotOptimize(strategy->plan(in).estimated_time_to_goal_s); });
}
BENCHMARK(BM_OmplBlockedReusedCycle);

}  // namespace
}  // namespace navbench::planner
