// The coach's observations from VISION (--tick vision): positions and velocities worked
// out by hand.

#include "vision_observations.hpp"

#include <gtest/gtest.h>

#include "nbmsg/team_t.hpp"

namespace navbench::coachnode {
namespace {

nbmsg::vision_frame_t frame(std::int64_t capture_utime, double x, double y, int team = 1) {
  nbmsg::vision_frame_t msg{};
  msg.utime = capture_utime + 10000;
  msg.capture_utime = capture_utime;
  nbmsg::robot_detection_t d{};
  d.team = static_cast<std::int8_t>(team == 1 ? nbmsg::team_t::BLUE : team);
  d.id = 4;
  d.x = x;
  d.y = y;
  msg.robots = {d};
  msg.num_robots = 1;
  return msg;
}

TEST(VisionObservations, VelocityIsTheDisplacementOverTheWindow) {
  VisionObservations seen;  // window 0.2 s
  // 1 m/s along x, a detection every 0.05 s from t = 1 s
  for (int k = 0; k <= 8; ++k) seen.add(frame(1000000 + 50000 * k, 0.05 * k, 2.0));
  const auto robots = seen.at(1400000);
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_EQ(robots[0].robot, (RobotKey{Team::kBlue, 4}));
  EXPECT_DOUBLE_EQ(robots[0].position_m.x(), 0.40);
  EXPECT_DOUBLE_EQ(robots[0].position_m.y(), 2.0);
  // samples from t = 1.2 s (the newest at or before 1.4 - 0.2) to 1.4 s: 0.2 m in 0.2 s
  EXPECT_NEAR(robots[0].velocity_mps.x(), 1.0, 1e-9);
  EXPECT_NEAR(robots[0].velocity_mps.y(), 0.0, 1e-9);
}

TEST(VisionObservations, OneDetectionIsNotAtRestAndOldOnesAreForgotten) {
  VisionObservations seen;
  seen.add(frame(1000000, 0.0, 0.0));
  auto robots = seen.at(1000000);
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_GT(robots[0].velocity_mps.norm(), 100.0);  // unknown speed: not settled
  seen.add(frame(1100000, 0.0, 0.0));
  robots = seen.at(1100000);
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_DOUBLE_EQ(robots[0].velocity_mps.norm(), 0.0);
  EXPECT_EQ(seen.at(1600001).size(), 0u);  // forget_s 0.5 after the last detection
}

TEST(VisionObservations, StaleFramesAndUnknownTeamsAreIgnored) {
  VisionObservations seen;
  seen.add(frame(2000000, 1.0, 1.0));
  seen.add(frame(1900000, 5.0, 5.0));     // older than the robot's last detection
  seen.add(frame(2100000, 9.0, 9.0, 7));  // team 7 is no team
  const auto robots = seen.at(2100000);
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_DOUBLE_EQ(robots[0].position_m.x(), 1.0);
}

}  // namespace
}  // namespace navbench::coachnode
