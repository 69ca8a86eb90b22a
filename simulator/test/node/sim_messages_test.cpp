// SIM_TRUTH and VISION from the library's state, field by field.

#include "sim_messages.hpp"

#include <gtest/gtest.h>

#include "nbmsg/team_t.hpp"

namespace navbench::simnode {
namespace {

TEST(SimMessagesTest, TruthCarriesEveryRobotAndTheBall) {
  sim::WorldState state;
  state.frame = 90;
  state.time_s = 1.5;
  sim::RobotState robot;
  robot.robot = RobotKey{Team::kYellow, 4};
  robot.position_m = Vec2(1.0, -2.0);
  robot.theta_rad = 0.5;
  robot.velocity_mps = Vec2(0.25, 0.75);
  robot.omega_radps = -1.0;
  robot.tilt_rad = 0.0;
  state.robots = {robot};
  state.ball.position_m = Eigen::Vector3d(0.1, 0.2, 0.0215);
  state.ball.velocity_mps = Eigen::Vector3d(3.0, -1.0, 0.0);

  const nbmsg::sim_truth_t msg = truthMessage(state);
  EXPECT_EQ(msg.utime, 1500000);
  EXPECT_EQ(msg.frame_number, 90);
  ASSERT_EQ(msg.num_robots, 1);
  ASSERT_EQ(msg.robots.size(), 1u);
  EXPECT_EQ(msg.robots[0].team, nbmsg::team_t::YELLOW);
  EXPECT_EQ(msg.robots[0].id, 4);
  EXPECT_EQ(msg.robots[0].x, 1.0);
  EXPECT_EQ(msg.robots[0].y, -2.0);
  EXPECT_EQ(msg.robots[0].theta, 0.5);
  EXPECT_EQ(msg.robots[0].vx, 0.25);
  EXPECT_EQ(msg.robots[0].vy, 0.75);
  EXPECT_EQ(msg.robots[0].omega, -1.0);
  EXPECT_EQ(msg.ball.x, 0.1);
  EXPECT_EQ(msg.ball.z, 0.0215);
  EXPECT_EQ(msg.ball.vx, 3.0);
  EXPECT_EQ(msg.ball.vy, -1.0);
}

TEST(SimMessagesTest, VisionCarriesTheStampAndTheDetections) {
  sim::VisionFrame frame;
  frame.frame_number = 12;
  frame.sent_time_s = 0.5;
  frame.stamped_capture_time_s = 0.49;
  frame.true_capture_time_s = 0.465;  // not on the bus
  sim::RobotDetection robot;
  robot.robot = RobotKey{Team::kBlue, 2};
  robot.position_m = Vec2(-1.0, 0.5);
  robot.theta_rad = 3.0;
  robot.confidence = 0.75;
  frame.robots = {robot};
  sim::BallDetection ball;
  ball.position_m = Eigen::Vector3d(0.5, 0.25, 0.0);
  frame.balls = {ball};

  const nbmsg::vision_frame_t msg = visionMessage(frame, 30);
  EXPECT_EQ(msg.utime, 500000);
  EXPECT_EQ(msg.capture_utime, 490000);
  EXPECT_EQ(msg.frame_number, 12);
  EXPECT_EQ(msg.sim_frame, 30);
  ASSERT_EQ(msg.num_robots, 1);
  EXPECT_EQ(msg.robots[0].team, nbmsg::team_t::BLUE);
  EXPECT_EQ(msg.robots[0].id, 2);
  EXPECT_EQ(msg.robots[0].x, -1.0);
  EXPECT_EQ(msg.robots[0].theta, 3.0);
  EXPECT_FLOAT_EQ(msg.robots[0].confidence, 0.75f);
  ASSERT_EQ(msg.num_balls, 1);
  EXPECT_EQ(msg.balls[0].x, 0.5);
  EXPECT_EQ(msg.balls[0].y, 0.25);
}

TEST(SimMessagesTest, AnEmptyFrameHasNoDetections) {
  const nbmsg::vision_frame_t msg = visionMessage(sim::VisionFrame{}, 0);
  EXPECT_EQ(msg.num_robots, 0);
  EXPECT_EQ(msg.num_balls, 0);
}

}  // namespace
}  // namespace navbench::simnode
