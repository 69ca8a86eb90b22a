#include "lcm_samples.hpp"

#include "nbmsg/ball_detection_t.hpp"
#include "nbmsg/ball_state_t.hpp"
#include "nbmsg/game_event_t.hpp"
#include "nbmsg/nav_obstacle_t.hpp"
#include "nbmsg/nav_task_t.hpp"
#include "nbmsg/nav_telemetry_batch_t.hpp"
#include "nbmsg/nav_telemetry_t.hpp"
#include "nbmsg/process_status_t.hpp"
#include "nbmsg/referee_command_t.hpp"
#include "nbmsg/referee_state_t.hpp"
#include "nbmsg/robot_command_t.hpp"
#include "nbmsg/robot_detection_t.hpp"
#include "nbmsg/robot_placement_t.hpp"
#include "nbmsg/robot_state_t.hpp"
#include "nbmsg/sim_control_t.hpp"
#include "nbmsg/sim_truth_t.hpp"
#include "nbmsg/sync_t.hpp"
#include "nbmsg/task_event_t.hpp"
#include "nbmsg/team_commands_t.hpp"
#include "nbmsg/team_t.hpp"
#include "nbmsg/trajectory_sample_t.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace navbench::test {
namespace {

// Array fields get kArrayLength elements; the counter is not advanced for length fields.
constexpr int kArrayLength = 2;

class Fill {
 public:
  std::int8_t i8() { return static_cast<std::int8_t>(++c_ % 100); }
  std::int16_t i16() { return static_cast<std::int16_t>(++c_ % 100); }
  std::int32_t i32() { return static_cast<std::int32_t>(++c_ * 1000 + 7); }
  std::int64_t i64() { return ++c_ * 1000000007LL; }
  double f64() { return ++c_ + 0.5; }
  float f32() { return static_cast<float>(++c_) + 0.25f; }
  std::string str() { return "s" + std::to_string(++c_); }
  bool b() { return ++c_ % 2 == 1; }

