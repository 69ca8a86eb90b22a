#include "navbench/ssl/vision_in.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace navbench::ssl {

namespace {

constexpr double kMPerMm = 1e-3;

bool plausible(double x_mm, double y_mm) {
  return std::abs(x_mm) * kMPerMm <= kMaxAbsPosition_m &&
         std::abs(y_mm) * kMPerMm <= kMaxAbsPosition_m;
}

// nullopt: the robot is usable or merely dropped (with a problem); a Problem: the whole
// frame must go.
std::optional<Problem> readRobot(const sslproto::SSL_DetectionRobot& in, Team team,
                                 std::vector<RobotSighting>& out, std::vector<Problem>& problems) {
  const std::string who = std::string(teamName(team)) + " robot";
  if (!std::isfinite(in.x()) || !std::isfinite(in.y()) || !std::isfinite(in.confidence()) ||
      !std::isfinite(in.orientation())) {
    return Problem{"vision:not_finite", who + " " + std::to_string(in.robot_id()) +
                                            " has a non-finite pose or confidence"};
  }
  if (!plausible(in.x(), in.y())) {
    return Problem{"vision:out_of_field",
                   who + " at (" + std::to_string(in.x()) + ", " + std::to_string(in.y()) + ") mm"};
  }
  if (in.has_robot_id() && in.robot_id() > static_cast<std::uint32_t>(kMaxRobotId)) {
    return Problem{"vision:unknown_robot",
                   who + " id " + std::to_string(in.robot_id()) + " is no SSL pattern (0..15)"};
  }
  if (!in.has_robot_id() || !in.has_orientation()) {
    problems.push_back(
        {"vision:robot_unidentified",
         who + " without " + (in.has_robot_id() ? "an orientation" : "an id") + " (dropped)"});
    return std::nullopt;
  }
  RobotSighting robot;
  robot.team = team;
  robot.id = static_cast<int>(in.robot_id());
  robot.position_m = Vec2(in.x() * kMPerMm, in.y() * kMPerMm);
  robot.theta_rad = wrapAngle(in.orientation());
  robot.confidence = std::clamp(static_cast<double>(in.confidence()), 0.0, 1.0);
  // One camera may report a pattern twice; the more confident sighting stands.
  for (RobotSighting& seen : out) {
    if (seen.team == team && seen.id == robot.id) {
      if (robot.confidence > seen.confidence) seen = robot;
      return std::nullopt;
    }
  }
  out.push_back(robot);
  return std::nullopt;
}

std::optional<Problem> readBall(const sslproto::SSL_DetectionBall& in,
                                std::vector<BallSighting>& out) {
  if (!std::isfinite(in.x()) || !std::isfinite(in.y()) || !std::isfinite(in.z()) ||
      !std::isfinite(in.confidence())) {
    return Problem{"vision:not_finite", "a ball has a non-finite position or confidence"};
  }
  if (!plausible(in.x(), in.y()) || std::abs(in.z()) * kMPerMm > kMaxAbsPosition_m) {
    return Problem{"vision:out_of_field",
                   "ball at (" + std::to_string(in.x()) + ", " + std::to_string(in.y()) + ") mm"};
  }
  BallSighting ball;
  ball.position_m = Vec2(in.x() * kMPerMm, in.y() * kMPerMm);
  ball.z_m = in.z() * kMPerMm;
  ball.confidence = std::clamp(static_cast<double>(in.confidence()), 0.0, 1.0);
  out.push_back(ball);
  return std::nullopt;
}

}  // namespace

std::int64_t TimeBase::utimeAt(std::int64_t receive_us) {
  std::int64_t utime = receive_us;
  if (config_.origin == TimeOrigin::kFirstPacket) {
    if (!origin_us_) origin_us_ = receive_us;
    utime = receive_us - *origin_us_ + secondsToUtime(config_.first_utime_s);
  }
  last_utime_ = std::max(last_utime_, utime);
  return last_utime_;
}

