#include "sim_messages.hpp"

#include "navbench/node/wire.hpp"

namespace navbench::simnode {

namespace {

nbmsg::robot_state_t robotMessage(const sim::RobotState& robot) {
  nbmsg::robot_state_t out;
  out.team = node::wireTeam(robot.robot.team);
  out.id = static_cast<int16_t>(robot.robot.id);
  out.x = robot.position_m.x();
  out.y = robot.position_m.y();
  out.theta = robot.theta_rad;
  out.vx = robot.velocity_mps.x();
  out.vy = robot.velocity_mps.y();
  out.omega = robot.omega_radps;
  out.tilt = robot.tilt_rad;
  return out;
}

nbmsg::robot_detection_t detectionMessage(const sim::RobotDetection& robot) {
  nbmsg::robot_detection_t out;
  out.team = node::wireTeam(robot.robot.team);
  out.id = static_cast<int16_t>(robot.robot.id);
  out.x = robot.position_m.x();
  out.y = robot.position_m.y();
  out.theta = robot.theta_rad;
  out.confidence = static_cast<float>(robot.confidence);
  return out;
}

}  // namespace

nbmsg::sim_truth_t truthMessage(const sim::WorldState& state) {
  nbmsg::sim_truth_t msg;
  msg.utime = secondsToUtime(state.time_s);
  msg.frame_number = state.frame;
  for (const auto& robot : state.robots) msg.robots.push_back(robotMessage(robot));
  msg.num_robots = static_cast<int16_t>(msg.robots.size());
  msg.ball.x = state.ball.position_m.x();
  msg.ball.y = state.ball.position_m.y();
  msg.ball.z = state.ball.position_m.z();
  msg.ball.vx = state.ball.velocity_mps.x();
  msg.ball.vy = state.ball.velocity_mps.y();
  msg.ball.vz = state.ball.velocity_mps.z();
  return msg;
}

nbmsg::vision_frame_t visionMessage(const sim::VisionFrame& frame, std::int64_t sim_frame) {
  nbmsg::vision_frame_t msg;
  msg.utime = secondsToUtime(frame.sent_time_s);
  msg.capture_utime = secondsToUtime(frame.stamped_capture_time_s);
  msg.frame_number = frame.frame_number;
  msg.sim_frame = sim_frame;
  for (const auto& robot : frame.robots) msg.robots.push_back(detectionMessage(robot));
  msg.num_robots = static_cast<int16_t>(msg.robots.size());
  for (const auto& ball : frame.balls) {
    nbmsg::ball_detection_t out;
    out.x = ball.position_m.x();
    out.y = ball.position_m.y();
    out.z = ball.position_m.z();
    out.confidence = static_cast<float>(ball.confidence);
    msg.balls.push_back(out);
  }
  msg.num_balls = static_cast<int16_t>(msg.balls.size());
  return msg;
}

}  // namespace navbench::simnode
