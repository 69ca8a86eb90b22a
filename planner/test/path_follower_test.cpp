#include "navbench/planner/path_follower.hpp"

#include <gtest/gtest.h>

namespace navbench::planner {
namespace {

const std::vector<Vec2> kPath{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(2, 1)};

TEST(PathFollower, PassesReachedWaypointsButNeverTheGoal) {
  const PathFollower follower{0.1};
  EXPECT_EQ(follower.aim(kPath, 1, Vec2(0.5, 0)), 1u);
  EXPECT_EQ(follower.aim(kPath, 1, Vec2(0.9, 0)), 2u);     // within 0.1 m of (1, 0), inclusive
  EXPECT_EQ(follower.aim(kPath, 1, Vec2(0.89, 0)), 1u);    // just outside
  EXPECT_EQ(follower.aim(kPath, 1, Vec2(2, 1)), 1u);       // (1, 0) is not reached from there
  EXPECT_EQ(follower.aim(kPath, 2, Vec2(1.0, 0.95)), 3u);  // the last corner passed: the goal
  EXPECT_EQ(follower.aim(kPath, 0, Vec2(0, 0)), 1u);       // the start itself is reached
  EXPECT_EQ(follower.aim({Vec2(0, 0), Vec2(0.05, 0)}, 0, Vec2(0.05, 0)), 1u);
}

TEST(PathFollower, NeverGoesBackAndClampsToTheGoal) {
  const PathFollower follower{0.1};
  EXPECT_EQ(follower.aim(kPath, 2, Vec2(0.5, 0)), 2u);  // far from 2, but no going back
  EXPECT_EQ(follower.aim(kPath, 9, Vec2(0, 0)), 3u);
  EXPECT_EQ(follower.aim({}, 0, Vec2(0, 0)), 0u);
}

TEST(PathFollower, PassesACornerAFreeSegmentAlreadyCuts) {
  // OMPL's use: the waypoints after the robot, goal last.
  const std::vector<Vec2> corners{Vec2(1, 0), Vec2(1, 1), Vec2(2, 1)};
  const PathFollower follower{0.05};
  // Only the segment to (1, 1) is free: corner (1, 0) is cut, corner (1, 1) is not.
  const SegmentFree to_second = [](const Vec2&, const Vec2& to) { return to == Vec2(1, 1); };
  EXPECT_EQ(follower.aim(corners, 0, Vec2(0.5, 0.2), to_second), 1u);
  const SegmentFree all = [](const Vec2&, const Vec2&) { return true; };
  EXPECT_EQ(follower.aim(corners, 0, Vec2(0.5, 0.2), all), 2u);
  EXPECT_EQ(follower.aim(corners, 0, Vec2(0.5, 0.2)), 0u);  // nothing reached, no cutting
}

}  // namespace
}  // namespace navbench::planner
