// The composed TBB strategies (tbb.hpp): each part's effect on the strategy's output. The
// parts have their own tests (tbb_sampler_test, state_source_test, navigator_test,
// delay_margin_test); the closed loops on the simulator are in tbb_simulator_test.
#include <gtest/gtest.h>

#include "navbench/planner/state_predictor.hpp"
#include "navbench/planner/strategies/tbb.hpp"
#include "navbench/planner/strategy_registry.hpp"

namespace navbench::planner {
namespace {

TbbStrategy tbbOf(const TbbVisionConfig& c, std::uint64_t seed = 1) {
  return TbbStrategy("tbb", c.sampler, c.sample_dt_s, std::make_unique<VisionSource>(c.source),
                     std::make_unique<FeedForwardNavigator>(c.navigator), seed);
}

TbbStrategy tbbesOf(const TbbesConfig& c, std::uint64_t seed = 1) {
  return TbbStrategy("tbbes", c.sampler, c.sample_dt_s,
                     std::make_unique<SmithPredictorSource>(c.source),
                     std::make_unique<FeedForwardNavigator>(c.navigator), seed);
}

params::Node yaml(const std::string& text) { return params::parseYaml(text, "test"); }

// A target 0.3 m in front of a defense area (the e2e test's closest), approached head-on.
struct AreaApproach {
  ObstacleSet obstacles{0.09};
  PlanningInput in;
  explicit AreaApproach(const Vec2& vision_velocity) {
    obstacles.add(StaticRectangle{Vec2(3.5, -1.0), Vec2(4.5, 1.0)});
    in.vision.position_m = Vec2(1.7, 0.0);
    in.vision.velocity_mps = vision_velocity;
    in.filtered = in.vision;
    in.target_position_m = Vec2(3.2, 0.0);
    in.obstacles = obstacles;
  }
};

TEST(DelayMargin, AtSpeedTbbBrakesForAPointShortOfTheAreaAtRestItReachesTheTarget) {
  const auto tbb = makeStrategy("tbb", params::Node{}, 1);
  // At 3 m/s toward the area the excess is 0.246 + 4.5 * 1.5 / 3 = 2.496 m, more than the
  // 1.71 m left to the inflated area: braking this late, the loop would stop inside it. The
  // start counts as inside the grown area, the goal moves to where the grown area leaves
  // room (x = 3.5 - 0.09 - 2.496 - 0.02), and the plan brakes, never entering the real area.
  AreaApproach fast(Vec2(3.0, 0.0));
  const PlanningOutput a = tbb->plan(fast.in);
  EXPECT_TRUE(a.start_escaped);
  EXPECT_TRUE(a.goal_moved);
  EXPECT_EQ(a.status, PlanStatus::kStartBlocked);
  EXPECT_LT(a.samples.back().position_m.x(), 3.5 - 0.09 - 2.496 + 0.03);
  for (const TrajectoryPoint& s : a.samples) {
    EXPECT_GE(fast.obstacles.distance(s.position_m, s.t_s), 0.0);
  }
  // The same start at rest: nothing closes on the area, the plan ends on the target.
  tbb->reset();
  AreaApproach still(Vec2::Zero());
  const PlanningOutput b = tbb->plan(still.in);
  EXPECT_FALSE(b.goal_moved);
  EXPECT_EQ(b.status, PlanStatus::kOk);
  EXPECT_NEAR((b.samples.back().position_m - still.in.target_position_m).norm(), 0.0, 1e-9);
  // With the margin switched off, the fast start plans straight to the target.
  const auto plain = makeStrategy("tbb", yaml("delay_margin: false"), 1);
  const PlanningOutput c = plain->plan(fast.in);
  EXPECT_FALSE(c.goal_moved);
  EXPECT_NEAR((c.samples.back().position_m - fast.in.target_position_m).norm(), 0.0, 1e-9);
}

TEST(DelayMargin, TheEstimatorVariantsHaveNone) {
  for (const char* name : {"tbbes", "tbbes_fb"}) {
    EXPECT_THROW(makeStrategy(name, yaml("delay_margin: true"), 1), params::Error) << name;
  }
  AreaApproach fast(Vec2(3.0, 0.0));
  const auto tbbes = makeStrategy("tbbes", params::Node{}, 1);
  EXPECT_FALSE(tbbes->plan(fast.in).goal_moved);
}

TEST(TbbStrategy, TbbPlansFromVisionAndTbbesFromThePrediction) {
  PlanningInput in;
  in.now_s = 5.0;
  in.vision.position_m = Vec2(0.0, 0.0);
  in.vision.velocity_mps = Vec2(0.5, 0.0);
  in.filtered.position_m = Vec2(0.01, 0.0);
  in.filtered.velocity_mps = Vec2(0.6, 0.0);
  in.recent_commands = {{4.9, Vec2(1.0, 0.0), 0.0}, {4.95, Vec2(1.5, 0.0), 0.0}};
  in.target_position_m = Vec2(2.0, 1.0);
  in.obstacles = ObstacleSet(0.09);

  TbbStrategy tbb = tbbOf(tbbDefaults());
  EXPECT_EQ(tbb.name(), "tbb");
  const PlanningOutput a = tbb.plan(in);
  EXPECT_EQ(a.planned_from.position_m, in.vision.position_m);
  EXPECT_EQ(a.planned_from.velocity_mps, in.vision.velocity_mps);
  EXPECT_EQ(a.reference_position_m, in.vision.position_m);
  // The command is the plan six cycles ahead (tbb's look-ahead: the loop delay plus a cycle).
  EXPECT_EQ(a.command_velocity_mps, tbb.lastResult().path.velocity(6.0 * in.cycle_dt_s));
  EXPECT_DOUBLE_EQ(a.estimated_time_to_goal_s, tbb.lastResult().path.duration());
  EXPECT_EQ(a.status, PlanStatus::kOk);

  TbbStrategy tbbes = tbbesOf(TbbesConfig{});
  const PlanningOutput b = tbbes.plan(in);
  const RobotState predicted =
      predictState(in.filtered, in.recent_commands, in.now_s, 0.082, {in.limits, in.angular});
  EXPECT_EQ(b.planned_from.position_m, predicted.position_m);
  EXPECT_EQ(b.planned_from.velocity_mps, predicted.velocity_mps);
  EXPECT_EQ(b.command_velocity_mps, tbbes.lastResult().path.velocity(in.cycle_dt_s));
}

TEST(TbbStrategy, NoValidCandidateIsNoPath) {
  // A closed frame of walls around the goal: every candidate collides.
  PlanningInput in;
  in.target_position_m = Vec2(3.0, 0.0);
  in.obstacles = ObstacleSet(0.09);
  in.obstacles.add(StaticRectangle{Vec2(2.0, -1.0), Vec2(4.0, -0.8)});
  in.obstacles.add(StaticRectangle{Vec2(2.0, 0.8), Vec2(4.0, 1.0)});
  in.obstacles.add(StaticRectangle{Vec2(2.0, -1.0), Vec2(2.2, 1.0)});
  in.obstacles.add(StaticRectangle{Vec2(3.8, -1.0), Vec2(4.0, 1.0)});
  TbbStrategy tbbes = tbbesOf(TbbesConfig{});
  const PlanningOutput out = tbbes.plan(in);
  EXPECT_FALSE(tbbes.lastResult().valid);
  EXPECT_EQ(out.status, PlanStatus::kNoPath);
  EXPECT_FALSE(out.samples.empty());  // the best effort: the latest collision
}

TEST(TbbStrategy, ABlockedGoalIsGoalMoved) {
  PlanningInput in;
  in.target_position_m = Vec2(2.0, 0.0);
  in.obstacles = ObstacleSet(0.09);
  in.obstacles.add(StaticCircle{Vec2(2.05, 0.0), 0.2});
  TbbStrategy tbbes = tbbesOf(TbbesConfig{});
  const PlanningOutput out = tbbes.plan(in);
  EXPECT_TRUE(out.goal_moved);
  EXPECT_EQ(out.status, PlanStatus::kGoalMoved);
}

TEST(TbbStrategy, ResetForgetsTheNavigatorsReference) {
  const auto fb = makeStrategy("tbbes_fb", yaml("delay_s: 0"), 1);
  PlanningInput in;
  in.now_s = 1.0;
  in.target_position_m = Vec2(2.0, 0.0);
  in.obstacles = ObstacleSet(0.09);
  fb->plan(in);
  // Next cycle 4 cm off: tracking plans from the reference, not from the robot.
  in.now_s += in.cycle_dt_s;
  in.filtered.position_m = Vec2(0.0, 0.04);
  EXPECT_NE(fb->plan(in).planned_from.position_m, in.filtered.position_m);
  fb->reset();
  EXPECT_EQ(fb->plan(in).planned_from.position_m, in.filtered.position_m);
}

}  // namespace
}  // namespace navbench::planner
