#include "navbench/planner/strategies/ompl_strategy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "navbench/planner/bang_bang_2d.hpp"
#include "navbench/planner/strategy_registry.hpp"
#include "ompl_test_support.hpp"

namespace navbench::planner {
namespace {

using namespace ompl_test;

TEST(OmplStrategy, StraightLineInEmptyFieldNeedsNoOmplAndMatchesBangBang) {
  auto strategy = ompl("{}", 1);
  const PlanningInput in = makeInput(Vec2(0, 0), Vec2(3, 1), ObstacleSet(kRobotRadius_m));
  const PlanningOutput out = strategy->plan(in);
  // reference.md regression: (0,0) -> (3,1) at rest with vmax = amax = 3 takes 2.05409 s.
  EXPECT_NEAR(out.estimated_time_to_goal_s, 2.05409, 1e-5);
  // One cycle of acceleration at 3 m/s^2 along (3,1): 0.05 m/s.
  EXPECT_NEAR(out.command_velocity_mps.norm(), 3.0 * kDt_s, 1e-9);
  EXPECT_NEAR(out.command_velocity_mps.normalized().dot(Vec2(3, 1).normalized()), 1.0, 1e-9);
  EXPECT_EQ(out.reference_position_m, Vec2(0, 0));
  EXPECT_EQ(out.planned_from.position_m, Vec2(0, 0));
  EXPECT_FALSE(out.goal_moved);
  EXPECT_FALSE(out.start_escaped);
  // Samples every 0.05 s from 0 to the end, the end included.
  ASSERT_EQ(out.samples.size(), 43u);  // 0, 0.05, ..., 2.05, 2.05409
  EXPECT_DOUBLE_EQ(out.samples[1].t_s, 0.05);
  EXPECT_TRUE(out.samples.back().position_m.isApprox(Vec2(3, 1), 1e-9));
  const OmplStrategyStats stats = strategy->stats();
  EXPECT_EQ(stats.ompl_calls, 0);
  EXPECT_EQ(stats.straight_line_plans, 1);
}

TEST(OmplStrategy, ReachesGoalInEmptyField) {
  auto strategy = ompl(kNoDelay, 2);
  PlanningInput in = makeInput(Vec2(-3, -2), Vec2(3.5, 2.2), ObstacleSet(kRobotRadius_m));
  in.target_heading_rad = 1.0;
  const DriveResult run = drive(*strategy, in, in.target_position_m, 600);
  EXPECT_TRUE(run.reached);
  // The obstacle-free optimum is the first estimate; following the plan takes about that.
  const double optimum_s =
      BangBang2D({Vec2(-3, -2), Vec2::Zero()}, {Vec2(3.5, 2.2), Vec2::Zero()}, in.limits)
          .duration();
  EXPECT_LT(run.cycles * kDt_s, optimum_s + 0.1);
  EXPECT_EQ(strategy->stats().ompl_calls, 0);
}

TEST(OmplStrategy, PlansAroundAWallAndNeverEntersIt) {
  auto strategy = ompl(kNoWallClock, 3);
  const ObstacleSet wall = robotWall();
  const PlanningInput in = makeInput(Vec2(-1.5, 0.2), Vec2(1.5, -0.3), wall);
  const DriveResult run = drive(*strategy, in, in.target_position_m, 900, true);
  ASSERT_FALSE(run.outputs.empty());
  const PlanningOutput& first = run.outputs.front();
  double max_abs_y = 0.0;
  for (const auto& s : first.samples) {
    EXPECT_GE(wall.distance(s.position_m, s.t_s), 0.0) << "t=" << s.t_s;
    max_abs_y = std::max(max_abs_y, std::abs(s.position_m.y()));
  }
  // Around an end of the wall: past |y| = 1.5 + 0.18 (inflated radius).
  EXPECT_GT(max_abs_y, 1.68);
  EXPECT_TRUE(run.reached);
  // The executed positions: the plans are checked every 0.025 s, so a curved leg could dip
  // between checks; allow 1 mm, far below anything the referee could see.
  EXPECT_GE(run.min_clearance_m, -1e-3);
  const OmplStrategyStats stats = strategy->stats();
  EXPECT_GE(stats.ompl_calls, 1);
  EXPECT_EQ(stats.ompl_failures, 0);
  EXPECT_EQ(stats.wall_clock_capped, 0);
  EXPECT_EQ(stats.unchecked_plans, 0);
  // Planned once, then reused and shortened: far fewer OMPL calls than cycles.
  EXPECT_LT(stats.ompl_calls, 5);
  EXPECT_GT(stats.reused_cycles, run.cycles / 2);
}

TEST(OmplStrategy, RrtStarAlsoFindsAPathAroundTheWall) {
  auto strategy = ompl("{planner: rrtstar, time_budget_s: 0, predict_delay_s: 0}", 4);
  const ObstacleSet wall = robotWall();
  const PlanningOutput out = strategy->plan(makeInput(Vec2(-1.5, 0.0), Vec2(1.5, 0.0), wall));
  EXPECT_EQ(strategy->stats().ompl_calls, 1);
  EXPECT_EQ(strategy->stats().ompl_failures, 0);
  ASSERT_GE(out.samples.size(), 2u);
  for (const auto& s : out.samples) EXPECT_GE(wall.distance(s.position_m, s.t_s), 0.0);
  EXPECT_TRUE(out.samples.back().position_m.isApprox(Vec2(1.5, 0.0), 1e-9));
}

TEST(OmplStrategy, PlannerNameAndNumericParametersAreBothRead) {
  // One iteration cannot get around the wall: the call fails, so max_iterations was read
  // next to the planner name.
  auto strategy = ompl("{planner: rrtstar, max_iterations: 1, time_budget_s: 0}", 4);
  strategy->plan(makeInput(Vec2(-1.5, 0.0), Vec2(1.5, 0.0), robotWall()));
  EXPECT_EQ(strategy->stats().ompl_failures, 2);  // with and without clearance
}

TEST(OmplStrategy, StartInsideObstacleEscapesFirst) {
  ObstacleSet set(kRobotRadius_m);
  set.add(StaticCircle{Vec2(0.05, 0.0), 0.2});  // inflated: radius 0.29 around (0.05, 0)
  auto strategy = ompl(kNoWallClock, 5);
  const PlanningInput in = makeInput(Vec2(0.0, 0.0), Vec2(1.0, 1.0), set);
  const PlanningOutput out = strategy->plan(in);
  EXPECT_TRUE(out.start_escaped);
  EXPECT_FALSE(out.goal_moved);
  EXPECT_EQ(out.samples.front().position_m, Vec2(0.0, 0.0));
  const DriveResult run = drive(*strategy, in, in.target_position_m, 600);
  EXPECT_TRUE(run.reached);
  EXPECT_GE(run.min_clearance_m, -1e-3);  // once out, it stays out
}

TEST(OmplStrategy, GoalInsideObstacleEndsAtNearestFreePoint) {
  ObstacleSet set(kRobotRadius_m);
  set.add(StaticCircle{Vec2(2.0, 0.0), 0.3});  // inflated: radius 0.39
  auto strategy = ompl(kNoWallClock, 6);
  const PlanningInput in = makeInput(Vec2(-1.0, 0.5), Vec2(2.0, 0.0), set);
  const PlanningOutput out = strategy->plan(in);
  EXPECT_TRUE(out.goal_moved);
  EXPECT_FALSE(out.start_escaped);
  const Vec2 end = out.samples.back().position_m;
  // The visibility-graph octagon (circumradius 0.40 / cos(pi/8)) around the inflated circle:
  // its nearest boundary point is between 0.40 and 0.433 from the centre, and free.
  EXPECT_GE((end - Vec2(2.0, 0.0)).norm(), 0.39);
  EXPECT_LE((end - Vec2(2.0, 0.0)).norm(), 0.40 / std::cos(M_PI / 8.0) + 1e-9);
  const DriveResult run = drive(*strategy, in, end, 600);
  EXPECT_TRUE(run.reached);
}

TEST(OmplStrategy, DeterministicForAFixedSeed) {
  const ObstacleSet wall = robotWall();
  const PlanningInput in = makeInput(Vec2(-1.5, 0.0), Vec2(1.5, 0.0), wall);
  auto a = ompl(kNoWallClock, 42);
  const DriveResult run_a = drive(*a, in, in.target_position_m, 200, true);
  // Another instance, created after OMPL has been used, with other seeds in between.
  auto other = ompl(kNoWallClock, 43);
  other->plan(in);
  auto b = ompl(kNoWallClock, 42);
  const DriveResult run_b = drive(*b, in, in.target_position_m, 200, true);
  ASSERT_EQ(run_a.outputs.size(), run_b.outputs.size());
  for (std::size_t k = 0; k < run_a.outputs.size(); ++k) {
    SCOPED_TRACE(k);
    expectSameSamples(run_a.outputs[k], run_b.outputs[k]);
  }
  EXPECT_GE(a->stats().ompl_calls, 1);
}

TEST(OmplStrategy, ResetForgetsThePlanAndTheCounters) {
  const ObstacleSet wall = robotWall();
  auto strategy = ompl(kNoWallClock, 9);
  drive(*strategy, makeInput(Vec2(-1.5, 1.0), Vec2(1.5, -1.0), wall), Vec2(1.5, -1.0), 60);
  strategy->reset();
  EXPECT_EQ(strategy->stats().cycles, 0);
  EXPECT_EQ(strategy->stats().ompl_calls, 0);
  // After reset it plans like a new instance with the same seed.
  const PlanningInput in = makeInput(Vec2(-1.5, 0.0), Vec2(1.5, 0.0), wall);
  auto fresh = ompl(kNoWallClock, 9);
  expectSameSamples(strategy->plan(in), fresh->plan(in));
  EXPECT_EQ(strategy->stats().ompl_calls, 1);
}

TEST(OmplStrategy, ReusesThePathWhileValidAndReplansWhenNot) {
  const ObstacleSet wall = robotWall();
  auto strategy = ompl(kNoWallClock, 10);
  PlanningInput in = makeInput(Vec2(-1.5, 0.0), Vec2(1.5, 0.0), wall);
  const PlanningOutput first = strategy->plan(in);
  EXPECT_EQ(strategy->stats().ompl_calls, 1);

  // Same inputs: the stored path is re-checked and re-timed, OMPL is not called.
  const PlanningOutput second = strategy->plan(in);
  EXPECT_EQ(strategy->stats().ompl_calls, 1);
  EXPECT_EQ(strategy->stats().reused_cycles, 1);
  expectSameSamples(first, second);

  // A target drift below the threshold (0.05 m) keeps the path, ending at the new target.
  in.target_position_m = Vec2(1.5, 0.03);
  const PlanningOutput drifted = strategy->plan(in);
  EXPECT_EQ(strategy->stats().ompl_calls, 1);
  EXPECT_TRUE(drifted.samples.back().position_m.isApprox(Vec2(1.5, 0.03), 1e-9));

  // A target change above it replans.
  in.target_position_m = Vec2(1.5, -0.5);
  strategy->plan(in);
  EXPECT_EQ(strategy->stats().ompl_calls, 2);

  // A new obstacle on the stored path replans too.
  const PlanningOutput before = strategy->plan(in);
  EXPECT_EQ(strategy->stats().ompl_calls, 2);
  const Vec2 on_path = before.samples[before.samples.size() / 2].position_m;
  in.obstacles.add(StaticCircle{on_path, 0.09});
  const PlanningOutput after = strategy->plan(in);
  EXPECT_EQ(strategy->stats().ompl_calls, 3);
  for (const auto& s : after.samples) EXPECT_GE(in.obstacles.distance(s.position_m, 0.0), 0.0);
}

TEST(OmplStrategy, PlansAroundWhereAMovingRobotWillBe) {
  // Free at t = 0, but a robot crossing at 1.5 m/s stops on the line at t = 0.8 s
  // (end of its prediction horizon), before we get there at about 1.17 s.
  ObstacleSet set(kRobotRadius_m);
  set.add(MovingCircle{Vec2(0.0, -1.2), Vec2(0.0, 1.5), 0.09, 0.8});
  auto strategy = ompl(kNoWallClock, 11);
  const PlanningOutput out = strategy->plan(makeInput(Vec2(-2.0, 0.0), Vec2(2.0, 0.0), set));
  const OmplStrategyStats stats = strategy->stats();
  EXPECT_EQ(stats.straight_line_plans, 1);
  EXPECT_EQ(stats.swept_replans, 1);
  EXPECT_EQ(stats.unchecked_plans, 0);
  for (const auto& s : out.samples) EXPECT_GE(set.distance(s.position_m, s.t_s), 0.0) << s.t_s;
}

TEST(OmplStrategy, UsesAGapNarrowerThanTheClearanceWhenThereIsNoOtherWay) {
  // Two walls from beyond the field boundary leave a gap 5.8 cm wide in configuration space
  // at y = 0: closed with the 3 cm planning clearance on both sides, open with the margin.
  // A sampling planner finds so narrow a passage only sometimes (about 2 calls in 3 here);
  // each failed cycle brakes and the next one tries again with new seeds.
  ObstacleSet set(kRobotRadius_m);
  set.add(StaticRectangle{Vec2(-0.05, 0.029 + kRobotRadius_m), Vec2(0.05, 4.0)});
  set.add(StaticRectangle{Vec2(-0.05, -4.0), Vec2(0.05, -0.029 - kRobotRadius_m)});
  auto strategy = ompl(kNoWallClock, 14);
  const PlanningInput in = makeInput(Vec2(-1.0, 0.3), Vec2(1.0, -0.3), set);
  const DriveResult run = drive(*strategy, in, in.target_position_m, 600);
  EXPECT_TRUE(run.reached);
  EXPECT_GE(run.min_clearance_m, -1e-3);
  const OmplStrategyStats stats = strategy->stats();
  EXPECT_GE(stats.ompl_failures, 1);  // at least the call with the clearance
  EXPECT_GT(stats.ompl_calls, stats.ompl_failures);
}

TEST(OmplStrategy, EnclosedGoalBrakesAndReportsNoPath) {
  // A closed ring of robots around the goal: no free point near it is reachable.
  ObstacleSet set(kRobotRadius_m);
  for (int k = 0; k < 24; ++k) {
    const double a = 2.0 * M_PI * k / 24.0;
    set.add(StaticCircle{Vec2(2.0, 0.0) + 0.6 * Vec2(std::cos(a), std::sin(a)), 0.09});
  }
  auto strategy = ompl("{time_budget_s: 0, max_iterations: 300, predict_delay_s: 0}", 12);
  PlanningInput in = makeInput(Vec2(-1.0, 0.0), Vec2(2.0, 0.0), set);
  in.filtered.velocity_mps = Vec2(1.0, 0.0);
  const PlanningOutput out = strategy->plan(in);
  // Once with the planning clearance, once with the margin alone.
  EXPECT_EQ(strategy->stats().ompl_calls, 2);
  EXPECT_EQ(strategy->stats().ompl_failures, 2);
  EXPECT_EQ(out.status, PlanStatus::kNoPath);
  // Braking at 3 m/s^2 for one cycle from 1 m/s.
  EXPECT_NEAR(out.command_velocity_mps.x(), 1.0 - 3.0 * kDt_s, 1e-9);
  EXPECT_NEAR(out.command_velocity_mps.y(), 0.0, 1e-12);
  EXPECT_TRUE(out.samples.back().position_m.isApprox(Vec2(-1.0 + 1.0 / 6.0, 0.0), 1e-9));
}

TEST(OmplStrategy, TurnsToTheTargetHeading) {
  auto strategy = ompl("{}", 13);
  PlanningInput in = makeInput(Vec2(0, 0), Vec2(0, 0), ObstacleSet(kRobotRadius_m));
  in.target_heading_rad = 1.0;
  const PlanningOutput out = strategy->plan(in);
  // Angular bang-bang at 20 rad/s^2 from rest: 20 / 60 rad/s after one cycle.
  EXPECT_NEAR(out.command_omega_radps, 20.0 * kDt_s, 1e-9);
  EXPECT_EQ(out.command_velocity_mps, Vec2::Zero());
  EXPECT_EQ(out.estimated_time_to_goal_s, 0.0);
}

TEST(OmplStrategy, BadParametersAndInputsThrow) {
  EXPECT_THROW(ompl("{planner: prm}", 1), std::invalid_argument);
  EXPECT_THROW(ompl("{max_iteration: 5}", 1), std::invalid_argument);
  EXPECT_THROW(ompl("{time_budget_s: fast}", 1), std::invalid_argument);
  EXPECT_THROW(ompl("{validity_margin_m: 0}", 1), std::invalid_argument);
  EXPECT_THROW(ompl("[1, 2]", 1), std::invalid_argument);
  EXPECT_NO_THROW(ompl("{planner: rrtstar, range_m: 0.5}", 1));
  EXPECT_NE(strategyDefaultsYaml("ompl").find("max_iterations: 0  #"), std::string::npos);
  EXPECT_NE(strategyDefaultsYaml("ompl").find("planner: rrtconnect  #"), std::string::npos);

  auto strategy = ompl("{}", 1);
  PlanningInput in = makeInput(Vec2(0, 0), Vec2(1, 0), ObstacleSet(kRobotRadius_m));
  in.target_position_m.x() = NAN;
  EXPECT_THROW(strategy->plan(in), std::invalid_argument);
  EXPECT_EQ(strategy->name(), "ompl");
  // Across fields: the planning clearance cannot be below the hard margin.
  EXPECT_THROW(ompl("{validity_margin_m: 0.05, planning_clearance_m: 0.01}", 1), params::Error);
}

TEST(OmplStrategy, TheWallClockCapEndsASearchAsTimedOut) {
  // A fake clock that advances 1 ms per reading: a 5 ms cap ends each call after a handful
  // of iterations, before the planner gets around the wall.
  double now_s = 0.0;
  auto strategy = ompl("{predict_delay_s: 0, time_budget_s: 0.005}", 3, [&now_s] {
    now_s += 0.001;
    return now_s;
  });
  const PlanningOutput out =
      strategy->plan(makeInput(Vec2(-1.5, 0.2), Vec2(1.5, -0.3), robotWall()));
  EXPECT_EQ(out.status, PlanStatus::kTimedOut);
  EXPECT_EQ(strategy->stats().wall_clock_capped, 2);  // with and without the clearance
  EXPECT_EQ(strategy->stats().ompl_failures, 2);
  EXPECT_GT(now_s, 0.01);
  // The same without the cap (no clock) finds the way.
  auto uncapped = ompl(kNoWallClock, 3);
  const PlanningOutput found =
      uncapped->plan(makeInput(Vec2(-1.5, 0.2), Vec2(1.5, -0.3), robotWall()));
  EXPECT_EQ(found.status, PlanStatus::kOk);
  EXPECT_EQ(uncapped->stats().wall_clock_capped, 0);
}

}  // namespace
}  // namespace navbench::planner
