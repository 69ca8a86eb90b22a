#include "navbench/planner/strategies/state_source.hpp"

#include <gtest/gtest.h>

#include "navbench/planner/state_predictor.hpp"

namespace navbench::planner {
namespace {

PlanningInput movingInput() {
  PlanningInput in;
  in.now_s = 5.0;
  in.vision.position_m = Vec2(0.0, 0.0);
  in.vision.velocity_mps = Vec2(0.5, 0.0);
  in.filtered.position_m = Vec2(0.01, 0.0);
  in.filtered.velocity_mps = Vec2(0.6, 0.0);
  in.recent_commands = {{4.9, Vec2(1.0, 0.0), 0.0}, {4.95, Vec2(1.5, 0.0), 0.0}};
  in.obstacles = ObstacleSet(0.09);
  in.obstacles.add(StaticRectangle{Vec2(3.5, -1.0), Vec2(4.5, 1.0)});
  return in;
}

TEST(VisionSource, IsTheVisionStateAndGrowsTheWallsByItsDelayMargin) {
  const PlanningInput in = movingInput();
  const VisionSource source(DelayMarginParams{});
  EXPECT_EQ(source.state(in).position_m, in.vision.position_m);
  EXPECT_EQ(source.state(in).velocity_mps, in.vision.velocity_mps);
  const State2D seen{in.vision.position_m, in.vision.velocity_mps};
  const auto grown = source.obstacles(in, seen);
  ASSERT_TRUE(grown);
  // 0.5 m/s head-on: 0.041 + 0.25 / 2 * 1.5 / 3 = 0.1035 m more.
  EXPECT_NEAR(in.obstacles.distance(Vec2::Zero(), 0.0) - grown->distance(Vec2::Zero(), 0.0), 0.1035,
              1e-12);
  DelayMarginParams off;
  off.delay_margin = false;
  EXPECT_FALSE(VisionSource(off).obstacles(in, seen));
}

TEST(SmithPredictorSource, ReplaysTheCommandsInFlightOnTheFilteredState) {
  const PlanningInput in = movingInput();
  const SmithPredictorSource source(SmithPredictorParams{});
  const RobotState predicted = source.state(in);
  // Replayed: 0.032 s of the command stamped 4.9 (ramp 0.6 -> 0.696 m/s at 3 m/s^2), then
  // 0.05 s of the one stamped 4.95 (-> 0.846 m/s).
  EXPECT_NEAR(predicted.velocity_mps.x(), 0.846, 1e-12);
  const RobotState expected =
      predictState(in.filtered, in.recent_commands, in.now_s, 0.082, {in.limits, in.angular});
  EXPECT_EQ(predicted.position_m, expected.position_m);
  EXPECT_FALSE(source.obstacles(in, {predicted.position_m, predicted.velocity_mps}));
  // No window: the filtered state as it is.
  EXPECT_EQ(SmithPredictorSource(SmithPredictorParams{0.0}).state(in).position_m,
            in.filtered.position_m);
}

}  // namespace
}  // namespace navbench::planner
