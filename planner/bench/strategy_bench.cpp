// Per-cycle planning time of every registered strategy (issue 3, section 5):
//   StrategyCycle/<name>/1robot   one robot among 11 moving robots and both defense areas
//   StrategyCycle/<name>/6robots  six robots of one team planned in the same cycle
// The robots really move: each cycle the obstacles advance and bounce inside the field, the
// planned robot follows its own command (the accel-limited actuator model), and it gets a new
// random goal on arrival, so warm-started samplers see what they see in a game.
//
// Only the plan() calls are timed (manual time). Counters: median_ms and p99_ms per cycle
// (per robot for 6robots; cycle_median_ms is all six), from every cycle of the final run;
// cpu_median_ms and cpu_p99_ms are the same from the thread's CPU clock.
// Run: navbench_planner_bench --benchmark_filter=StrategyCycle --benchmark_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "navbench/planner/state_predictor.hpp"
#include "navbench/planner/strategy_registry.hpp"

namespace navbench::planner {
namespace {

// The wall clock the node gives the strategies (OMPL's safety cap), as in a real run.
double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr double kDt = 1.0 / 60.0;
constexpr double kRadius = 0.09;
const MotionLimits kLimits{3.0, 3.0, 3.0};

struct Mover {
  Vec2 p;
  Vec2 v;
};

class Scene {
 public:
  Scene(int planned, std::uint64_t seed) : rng_(seed) {
    std::uniform_real_distribution<double> vel(-1.5, 1.5);
    for (int k = 0; k < 11; ++k) others_.push_back({freePoint(), Vec2(vel(rng_), vel(rng_))});
    for (int r = 0; r < planned; ++r) {
      RobotState s;
      s.position_m = freePoint();
      robots_.push_back(s);
      goals_.push_back(freePoint());
      commands_.emplace_back();
      plans_.emplace_back();
    }
  }

  int robots() const { return static_cast<int>(robots_.size()); }

  PlanningInput input(int r) const {
    PlanningInput in;
    in.now_s = now_s_;
    in.cycle_dt_s = kDt;
    in.robot = {Team::kBlue, r};
    in.vision = robots_[r];
    in.filtered = robots_[r];
    in.recent_commands = commands_[r];
    in.target_position_m = goals_[r];
    in.target_heading_rad = 0.5 * r;
    in.limits = kLimits;
    in.obstacles = ObstacleSet(kRadius);
    for (const Mover& m : others_) in.obstacles.add(MovingCircle{m.p, m.v, kRadius, 0.8});
    // Teammates follow their last plans, as the node predicts them (static before their
    // first plan).
    for (int o = 0; o < robots(); ++o) {
      if (o == r) continue;
      if (plans_[o].empty()) {
        in.obstacles.add(StaticCircle{robots_[o].position_m, kRadius});
      } else {
        in.obstacles.add(PlannedCircle{plans_[o], kRadius});
      }
    }
    in.obstacles.add(StaticRectangle{Vec2(-4.5, -1.0), Vec2(-3.5, 1.0)});
    in.obstacles.add(StaticRectangle{Vec2(3.5, -1.0), Vec2(4.5, 1.0)});
    return in;
  }

  void apply(int r, const PlanningOutput& out) {
    plans_[r] = out.samples;
    auto& c = commands_[r];
    c.push_back({now_s_, out.command_velocity_mps, out.command_omega_radps});
    while (c.front().t_s < now_s_ - 0.3) c.pop_front();
    robots_[r] = applyCommand(robots_[r], out.command_velocity_mps, out.command_omega_radps, kDt,
                              {kLimits, AngularLimits{}});
    if ((robots_[r].position_m - goals_[r]).norm() < 0.05 || ++cycles_on_goal_ > 600) {
      goals_[r] = freePoint();
      cycles_on_goal_ = 0;
    }
  }

  void advance() {
    for (Mover& m : others_) {
      m.p += m.v * kDt;
      if (std::abs(m.p.x()) > 4.3) m.v.x() = -m.v.x();
      if (std::abs(m.p.y()) > 2.8) m.v.y() = -m.v.y();
    }
    now_s_ += kDt;
  }

 private:
  Vec2 freePoint() {
    std::uniform_real_distribution<double> px(-3.3, 3.3), py(-2.8, 2.8);
    return {px(rng_), py(rng_)};
  }

  std::mt19937_64 rng_;
  std::vector<Mover> others_;
  std::vector<RobotState> robots_;
  std::vector<Vec2> goals_;
  std::vector<std::deque<SentCommand>> commands_;
  std::vector<std::vector<TrajectoryPoint>> plans_;
  double now_s_ = 0.0;
  int cycles_on_goal_ = 0;
};

// CPU time of this thread: on a shared 2-core machine the wall clock also counts the
// time other processes held the core, which is the machine's noise, not the planner's cost.
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

void strategyCycle(benchmark::State& state, const std::string& name, int planned) {
  Scene scene(planned, 2024);
  std::vector<std::unique_ptr<NavigationStrategy>> strategies;
  for (int r = 0; r < planned; ++r) {
    strategies.push_back(
        makeStrategy(name, params::Node{}, 100 + static_cast<std::uint64_t>(r), steadySeconds));
  }
  std::vector<double> per_robot_ms;
  std::vector<double> per_robot_cpu_ms;
  std::vector<double> per_cycle_ms;
  std::vector<PlanningInput> inputs(static_cast<std::size_t>(planned));
  std::vector<PlanningOutput> outputs(static_cast<std::size_t>(planned));
  for (auto _ : state) {
    for (int r = 0; r < planned; ++r) inputs[r] = scene.input(r);
    double cycle_s = 0.0;
    for (int r = 0; r < planned; ++r) {
      const double c0 = threadCpuSeconds();
      const auto t0 = std::chrono::steady_clock::now();
      outputs[r] = strategies[r]->plan(inputs[r]);
      const auto t1 = std::chrono::steady_clock::now();
      const double c1 = threadCpuSeconds();
      const double s = std::chrono::duration<double>(t1 - t0).count();
      per_robot_ms.push_back(1e3 * s);
      per_robot_cpu_ms.push_back(1e3 * (c1 - c0));
      cycle_s += s;
    }
    per_cycle_ms.push_back(1e3 * cycle_s);
    state.SetIterationTime(cycle_s);
    for (int r = 0; r < planned; ++r) scene.apply(r, outputs[r]);
    scene.advance();
  }
  state.counters["median_ms"] = quantile(per_robot_ms, 0.5);
  state.counters["p99_ms"] = quantile(per_robot_ms, 0.99);
  state.counters["cpu_median_ms"] = quantile(per_robot_cpu_ms, 0.5);
  state.counters["cpu_p99_ms"] = quantile(per_robot_cpu_ms, 0.99);
  state.counters["max_ms"] = quantile(per_robot_ms, 1.0);
  state.counters["cycle_median_ms"] = quantile(per_cycle_ms, 0.5);
  state.counters["cycle_p99_ms"] = quantile(per_cycle_ms, 0.99);
}

const bool kRegistered = [] {
  for (const std::string& name : strategyNames()) {
    for (const int planned : {1, 6}) {
      const std::string label = "StrategyCycle/" + name + "/" + std::to_string(planned) +
                                (planned == 1 ? "robot" : "robots");
      benchmark::RegisterBenchmark(label.c_str(), strategyCycle, name, planned)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}();

}  // namespace
}  // namespace navbench::planner