 private:
  int c_ = 0;
};

nbmsg::robot_detection_t robotDetection(Fill& f) {
  nbmsg::robot_detection_t m;
  m.team = f.i8();
  m.id = f.i16();
  m.x = f.f64();
  m.y = f.f64();
  m.theta = f.f64();
  m.confidence = f.f32();
  return m;
}

nbmsg::ball_detection_t ballDetection(Fill& f) {
  nbmsg::ball_detection_t m;
  m.x = f.f64();
  m.y = f.f64();
  m.z = f.f64();
  m.confidence = f.f32();
  return m;
}

nbmsg::vision_frame_t visionFrame(Fill& f) {
  nbmsg::vision_frame_t m;
  m.utime = f.i64();
  m.capture_utime = f.i64();
  m.frame_number = f.i64();
  m.sim_frame = f.i64();
  m.num_robots = kArrayLength;
  for (int i = 0; i < kArrayLength; ++i) m.robots.push_back(robotDetection(f));
  m.num_balls = kArrayLength;
  for (int i = 0; i < kArrayLength; ++i) m.balls.push_back(ballDetection(f));
  return m;
}

nbmsg::robot_state_t robotState(Fill& f) {
  nbmsg::robot_state_t m;
  m.team = f.i8();
  m.id = f.i16();
  m.x = f.f64();
  m.y = f.f64();
  m.theta = f.f64();
  m.vx = f.f64();
  m.vy = f.f64();
  m.omega = f.f64();
  m.tilt = f.f64();
  return m;
}

nbmsg::ball_state_t ballState(Fill& f) {
  nbmsg::ball_state_t m;
  m.x = f.f64();
  m.y = f.f64();
  m.z = f.f64();
  m.vx = f.f64();
  m.vy = f.f64();
  m.vz = f.f64();
  return m;
}

nbmsg::sim_truth_t simTruth(Fill& f) {
  nbmsg::sim_truth_t m;
  m.utime = f.i64();
  m.frame_number = f.i64();
  m.num_robots = kArrayLength;
  for (int i = 0; i < kArrayLength; ++i) m.robots.push_back(robotState(f));
  m.ball = ballState(f);
  return m;
}

nbmsg::robot_command_t robotCommand(Fill& f) {
  nbmsg::robot_command_t m;
  m.id = f.i16();
  m.frame = f.i8();
  m.vx = f.f64();
  m.vy = f.f64();
  m.omega = f.f64();
  m.kick_speed = f.f64();
  m.dribble = f.b();
  return m;
}

nbmsg::team_commands_t teamCommands(Fill& f) {
  nbmsg::team_commands_t m;
  m.utime = f.i64();
  m.team = f.i8();
  m.vision_frame = f.i64();
  m.num_commands = kArrayLength;
  for (int i = 0; i < kArrayLength; ++i) m.commands.push_back(robotCommand(f));
  return m;
}

nbmsg::robot_placement_t robotPlacement(Fill& f) {
  nbmsg::robot_placement_t m;
  m.team = f.i8();
  m.id = f.i16();
  m.present = f.b();
  m.x = f.f64();
  m.y = f.f64();
  m.theta = f.f64();
  m.vx = f.f64();
  m.vy = f.f64();
  return m;
}

nbmsg::sim_control_t simControl(Fill& f) {
  nbmsg::sim_control_t m;
  m.utime = f.i64();
  m.seq = f.i64();
  m.reset = f.b();
  m.realism = f.str();
  m.num_placements = kArrayLength;
  for (int i = 0; i < kArrayLength; ++i) m.placements.push_back(robotPlacement(f));
  m.place_ball = f.b();
  m.ball_x = f.f64();
  m.ball_y = f.f64();
  m.ball_vx = f.f64();
  m.ball_vy = f.f64();
  m.stop = f.b();
  return m;
}

nbmsg::nav_task_t navTask(Fill& f) {
  nbmsg::nav_task_t m;
  m.utime = f.i64();
  m.task_id = f.i64();
  m.action = f.i8();
  m.team = f.i8();
  m.robot_id = f.i16();
  m.target_x = f.f64();
  m.target_y = f.f64();
  m.target_theta = f.f64();
  m.target_vx = f.f64();
  m.target_vy = f.f64();
  m.avoid_defense_areas = f.b();
  m.max_speed = f.f64();
  return m;
}

nbmsg::trajectory_sample_t trajectorySample(Fill& f) {
  nbmsg::trajectory_sample_t m;
  m.t = f.f64();
  m.x = f.f64();
  m.y = f.f64();
  m.vx = f.f64();
  m.vy = f.f64();
  return m;
}

nbmsg::nav_obstacle_t navObstacle(Fill& f) {
  nbmsg::nav_obstacle_t m;
  m.kind = f.i8();
  m.x = f.f64();
  m.y = f.f64();
  m.max_x = f.f64();
  m.max_y = f.f64();
  m.vx = f.f64();
  m.vy = f.f64();
  m.radius = f.f64();
  return m;
}

nbmsg::nav_telemetry_t navTelemetry(Fill& f) {
  nbmsg::nav_telemetry_t m;
  m.utime = f.i64();
  m.vision_frame = f.i64();
  m.team = f.i8();
  m.robot_id = f.i16();
  m.task_id = f.i64();
  m.state = f.i8();
  m.strategy = f.str();
  m.plan_status = f.i8();
  m.goal_x = f.f64();
  m.goal_y = f.f64();
  m.distance_to_goal = f.f64();
  m.estimated_time_to_goal = f.f64();
  m.elapsed_time = f.f64();
  m.vision_x = f.f64();
  m.vision_y = f.f64();
  m.vision_vx = f.f64();
  m.vision_vy = f.f64();
  m.filtered_x = f.f64();
  m.filtered_y = f.f64();
  m.filtered_vx = f.f64();
  m.filtered_vy = f.f64();
  m.predicted_x = f.f64();
  m.predicted_y = f.f64();
  m.predicted_vx = f.f64();
  m.predicted_vy = f.f64();
  m.reference_x = f.f64();
  m.reference_y = f.f64();
  m.reference_vx = f.f64();
  m.reference_vy = f.f64();
  m.expected_x = f.f64();
  m.expected_y = f.f64();
  m.position_error = f.f64();
  m.accumulated_position_error = f.f64();
  m.time_error = f.f64();
  m.old_goal_distance = f.f64();
  m.new_goal_distance = f.f64();
  m.command_vx = f.f64();
  m.command_vy = f.f64();
  m.command_omega = f.f64();
  m.planning_time_us = f.i64();
  m.num_samples = kArrayLength;
  for (int i = 0; i < kArrayLength; ++i) m.samples.push_back(trajectorySample(f));
  m.num_obstacles = kArrayLength;
  for (int i = 0; i < kArrayLength; ++i) m.obstacles.push_back(navObstacle(f));
  return m;
}

nbmsg::nav_telemetry_batch_t navTelemetryBatch(Fill& f) {
  nbmsg::nav_telemetry_batch_t m;
  m.utime = f.i64();
  m.vision_frame = f.i64();
  m.team = f.i8();
  m.num_robots = kArrayLength;
  for (int i = 0; i < kArrayLength; ++i) m.robots.push_back(navTelemetry(f));
  return m;
}

nbmsg::referee_state_t refereeState(Fill& f) {
  nbmsg::referee_state_t m;
  m.utime = f.i64();
  m.game_state = f.i8();
  m.state_since_utime = f.i64();
  m.fouls_blue = f.i32();
  m.fouls_yellow = f.i32();
  m.yellow_cards_blue = f.i32();
  m.yellow_cards_yellow = f.i32();
  m.red_cards_blue = f.i32();
  m.red_cards_yellow = f.i32();
  m.command_counter = f.i32();
  return m;
}

nbmsg::referee_command_t refereeCommand(Fill& f) {
  nbmsg::referee_command_t m;
  m.utime = f.i64();
  m.command = f.i8();
  return m;
}

nbmsg::game_event_t gameEvent(Fill& f) {
  nbmsg::game_event_t m;
  m.utime = f.i64();
  m.type = f.i8();
  m.by_team = f.i8();
  m.violator_team = f.i8();
  m.violator_id = f.i16();
  m.victim_team = f.i8();
  m.victim_id = f.i16();
  m.x = f.f64();
  m.y = f.f64();
  m.crash_speed = f.f64();
  m.speed_diff = f.f64();
  m.crash_angle = f.f64();
  m.invasion_depth = f.f64();
  m.fully_inside = f.b();
  m.speed = f.f64();
  return m;
}

nbmsg::sync_t syncMessage(Fill& f) {
  nbmsg::sync_t m;
  m.utime = f.i64();
  m.frame_number = f.i64();
  m.participant = f.str();
  return m;
}

nbmsg::task_event_t taskEvent(Fill& f) {
  nbmsg::task_event_t m;
  m.utime = f.i64();
  m.task_id = f.i64();
  m.event = f.i8();
  m.team = f.i8();
  m.robot_id = f.i16();
  m.measured = f.b();
  m.target_index = f.i16();
  m.robot_x = f.f64();
  m.robot_y = f.f64();
  m.target_x = f.f64();
  m.target_y = f.f64();
  m.target_theta = f.f64();
  m.scenario = f.str();
  m.detail = f.str();
  return m;
}

nbmsg::process_status_t processStatus(Fill& f) {
  nbmsg::process_status_t m;
  m.utime = f.i64();
  m.participant = f.str();
  m.state = f.i8();
  m.version = f.str();
  m.config_hash = f.str();
  m.pid = f.i32();
  m.detail = f.str();
  m.num_counters = kArrayLength;
  for (int i = 0; i < kArrayLength; ++i) m.counter_names.push_back(f.str());
  for (int i = 0; i < kArrayLength; ++i) m.counter_values.push_back(f.i64());
  return m;
}

template <class Msg>
EncodedSample encode(const Msg& msg) {
  EncodedSample sample;
  std::string full = Msg::getTypeName();
  sample.type_name = full;
  sample.fingerprint = Msg::getHash();
  sample.bytes.resize(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(sample.bytes.data(), 0, static_cast<int>(sample.bytes.size()));
  return sample;
}

// Each sample starts its own counter so the Python side can re-derive it alone.
template <class Make>
EncodedSample fresh(Make make) {
  Fill f;
  return encode(make(f));
}

}  // namespace

std::vector<EncodedSample> allSamples() {
  return {fresh(ballDetection),  fresh(ballState),        fresh(gameEvent),
          fresh(navObstacle),    fresh(navTask),          fresh(navTelemetryBatch),
          fresh(navTelemetry),   fresh(processStatus),    fresh(refereeCommand),
          fresh(refereeState),   fresh(robotCommand),     fresh(robotDetection),
          fresh(robotPlacement), fresh(robotState),       fresh(simControl),
          fresh(simTruth),       fresh(syncMessage),      fresh(taskEvent),
          fresh(teamCommands),   encode(nbmsg::team_t{}), fresh(trajectorySample),
          fresh(visionFrame)};
}

}  // namespace navbench::test
