#pragma once
// Shared by the OMPL tests: inputs, the robot wall, and a kinematic closed loop.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "navbench/common/params.hpp"
#include "navbench/planner/strategies/ompl_strategy.hpp"

namespace navbench::planner::ompl_test {

constexpr double kDt_s = 1.0 / 60.0;
constexpr double kRobotRadius_m = 0.09;

inline PlanningInput makeInput(const Vec2& start_m, const Vec2& target_m,
                               const ObstacleSet& obstacles) {
  PlanningInput in;
  in.cycle_dt_s = kDt_s;
  in.vision.position_m = start_m;
  in.filtered.position_m = start_m;
  in.target_position_m = target_m;
  in.limits = MotionLimits{3.0, 3.0, 3.0};
  in.obstacles = obstacles;
  in.field = FieldGeometry::divisionB();
  return in;
}

// Robots (r = 0.09) every 0.15 m along x = 0 from y = -1.5 to 1.5: inflated by our radius they
// overlap into one wall, so the straight line from x < 0 to x > 0 at |y| < 1.68 is blocked.
inline ObstacleSet robotWall() {
  ObstacleSet set(kRobotRadius_m);
  for (int k = -10; k <= 10; ++k) set.add(StaticCircle{Vec2(0.0, 0.15 * k), 0.09});
  return set;
}

// The strategy with the parameters of `text` (YAML) and `clock` (none by default: then only
// the iteration budget ends an OMPL call).
inline std::unique_ptr<OmplStrategy> ompl(const std::string& text, std::uint64_t seed,
                                          MonotonicClock clock = {}) {
  OmplStrategyParams p;
  params::read(p, params::parseYaml(text, "test"));
  return std::make_unique<OmplStrategy>(p, seed, std::move(clock));
}

// Not load dependent: no clock, and the cap off as well.
constexpr const char* kNoWallClock = "{time_budget_s: 0, predict_delay_s: 0}";
// The kinematic drive() model applies each command at once, so these tests switch the Smith
// predictor off: predicting a delay that the model does not have would only blur them.
constexpr const char* kNoDelay = "{predict_delay_s: 0}";

// A robot whose velocity loop ramps linearly to each command over one cycle: position moves
// by the mean of the old and new velocity, which is exactly what a plan of constant
// acceleration over that cycle does.
struct KinematicRobot {
  Vec2 position_m;
  Vec2 velocity_mps = Vec2::Zero();
  double heading_rad = 0.0;
  double yaw_rate_radps = 0.0;

  void apply(const PlanningOutput& out) {
    position_m += 0.5 * (velocity_mps + out.command_velocity_mps) * kDt_s;
    velocity_mps = out.command_velocity_mps;
    heading_rad = wrapAngle(heading_rad + 0.5 * (yaw_rate_radps + out.command_omega_radps) * kDt_s);
    yaw_rate_radps = out.command_omega_radps;
  }
  void writeTo(PlanningInput& in, double now_s) const {
    in.now_s = now_s;
    for (RobotState* s : {&in.vision, &in.filtered}) {
      s->position_m = position_m;
      s->velocity_mps = velocity_mps;
      s->heading_rad = heading_rad;
      s->yaw_rate_radps = yaw_rate_radps;
    }
  }
};

struct DriveResult {
  bool reached = false;
  int cycles = 0;
  double min_clearance_m = INFINITY;  // over the robot's positions, after any escape
  std::vector<PlanningOutput> outputs;
};

// Plans and drives until within 1 cm of `goal_m` below 2 cm/s, or `max_cycles`.
inline DriveResult drive(NavigationStrategy& strategy, PlanningInput in, const Vec2& goal_m,
                         int max_cycles, bool keep_outputs = false) {
  DriveResult run;
  KinematicRobot robot{in.filtered.position_m};
  bool escaped = in.obstacles.distance(robot.position_m, 0.0) >= 0.0;
  for (int k = 0; k < max_cycles; ++k) {
    robot.writeTo(in, k * kDt_s);
    const PlanningOutput out = strategy.plan(in);
    if (keep_outputs) run.outputs.push_back(out);
    robot.apply(out);
    ++run.cycles;
    const double d = in.obstacles.distance(robot.position_m, 0.0);
    if (d >= 0.0) escaped = true;
    if (escaped) run.min_clearance_m = std::min(run.min_clearance_m, d);
    if ((robot.position_m - goal_m).norm() < 0.01 && robot.velocity_mps.norm() < 0.02) {
      run.reached = true;
      break;
    }
  }
  return run;
}

inline void expectSameSamples(const PlanningOutput& a, const PlanningOutput& b) {
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].t_s, b.samples[i].t_s) << i;
    EXPECT_EQ(a.samples[i].position_m, b.samples[i].position_m) << i;
    EXPECT_EQ(a.samples[i].velocity_mps, b.samples[i].velocity_mps) << i;
  }
  EXPECT_EQ(a.command_velocity_mps, b.command_velocity_mps);
}

}  // namespace navbench::planner::ompl_test
