// Lockstep speed of the simulator: one world frame plus one sensor frame per iteration,
// with every robot driven by changing commands. "rtf" is simulated seconds per wall
// second; the 100x target for 6v6 is rtf >= 100.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "navbench/sim/vision.hpp"
#include "navbench/sim/world.hpp"

namespace navbench::sim {
namespace {

struct Scenario {
  World world;
  VisionModel vision;
  std::vector<RobotKey> keys;
  std::vector<Vec2> waypoints;
  std::mt19937_64 rng{2024};

  Scenario(const WorldConfig& config, int per_team)
      : world(config), vision(realismPreset("realistic"), config.seed) {
    for (int i = 0; i < 2 * per_team; ++i) {
      const RobotKey key{i < per_team ? Team::kBlue : Team::kYellow, i % per_team};
      const double side = key.team == Team::kBlue ? -1.0 : 1.0;
      const Vec2 start(side * (0.5 + 0.35 * key.id), 0.25 * (key.id % 3) - 0.25);
      world.placeRobot(key, start, side > 0 ? M_PI : 0.0);
      keys.push_back(key);
      waypoints.push_back(start);
    }
    world.placeBall(Vec2::Zero(), Vec2(2.0, 1.0));
  }

  // A proportional chase of random waypoints that change every second or so, with
  // occasional kicks: crossing paths make the robots meet and the ball get hit.
  void command() {
    const FieldGeometry& f = world.config().field;
    std::uniform_real_distribution<double> x(-f.halfLength(), f.halfLength());
    std::uniform_real_distribution<double> y(-f.halfWidth(), f.halfWidth());
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const WorldState s = world.state();
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const RobotState& r = s.robots[i];
      if (u(rng) < 1.0 / 60.0) waypoints[i] = Vec2(x(rng), y(rng));
      RobotCommand c;
      c.robot = keys[i];
      c.velocity_mps = 2.0 * (waypoints[i] - r.position_m);
      c.omega_radps = 3.0 * std::sin(s.time_s + static_cast<double>(i));
      c.kick_speed_mps = u(rng) < 0.05 ? 6.0 : 0.0;
      world.submitCommand(c);
    }
  }
};

void BM_StepFrame(benchmark::State& state, int per_team) {
  WorldConfig config;
  if (per_team > 6) config.field = FieldGeometry::divisionA();
  Scenario scenario(config, per_team);
  std::int64_t frames = 0;
  std::int64_t detections = 0;
  const auto wall_start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    scenario.command();
    scenario.world.stepFrame();
    const auto frame = scenario.vision.observe(scenario.world.state());
    if (frame) detections += static_cast<std::int64_t>(frame->robots.size());
    ++frames;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  benchmark::DoNotOptimize(detections);
  const double sim_s = static_cast<double>(frames) * scenario.world.frameDurationSeconds();
  // Wall time, not CPU time: lockstep experiments wait on the wall clock. Measured here
  // rather than with UseRealTime() so the benchmark names stay BM_StepFrame/6v6.
  state.counters["rtf"] = sim_s / wall_s;
  state.counters["us_per_frame"] = 1e6 * wall_s / static_cast<double>(frames);
}

}  // namespace
}  // namespace navbench::sim

int main(int argc, char** argv) {
  for (const int per_team : {6, 11}) {
    const std::string n = std::to_string(per_team);
    const std::string name = "BM_StepFrame/" + n + "v" + n;
    benchmark::RegisterBenchmark(name.c_str(), navbench::sim::BM_StepFrame, per_team)
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