std::optional<CameraPacket> readDetection(const sslproto::SSL_DetectionFrame& frame,
                                          std::int64_t receive_utime, const TimeBaseConfig& time,
                                          std::vector<Problem>& problems) {
  const double latency_s = frame.t_sent() - frame.t_capture();
  if (!std::isfinite(latency_s) || latency_s < 0.0 || latency_s > time.max_latency_s) {
    problems.push_back({"vision:bad_timestamps",
                        "camera " + std::to_string(frame.camera_id()) + " frame " +
                            std::to_string(frame.frame_number()) +
                            ": t_sent - t_capture = " + std::to_string(latency_s) + " s"});
    return std::nullopt;
  }
  CameraPacket packet;
  packet.camera_id = static_cast<int>(frame.camera_id());
  packet.receive_utime = receive_utime;
  packet.capture_utime = receive_utime - secondsToUtime(latency_s);
  if (packet.capture_utime < 0) {
    problems.push_back({"vision:negative_time", "captured at " +
                                                    std::to_string(packet.capture_utime) +
                                                    " us of sim time (time base origin?)"});
    return std::nullopt;
  }
  const std::pair<Team, const google::protobuf::RepeatedPtrField<sslproto::SSL_DetectionRobot>*>
      teams[] = {{Team::kBlue, &frame.robots_blue()}, {Team::kYellow, &frame.robots_yellow()}};
  for (const auto& [team, robots] : teams) {
    for (const auto& robot : *robots) {
      if (auto bad = readRobot(robot, team, packet.robots, problems)) {
        problems.push_back(*bad);
        return std::nullopt;
      }
    }
  }
  for (const auto& ball : frame.balls()) {
    if (auto bad = readBall(ball, packet.balls)) {
      problems.push_back(*bad);
      return std::nullopt;
    }
  }
  return packet;
}

bool CameraMerger::groupComplete() const {
  for (const Seen& camera : cameras_) {
    const bool in_group = std::any_of(group_.begin(), group_.end(), [&](const CameraPacket& p) {
      return p.camera_id == camera.camera_id;
    });
    if (!in_group) return false;
  }
  return true;
}

std::vector<VisionFrame> CameraMerger::add(CameraPacket packet) {
  std::vector<VisionFrame> done;
  const std::int64_t now = packet.receive_utime;
  const std::int64_t timeout_us = secondsToUtime(config_.camera_timeout_s);
  cameras_.erase(std::remove_if(cameras_.begin(), cameras_.end(),
                                [&](const Seen& s) {
                                  return s.camera_id != packet.camera_id &&
                                         now - s.receive_utime > timeout_us;
                                }),
                 cameras_.end());
  auto seen = std::find_if(cameras_.begin(), cameras_.end(),
                           [&](const Seen& s) { return s.camera_id == packet.camera_id; });
  if (seen == cameras_.end()) {
    cameras_.push_back({packet.camera_id, now});
  } else {
    seen->receive_utime = now;
  }
  const bool repeats = std::any_of(group_.begin(), group_.end(), [&](const CameraPacket& p) {
    return p.camera_id == packet.camera_id;
  });
  if (repeats) done.push_back(merge());
  group_.push_back(std::move(packet));
  if (groupComplete()) done.push_back(merge());
  return done;
}

std::optional<VisionFrame> CameraMerger::flush(std::int64_t now_utime, bool force) {
  if (group_.empty()) return std::nullopt;
  if (!force && now_utime - group_.front().receive_utime < secondsToUtime(config_.max_wait_s)) {
    return std::nullopt;
  }
  return merge();
}

VisionFrame CameraMerger::merge() {
  VisionFrame frame;
  frame.frame_number = next_frame_++;
  frame.capture_utime = group_.front().capture_utime;
  std::map<RobotKey, RobotSighting> robots;
  for (const CameraPacket& packet : group_) {
    frame.sent_utime = std::max(frame.sent_utime, packet.receive_utime);
    frame.capture_utime = std::min(frame.capture_utime, packet.capture_utime);
    for (const RobotSighting& robot : packet.robots) {
      const RobotKey key{robot.team, robot.id};
      auto it = robots.find(key);
      if (it == robots.end() || robot.confidence > it->second.confidence) robots[key] = robot;
    }
    for (const BallSighting& ball : packet.balls) {
      auto same = std::find_if(frame.balls.begin(), frame.balls.end(), [&](const BallSighting& b) {
        return (b.position_m - ball.position_m).norm() < config_.ball_merge_distance_m;
      });
      if (same == frame.balls.end()) {
        frame.balls.push_back(ball);
      } else if (ball.confidence > same->confidence) {
        *same = ball;
      }
    }
  }
  for (const auto& entry : robots) frame.robots.push_back(entry.second);
  group_.clear();
  return frame;
}

}  // namespace navbench::ssl
