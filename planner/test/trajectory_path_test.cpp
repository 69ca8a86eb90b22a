#include "navbench/planner/trajectory_path.hpp"

#include <gtest/gtest.h>

#include <random>

namespace navbench::planner {
namespace {

const MotionLimits kLimits{3.0, 3.0, 5.0};

TEST(TrajectoryPath, EmptyPathHoldsStart) {
  const TrajectoryPath path({Vec2(1, 2), Vec2::Zero()});
  EXPECT_TRUE(path.empty());
  EXPECT_DOUBLE_EQ(path.duration(), 0.0);
  EXPECT_TRUE(path.position(3.0).isApprox(Vec2(1, 2)));
}

TEST(TrajectoryPath, ThroughPivotPlaysSegmentsInOrder) {
  const State2D start{Vec2(0, 0), Vec2(1, 0)};
  const State2D pivot{Vec2(1, 1), Vec2(0, 1.5)};
  const State2D goal{Vec2(2, 3), Vec2::Zero()};
  const auto path = TrajectoryPath::through(start, {pivot}, goal, kLimits);
  ASSERT_EQ(path.segments().size(), 2U);
  const BangBang2D first(start, pivot, kLimits);
  const BangBang2D second(pivot, goal, kLimits);
  EXPECT_NEAR(path.duration(), first.duration() + second.duration(), 1e-12);
  const double t1 = 0.5 * first.duration();
  EXPECT_TRUE(path.position(t1).isApprox(first.position(t1)));
  const double t2 = first.duration() + 0.25 * second.duration();
  EXPECT_TRUE(path.position(t2).isApprox(second.position(0.25 * second.duration())));
  EXPECT_TRUE(path.position(path.duration()).isApprox(goal.position_m, 1e-9));
  EXPECT_TRUE(path.position(path.duration() + 1.0).isApprox(goal.position_m, 1e-9));
}

TEST(TrajectoryPath, ContinuousAcrossRandomPivots) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> pos(-3.0, 3.0);
  std::uniform_real_distribution<double> vel(-2.0, 2.0);
  for (int i = 0; i < 300; ++i) {
    const State2D start{Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng))};
    const std::vector<State2D> via{{Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng))},
                                   {Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng))}};
    const State2D goal{Vec2(pos(rng), pos(rng)), Vec2::Zero()};
    const auto path = TrajectoryPath::through(start, via, goal, kLimits);
    for (std::size_t s = 1; s < path.segments().size(); ++s) {
      const double t = path.segments()[s].t_begin_s;
      ASSERT_LE((path.position(t - 1e-9) - path.position(t)).norm(), 1e-6);
      ASSERT_LE((path.velocity(t - 1e-9) - path.velocity(t)).norm(), 1e-6);
    }
  }
}

TEST(TrajectoryPath, CutAndSwitchStartsFromCutState) {
  TrajectoryPath path({Vec2::Zero(), Vec2::Zero()});
  path.appendTo({Vec2(2, 2), Vec2::Zero()}, kLimits);
  path.cutLastAt(0.4);
  const State2D cut = path.endState();
  const BangBang2D uncut({}, {Vec2(2, 2), Vec2::Zero()}, kLimits);
  EXPECT_TRUE(cut.position_m.isApprox(uncut.position(0.4)));
  // After the cut, nothing more: the path coasts at the cut velocity.
  EXPECT_TRUE(path.position(0.5).isApprox(cut.position_m + 0.1 * cut.velocity_mps, 1e-9));
  path.appendTo({Vec2(3, 0), Vec2::Zero()}, kLimits);
  ASSERT_EQ(path.segments().size(), 2U);
  EXPECT_DOUBLE_EQ(path.segments()[1].t_begin_s, 0.4);
  EXPECT_TRUE(path.position(0.4).isApprox(cut.position_m, 1e-9));
  EXPECT_TRUE(path.velocity(0.4).isApprox(cut.velocity_mps, 1e-9));
  EXPECT_TRUE(path.position(path.duration()).isApprox(Vec2(3, 0), 1e-9));
}

}  // namespace
}  // namespace navbench::planner
