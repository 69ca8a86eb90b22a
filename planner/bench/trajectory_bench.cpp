// Hot paths of the planner library: one 1D time, one 2D synchronisation, one visibility
// graph plan among 11 robots plus both defense areas.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "navbench/planner/bang_bang_1d.hpp"
#include "navbench/planner/bang_bang_2d.hpp"
#include "navbench/planner/collision_checker.hpp"
#include "navbench/planner/visibility_graph.hpp"

namespace navbench::planner {
namespace {

const MotionLimits kLimits{3.0, 3.0, 6.0};

// Fixed, seeded inputs cycled through so the branch predictor cannot learn one case.
struct Cases1D {
  std::vector<double> s1, v0, v1;
  Cases1D() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> pos(-5.0, 5.0), vel(-3.0, 3.0);
    for (int i = 0; i < 1024; ++i) {
      s1.push_back(pos(rng));
      v0.push_back(vel(rng));
      v1.push_back(i % 2 == 0 ? 0.0 : vel(rng));
    }
  }
};

void BM_BangBang1D(benchmark::State& state) {
  static const Cases1D cases;
  std::size_t i = 0;
  for (auto _ : state) {
    const BangBang1D p(0.0, cases.v0[i], cases.s1[i], cases.v1[i], kLimits);
    benchmark::DoNotOptimize(p.duration());
    i = (i + 1) & 1023;
  }
}
BENCHMARK(BM_BangBang1D);

void BM_BangBang2DSync(benchmark::State& state) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> pos(-4.5, 4.5), vel(-3.0, 3.0);
  std::vector<std::pair<State2D, State2D>> cases;
  for (int i = 0; i < 256; ++i) {
    cases.push_back({{Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng))},
                     {Vec2(pos(rng), pos(rng)), Vec2::Zero()}});
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const BangBang2D traj(cases[i].first, cases[i].second, kLimits);
    benchmark::DoNotOptimize(traj.duration());
    i = (i + 1) & 255;
  }
}
BENCHMARK(BM_BangBang2DSync);

ObstacleSet elevenRobots(std::mt19937& rng) {
  std::uniform_real_distribution<double> px(-3.5, 3.5), py(-2.8, 2.8), vel(-1.5, 1.5);
  ObstacleSet set(0.09);
  for (int k = 0; k < 11; ++k) {
    set.add(MovingCircle{Vec2(px(rng), py(rng)), Vec2(vel(rng), vel(rng)), 0.09, 0.8});
  }
  set.add(StaticRectangle{Vec2(-4.5, -1.0), Vec2(-3.5, 1.0)});
  set.add(StaticRectangle{Vec2(3.5, -1.0), Vec2(4.5, 1.0)});
  return set;
}

void BM_VisibilityGraphPlan(benchmark::State& state) {
  std::mt19937 rng(3);
  std::vector<ObstacleSet> worlds;
  for (int i = 0; i < 64; ++i) worlds.push_back(elevenRobots(rng));
  std::size_t i = 0;
  for (auto _ : state) {
    // Polygon construction is part of a VG cycle, so it is timed too.
    const auto polygons = obstaclePolygons(worlds[i], 0.0);
    const auto path = planVisibilityPath(Vec2(-4.0, -2.5), Vec2(4.0, 2.5), polygons);
    benchmark::DoNotOptimize(path.length_m);
    i = (i + 1) & 63;
  }
}
BENCHMARK(BM_VisibilityGraphPlan);

void BM_CollisionCheck(benchmark::State& state) {
  std::mt19937 rng(4);
  const ObstacleSet world = elevenRobots(rng);
  const BangBang2D traj({Vec2(-4.0, -2.5), Vec2::Zero()}, {Vec2(4.0, 2.5), Vec2::Zero()}, kLimits);
  const CollisionCheckParams params{0.025, 0.0, false};
  for (auto _ : state) {
    benchmark::DoNotOptimize(checkTrajectory(traj, world, params).min_clearance_m);
  }
}
BENCHMARK(BM_CollisionCheck);

}  // namespace
}  // namespace navbench::planner

BENCHMARK_MAIN();
