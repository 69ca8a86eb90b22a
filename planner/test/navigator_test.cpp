#include "navbench/planner/strategies/navigator.hpp"

#include <gtest/gtest.h>

namespace navbench::planner {
namespace {

const MotionLimits kLimits{3.0, 3.0, 3.0};

TrajectoryPath planFrom(const State2D& start) {
  return TrajectoryPath::through(start, {}, {Vec2(2, 0), Vec2::Zero()}, kLimits);
}

TEST(FeedForwardNavigator, CommandsThePlannedVelocityCyclesAhead) {
  PlanningInput in;  // 60 Hz
  FeedForwardNavigator nav(FeedForwardParams{4.0});
  const State2D measured{Vec2(0.1, 0.0), Vec2::Zero()};
  EXPECT_EQ(nav.planFrom(measured, 1.0).position_m, measured.position_m);
  const TrajectoryPath plan = planFrom(measured);
  EXPECT_DOUBLE_EQ(nav.lookahead(in), 4.0 / 60.0);
  // Accelerating at 3 m/s^2 from rest: 0.2 m/s four cycles in.
  EXPECT_NEAR(nav.command(plan, measured, in).x(), 0.2, 1e-12);
  EXPECT_EQ(nav.command(plan, measured, in), plan.velocity(4.0 / 60.0));
}

TEST(FeedbackNavigator, PlansOnFromTheReferenceAndCorrectsTheError) {
  PlanningInput in;
  in.now_s = 1.0;
  FeedbackNavigator nav(FeedbackParams{});  // 2/s, 0.3, resync 0.15 m / 0.8 m/s
  const State2D rest{Vec2::Zero(), Vec2::Zero()};
  EXPECT_EQ(nav.planFrom(rest, in.now_s).position_m, rest.position_m);  // no reference yet
  EXPECT_FALSE(nav.tracking());
  const TrajectoryPath first = planFrom(rest);
  EXPECT_EQ(nav.command(first, rest, in), first.velocity(in.cycle_dt_s));

  // One cycle later the robot is 4 cm to the side of where the plan says it should be.
  in.now_s += in.cycle_dt_s;
  const TrajectoryPoint ref = first.at(in.cycle_dt_s);
  const State2D measured{ref.position_m + Vec2(0.0, 0.04), ref.velocity_mps};
  const State2D start = nav.planFrom(measured, in.now_s);
  EXPECT_TRUE(nav.tracking());
  EXPECT_TRUE(start.position_m.isApprox(ref.position_m, 1e-12));
  const TrajectoryPath second = planFrom(start);
  const Vec2 feedback = nav.command(second, measured, in) - second.velocity(in.cycle_dt_s);
  EXPECT_NEAR(feedback.x(), 0.0, 1e-9);
  EXPECT_NEAR(feedback.y(), -2.0 * 0.04, 1e-9);  // position_gain_per_s * error

  // Far off (beyond resync_position_error_m): re-plan from the measured state, no feedback.
  in.now_s += in.cycle_dt_s;
  const State2D far{Vec2(0.5, 0.5), Vec2::Zero()};
  EXPECT_EQ(nav.planFrom(far, in.now_s).position_m, far.position_m);
  EXPECT_FALSE(nav.tracking());
  const TrajectoryPath third = planFrom(far);
  EXPECT_EQ(nav.command(third, far, in), third.velocity(in.cycle_dt_s));
}

TEST(FeedbackNavigator, TheCorrectedCommandStaysWithinTheSpeedLimit) {
  PlanningInput in;
  in.limits.vmax_mps = 1.0;
  FeedbackParams p;
  p.position_gain_per_s = 100.0;
  FeedbackNavigator nav(p);
  const State2D rest{Vec2::Zero(), Vec2::Zero()};
  nav.planFrom(rest, 0.0);
  nav.command(planFrom(rest), rest, in);
  in.now_s = in.cycle_dt_s;
  const State2D off{Vec2(0.0, 0.1), Vec2::Zero()};  // 10 cm off: 10 m/s of feedback
  const State2D start = nav.planFrom(off, in.now_s);
  ASSERT_TRUE(nav.tracking());
  EXPECT_NEAR(nav.command(planFrom(start), off, in).norm(), 1.0, 1e-12);
  nav.reset();
  EXPECT_EQ(nav.planFrom(off, in.now_s).position_m, off.position_m);  // the reference is gone
}

}  // namespace
}  // namespace navbench::planner
