// No strategy's plan ever leaves the field (issue 14): over seeded random situations on the
// real field's static obstacles (defense areas, boundary walls, goal walls), including the
// boxed-in situations where nothing is free and a strategy falls back to its best effort,
// every sample of every published plan stays inside the boundary walls. A plan out there
// is not a way the robot can go; the analysis counts one as a planner fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "navbench/common/field.hpp"
#include "navbench/planner/obstacle_builder.hpp"
#include "navbench/planner/state_predictor.hpp"
#include "navbench/planner/strategy_registry.hpp"

namespace navbench::planner {
namespace {

constexpr double kDt = 1.0 / 60.0;
constexpr int kCycles = 150;
constexpr double kPi = 3.14159265358979323846;
constexpr double kReaction_s = 0.1;
const MotionLimits kLimits{3.0, 3.0, 3.0};
const AngularLimits kAngular{10.0, 20.0};

struct Scene {
  std::string kind;
  Vec2 start = Vec2::Zero();
  Vec2 start_velocity = Vec2::Zero();
  Vec2 goal = Vec2::Zero();
  ObstacleSet obstacles{0.09};
};

// The field's static obstacles, as the planner node builds them.
ObstacleSet fieldObstacles(const FieldGeometry& field) {
  ObstacleSet set(field.robot_radius_m);
  for (const StaticRectangle& r : staticRectangles(field, ObstacleOptions{})) set.add(r);
  return set;
}

// Eight robots on a ring around `centre`, touching: nothing gets in or out.
void ring(ObstacleSet& set, const Vec2& centre, double ring_radius_m) {
  for (int k = 0; k < 8; ++k) {
    const double a = 2.0 * kPi * k / 8.0;
    set.add(StaticCircle{centre + ring_radius_m * Vec2(std::cos(a), std::sin(a)), 0.09});
  }
}

class SceneMaker {
 public:
  SceneMaker(const FieldGeometry& field, std::uint64_t seed) : field_(field), rng_(seed) {}

  // Anywhere the robot's centre can be: inside the walls by more than its radius.
  Vec2 point() {
    const double x = field_.halfLength() + field_.boundary_width_m - 0.1;
    const double y = field_.halfWidth() + field_.boundary_width_m - 0.1;
    return {uniform(-x, x), uniform(-y, y)};
  }

  Scene make(int index) {
    Scene s;
    s.obstacles = fieldObstacles(field_);
    s.start = point();
    s.goal = point();
    switch (index % 4) {
      case 0:  // open play: robots standing and moving about
        s.kind = "robots";
        for (int k = 0; k < 6; ++k) {
          s.obstacles.add(MovingCircle{point(), Vec2(uniform(-2, 2), uniform(-2, 2)), 0.09, 0.8});
        }
        break;
      case 1:  // the goal boxed in: it must move to a free point
        s.kind = "goal boxed in";
        ring(s.obstacles, s.goal, 0.2);
        break;
      case 2:  // the robot boxed in: nothing is free, the strategy falls back
        s.kind = "start boxed in";
        ring(s.obstacles, s.start, 0.2);
        break;
      default:  // both boxed in, one of them in a corner of the run-off
        s.kind = "corner, both boxed in";
        s.start = Vec2(std::copysign(4.6, uniform(-1, 1)), std::copysign(3.1, uniform(-1, 1)));
        ring(s.obstacles, s.start, 0.2);
        ring(s.obstacles, s.goal, 0.2);
        break;
    }
    // A robot moving, but able to stop before the walls (it is inside them by its radius).
    const Vec2 room(field_.halfLength() + field_.boundary_width_m - field_.robot_radius_m,
                    field_.halfWidth() + field_.boundary_width_m - field_.robot_radius_m);
    for (int axis = 0; axis < 2; ++axis) {
      const double v = uniform(-1.5, 1.5);
      const double ahead_m = v > 0.0 ? room[axis] - s.start[axis] : room[axis] + s.start[axis];
      // v^2 / 2a + v * (one loop delay, 0.1 s) <= ahead: the strategies see the robot late.
      const double a = kLimits.brake_mps2;
      const double stoppable_mps = -kReaction_s * a + std::sqrt(kReaction_s * kReaction_s * a * a +
                                                                2.0 * a * std::max(ahead_m, 0.0));
      s.start_velocity[axis] = std::clamp(v, -stoppable_mps, stoppable_mps);
    }
    return s;
  }

 private:
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  FieldGeometry field_;
  std::mt19937_64 rng_;
};

class PlanInField : public ::testing::TestWithParam<std::string> {};

TEST_P(PlanInField, NoPlanSampleLeavesTheField) {
  const FieldGeometry field = FieldGeometry::divisionB();
  // The inner faces of the boundary walls.
  const double wall_x = field.halfLength() + field.boundary_width_m;
  const double wall_y = field.halfWidth() + field.boundary_width_m;
  SceneMaker maker(field, 2024);
  int hard_cycles = 0;  // no path, a blocked start or a moved goal
  for (int index = 0; index < 24; ++index) {
    const Scene scene = maker.make(index);
    auto strategy = makeStrategy(GetParam(), params::Node{}, 7 + index);
    RobotState state;
    state.position_m = scene.start;
    state.velocity_mps = scene.start_velocity;
    for (int cycle = 0; cycle < kCycles; ++cycle) {
      PlanningInput in;
      in.now_s = cycle * kDt;
      in.cycle_dt_s = kDt;
      in.vision = state;
      in.filtered = state;
      in.target_position_m = scene.goal;
      in.limits = kLimits;
      in.angular = kAngular;
      in.obstacles = scene.obstacles;
      in.field = field;
      const PlanningOutput out = strategy->plan(in);
      if (out.status != PlanStatus::kOk) ++hard_cycles;
      for (const TrajectoryPoint& p : out.samples) {
        ASSERT_TRUE(std::abs(p.position_m.x()) <= wall_x && std::abs(p.position_m.y()) <= wall_y)
            << GetParam() << ", scene " << index << " (" << scene.kind << "), cycle " << cycle
            << " (" << planStatusName(out.status) << "): a sample " << p.t_s
            << " s into the plan at " << p.position_m.transpose() << ", outside the walls at "
            << wall_x << ", " << wall_y << "; start " << scene.start.transpose() << ", goal "
            << scene.goal.transpose();
      }
      state = applyCommand(state, out.command_velocity_mps, out.command_omega_radps, kDt,
                           {kLimits, kAngular});
    }
  }
  // The boxed-in scenes did put the strategy in trouble (else this would not test it).
  EXPECT_GT(hard_cycles, 0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(EveryStrategy, PlanInField, ::testing::ValuesIn(strategyNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace navbench::planner
