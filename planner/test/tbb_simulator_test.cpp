// The TBB family in closed loop on the real simulator (ODE, force controller, actuation
// delay, vision latency): what the state source and the navigator change (docs/strategies.md,
// "TBB and the delay", "TBB's delay margin").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <optional>
#include <string>

#include "navbench/planner/strategy_registry.hpp"
#include "navbench/sim/vision.hpp"
#include "navbench/sim/world.hpp"

namespace navbench::planner {
namespace {

params::Node yaml(const std::string& text) { return params::parseYaml(text, "test"); }

// Closed loop on the real simulator (ODE, force controller, 30 ms actuation delay, 35 ms
// vision latency, no noise). The robot drives 2.5 m to rest. The thesis's finding, much
// amplified here: TBB plans from the stale vision state and commands the planned velocity
// one cycle ahead of it. The robot's controller ramps from its *true* velocity toward that
// command, which is only a*dt above the velocity seen 68 ms ago, so the robot speeds up and
// brakes at about a/6 and overshoots by metres (it has not settled after 20 s). TBBES, with
// the delay matched to this simulator (0.035 + 2/60 s), plans from where the robot will be
// and stops on the goal; TBBES-FB likewise.
struct SimRun {
  double overshoot_m = 0.0;
  double final_error_m = 0.0;
  double final_speed_mps = 0.0;
};

SimRun driveInSimulator(const std::string& strategy_name, const params::Node& params,
                        int frames = 300) {
  sim::WorldConfig config;
  sim::World world(config);
  sim::VisionModel vision(sim::realismPreset("none"), 3);
  const RobotKey robot{Team::kBlue, 0};
  world.placeRobot(robot, Vec2(-1.25, 0.0), 0.0);
  auto strategy = makeStrategy(strategy_name, params, 1);
  const Vec2 goal(1.25, 0.0);
  std::deque<SentCommand> commands;
  std::optional<sim::RobotDetection> previous;
  SimRun run;
  const double dt = world.frameDurationSeconds();
  for (int k = 0; k < frames; ++k) {
    const double t = world.timeSeconds();
    const sim::WorldState truth = world.state();
    run.overshoot_m = std::max(run.overshoot_m, truth.robots.at(0).position_m.x() - goal.x());
    const auto frame = vision.observe(truth);
    if (frame && !frame->robots.empty()) {
      const sim::RobotDetection d = frame->robots.front();
      if (previous) {
        PlanningInput in;
        in.now_s = t;
        in.cycle_dt_s = dt;
        in.vision.position_m = d.position_m;
        in.vision.heading_rad = d.theta_rad;
        in.vision.velocity_mps = (d.position_m - previous->position_m) / dt;
        in.filtered = in.vision;
        in.recent_commands = commands;
        in.target_position_m = goal;
        in.obstacles = ObstacleSet(0.09);
        const PlanningOutput out = strategy->plan(in);
        if (std::getenv("NAVBENCH_TRACE")) {
          std::printf("%s t=%.3f true x=%.3f vx=%.3f vis x=%.3f vx=%.3f cmd=%.3f,%.3f T=%.3f\n",
                      strategy_name.c_str(), t, truth.robots.at(0).position_m.x(),
                      truth.robots.at(0).velocity_mps.x(), in.vision.position_m.x(),
                      in.vision.velocity_mps.x(), out.command_velocity_mps.x(),
                      out.command_velocity_mps.y(), out.estimated_time_to_goal_s);
        }
        sim::RobotCommand c;
        c.robot = robot;
        c.velocity_mps = out.command_velocity_mps;
        c.omega_radps = out.command_omega_radps;
        world.submitCommand(c);
        commands.push_back({t, out.command_velocity_mps, out.command_omega_radps});
        while (commands.front().t_s < t - 0.3) commands.pop_front();
      }
      previous = d;
    }
    world.stepFrame();
  }
  const sim::RobotState end = world.state().robots.at(0);
  run.final_error_m = (end.position_m - goal).norm();
  run.final_speed_mps = end.velocity_mps.norm();
  return run;
}

TEST(TbbStrategy, InTheSimulatorTheLookAheadMustCoverTheLoopDelay) {
  // The simulator's delay, 0.035 + 2 / 60 s, to full precision.
  char delay[64];
  std::snprintf(delay, sizeof delay, "delay_s: %.17g", 0.035 + 2.0 / 60.0);
  const params::Node matched = yaml(delay);
  const SimRun tbb = driveInSimulator("tbb", params::Node{});
  const SimRun tbbes = driveInSimulator("tbbes", matched);
  const SimRun fb = driveInSimulator("tbbes_fb", matched);
  // The thesis's 0.082 s over-predicts this simulator by 14 ms; it must still work.
  const SimRun tbbes_default = driveInSimulator("tbbes", params::Node{});
  const SimRun fb_default = driveInSimulator("tbbes_fb", params::Node{});
  std::printf("default delay: tbbes overshoot %.4f m error %.4f m, tbbes_fb %.4f m / %.4f m\n",
              tbbes_default.overshoot_m, tbbes_default.final_error_m, fb_default.overshoot_m,
              fb_default.final_error_m);
  std::printf(
      "overshoot: tbb %.4f m, tbbes %.4f m, tbbes_fb %.4f m; final error %.4f / %.4f / "
      "%.4f m\n",
      tbb.overshoot_m, tbbes.overshoot_m, fb.overshoot_m, tbb.final_error_m, tbbes.final_error_m,
      fb.final_error_m);
  for (const SimRun& r : {tbbes, fb, tbbes_default, fb_default}) {
    EXPECT_LT(r.final_error_m, 0.03);
    EXPECT_LT(r.final_speed_mps, 0.1);
    EXPECT_LT(r.overshoot_m, 0.1);
  }
  // Plain TBB (the vision state as the current one) with its command read one loop delay
  // plus a cycle ahead (6 cycles) settles without overshoot on this noise-free run...
  EXPECT_LT(tbb.final_error_m, 0.03);
  EXPECT_LT(tbb.overshoot_m, 0.02);
  // ...read only the vision latency ahead (4 cycles, its old default) it overshoots, and one
  // cycle ahead of the stale state it does not settle at all (docs/strategies.md, "TBB's
  // command time base").
  const SimRun four = driveInSimulator("tbb", yaml("command_lookahead_cycles: 4.0"));
  std::printf("tbb with 4 cycles: overshoot %.4f m, final error %.4f m\n", four.overshoot_m,
              four.final_error_m);
  EXPECT_GT(four.overshoot_m, 0.1);
  EXPECT_GT(driveInSimulator("tbb", yaml("command_lookahead_cycles: 1.0")).overshoot_m, 0.5);
}

// Closed loop on the simulator with the realistic vision (35 ms latency, 1.3 mm noise, 2 %
// missing detections) and its 30 ms actuation delay: plain TBB drives 3.9 m head-on at a
// target 3 cm outside the inflated defense area, the hardest case the delay margin has to
// keep reachable. Reports whether the robot's body ever touched the area and when it first
// met the node's Finish condition (0.03 m, 0.2 m/s).
struct AreaRun {
  double deepest_m = -1.0;   ///< largest signed distance of the body into the area, m
  double finished_s = -1.0;  ///< -1: never
};

AreaRun driveAtTheArea(const params::Node& params, std::uint64_t seed) {
  sim::World world{sim::WorldConfig{}};
  sim::VisionModel vision(sim::realismPreset("realistic"), seed);
  const RobotKey robot{Team::kBlue, 0};
  world.placeRobot(robot, Vec2(-0.5, 0.3), 0.0);
  const StaticRectangle area{Vec2(3.5, -1.0), Vec2(4.5, 1.0)};
  const Vec2 goal(3.5 - 0.09 - 0.03, 0.3);
  auto strategy = makeStrategy("tbb", params, 1);
  std::optional<sim::RobotDetection> previous;
  double previous_t = 0.0;
  AreaRun run;
  for (int k = 0; k < 720; ++k) {
    const double t = world.timeSeconds();
    const sim::RobotState truth = world.state().robots.at(0);
    run.deepest_m = std::max(run.deepest_m, 0.09 - area.distance(truth.position_m));
    if (run.finished_s < 0.0 && (truth.position_m - goal).norm() < 0.03 &&
        truth.velocity_mps.norm() < 0.2) {
      run.finished_s = t;
    }
    const auto frame = vision.observe(world.state());
    if (frame && !frame->robots.empty()) {
      const sim::RobotDetection d = frame->robots.front();
      if (previous) {
        PlanningInput in;
        in.now_s = t;
        in.cycle_dt_s = world.frameDurationSeconds();
        in.vision.position_m = d.position_m;
        in.vision.heading_rad = d.theta_rad;
        in.vision.velocity_mps = (d.position_m - previous->position_m) / (t - previous_t);
        in.filtered = in.vision;
        in.target_position_m = goal;
        in.obstacles = ObstacleSet(0.09);
        in.obstacles.add(area);
        const PlanningOutput out = strategy->plan(in);
        sim::RobotCommand c;
        c.robot = robot;
        c.velocity_mps = out.command_velocity_mps;
        c.omega_radps = out.command_omega_radps;
        world.submitCommand(c);
      }
      previous = d;
      previous_t = t;
    }
    world.stepFrame();
  }
  return run;
}

TEST(DelayMargin, InTheSimulatorTbbReachesATargetNextToTheAreaWithoutTouchingIt) {
  const params::Node off = yaml("delay_margin: false");
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const AreaRun with = driveAtTheArea(params::Node{}, seed);
    const AreaRun without = driveAtTheArea(off, seed);
    std::printf(
        "seed %llu: deepest %.3f m, finished at %.2f s; without the margin %.3f m, %.2f s\n",
        static_cast<unsigned long long>(seed), with.deepest_m, with.finished_s, without.deepest_m,
        without.finished_s);
    // With the margin it brakes early enough, never touches, and finishes in one approach.
    EXPECT_LT(with.deepest_m, 0.0) << seed;
    EXPECT_GT(with.finished_s, 0.0) << seed;
    EXPECT_LT(with.finished_s, 5.0) << seed;
    // Without it the late, weak braking carries the body well into the area.
    EXPECT_GT(without.deepest_m, 0.3) << seed;
  }
}

}  // namespace
}  // namespace navbench::planner
