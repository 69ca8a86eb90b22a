#include "navbench/planner/world_model.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

namespace navbench::planner {
namespace {

std::string robotName(const RobotKey& key) {
  return std::string(teamName(key.team)) + " " + std::to_string(key.id);
}

std::string format(const char* fmt, double a, double b) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, fmt, a, b);
  return buffer;
}

std::string pointText(const Vec2& p) { return format("(%g, %g)", p.x(), p.y()); }

}  // namespace

const char* rejectReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNonFiniteTime:
      return "non-finite capture time";
    case RejectReason::kOutOfOrderFrame:
      return "frame older than the latest";
    case RejectReason::kNonFinite:
      return "non-finite value";
    case RejectReason::kLowConfidence:
      return "low confidence";
    case RejectReason::kBadRobotId:
      return "robot id out of range";
    case RejectReason::kDuplicate:
      return "duplicate detection";
  }
  return "unknown";
}

std::size_t UpdateReport::badInputCount() const {
  std::size_t count = 0;
  for (const auto& r : rejected) {
    if (r.reason != RejectReason::kLowConfidence && r.reason != RejectReason::kDuplicate) ++count;
  }
  return count;
}

RobotState TrackedRobot::filteredAt(double t_s) const {
  RobotState state = filtered;
  const double dt_s = t_s - last_seen_s;
  state.position_m += dt_s * filtered.velocity_mps;
  state.heading_rad = wrapAngle(filtered.heading_rad + dt_s * filtered.yaw_rate_radps);
  return state;
}

WorldModel::WorldModel(const WorldModelParams& params)
    : params_(params), ball_filter_(ballTrackParams(params.ball_filter)) {
  // Validate the robot filter's parameters now rather than at the first robot seen.
  validate(robotTrackParams(params.filter));
  if (!(std::isfinite(params.min_confidence) && params.min_confidence >= 0.0 &&
        params.min_confidence <= 1.0)) {
    throw std::invalid_argument("WorldModel: min_confidence must be in [0, 1], got " +
                                std::to_string(params.min_confidence));
  }
  if (params.max_robot_id < 0) {
    throw std::invalid_argument("WorldModel: max_robot_id must be >= 0, got " +
                                std::to_string(params.max_robot_id));
  }
}

void WorldModel::reset() {
  tracks_.clear();
  ball_filter_.reset();
  latest_capture_s_ = 0.0;
  has_frame_ = false;
}

bool WorldModel::live(double last_seen_s, double max_coast_s) const {
  return has_frame_ && latest_capture_s_ - last_seen_s <= max_coast_s;
}

namespace {

// Every observation of a frame rejected for one reason.
UpdateReport rejectedFrame(const std::vector<RobotObservation>& robots,
                           const std::vector<BallObservation>& balls, RejectReason reason,
                           const std::string& why) {
  UpdateReport report;
  report.frame_ignored = true;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    report.rejected.push_back(
        {false, i, robots[i].robot, reason, "robot " + robotName(robots[i].robot) + ": " + why});
  }
  for (std::size_t i = 0; i < balls.size(); ++i) {
    report.rejected.push_back(
        {true, i, RobotKey{}, reason, "ball " + std::to_string(i) + ": " + why});
  }
  return report;
}

}  // namespace

std::map<RobotKey, std::size_t> WorldModel::chooseRobots(
    const std::vector<RobotObservation>& robots, UpdateReport& report) const {
  std::map<RobotKey, std::size_t> chosen;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotObservation& o = robots[i];
    const std::string who = "robot " + robotName(o.robot) + ": ";
    if (o.robot.id < 0 || o.robot.id > params_.max_robot_id) {
      report.rejected.push_back({false, i, o.robot, RejectReason::kBadRobotId,
                                 who + "id outside 0.." + std::to_string(params_.max_robot_id)});
      continue;
    }
    if (!o.position_m.allFinite() || !std::isfinite(o.heading_rad) ||
        !std::isfinite(o.confidence)) {
      report.rejected.push_back({false, i, o.robot, RejectReason::kNonFinite,
                                 who + "non-finite position " + pointText(o.position_m) +
                                     " heading " + std::to_string(o.heading_rad) +
                                     " or confidence " + std::to_string(o.confidence)});
      continue;
    }
    if (o.confidence < params_.min_confidence) {
      report.rejected.push_back(
          {false, i, o.robot, RejectReason::kLowConfidence,
           who + format("confidence %g below %g", o.confidence, params_.min_confidence)});
      continue;
    }
    const auto [it, inserted] = chosen.emplace(o.robot, i);
    if (!inserted) {
      std::size_t loser = i;
      if (o.confidence > robots[it->second].confidence) std::swap(loser, it->second);
      report.rejected.push_back({false, loser, o.robot, RejectReason::kDuplicate,
                                 who + "seen twice in one frame; kept the more confident"});
    }
  }
  return chosen;
}

std::vector<bool> WorldModel::usableBalls(const std::vector<BallObservation>& balls,
                                          UpdateReport& report) const {
  std::vector<bool> usable(balls.size(), false);
  for (std::size_t i = 0; i < balls.size(); ++i) {
    const BallObservation& b = balls[i];
    const std::string who = "ball " + std::to_string(i) + ": ";
    if (!b.position_m.allFinite() || !std::isfinite(b.confidence)) {
      report.rejected.push_back({true, i, RobotKey{}, RejectReason::kNonFinite,
                                 who + "non-finite position " + pointText(b.position_m) +
                                     " or confidence " + std::to_string(b.confidence)});
    } else if (b.confidence < params_.min_confidence) {
      report.rejected.push_back(
          {true, i, RobotKey{}, RejectReason::kLowConfidence,
           who + format("confidence %g below %g", b.confidence, params_.min_confidence)});
    } else {
      usable[i] = true;
    }
  }
  return usable;
}

void WorldModel::dropLostTracks(UpdateReport& report) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    if (!live(it->second.tracked.last_seen_s, params_.filter.max_coast_s)) {
      report.tracks_lost.push_back(it->first);
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
}

UpdateReport WorldModel::update(double capture_time_s, const std::vector<RobotObservation>& robots,
                                const std::vector<BallObservation>& balls) {
  if (!std::isfinite(capture_time_s)) {
    return rejectedFrame(robots, balls, RejectReason::kNonFiniteTime,
                         "frame capture time is " + std::to_string(capture_time_s));
  }
  if (has_frame_ && capture_time_s < latest_capture_s_) {
    return rejectedFrame(robots, balls, RejectReason::kOutOfOrderFrame,
                         format("frame captured at %.6f s, older than the latest %.6f s",
                                capture_time_s, latest_capture_s_));
  }
  latest_capture_s_ = capture_time_s;
  has_frame_ = true;
  UpdateReport report;
  // Validate, then keep the most confident detection of each robot.
  for (const auto& [key, index] : chooseRobots(robots, report)) {
    updateRobot(capture_time_s, robots[index], report);
  }
  const std::vector<bool> usable = usableBalls(balls, report);
  updateBall(capture_time_s, balls, usable, report);
  dropLostTracks(report);
  return report;
}

void WorldModel::updateRobot(double t_s, const RobotObservation& o, UpdateReport& report) {
  auto it = tracks_.find(o.robot);
  if (it != tracks_.end() && it->second.filter.lostAt(t_s)) {
    // Lost since its last frame (this robot was missing for longer than max_coast_s): a
    // new track, with no memory of the old one.
    report.tracks_lost.push_back(o.robot);
    tracks_.erase(it);
    it = tracks_.end();
  }
  if (it == tracks_.end()) {
    const KalmanTrack filter(robotTrackParams(params_.filter));
    it = tracks_.emplace(o.robot, Track{filter, TrackedRobot{}}).first;
  }
  Track& track = it->second;
  const bool had_detection = track.filter.initialised();
  const TrackUpdate result = track.filter.update(t_s, o.position_m, o.heading_rad);
  if (!accepted(result)) return;  // cannot happen after the frame checks; kept defensive
  ++report.robots_used;

  TrackedRobot& tracked = track.tracked;
  const RobotState previous = tracked.vision;
  const double previous_t_s = tracked.last_seen_s;
  tracked.robot = o.robot;
  tracked.vision.position_m = o.position_m;
  tracked.vision.heading_rad = wrapAngle(o.heading_rad);
  if (result == TrackUpdate::kInitialised) {
    report.tracks_started.push_back(o.robot);
    tracked.first_seen_s = t_s;
  } else if (result == TrackUpdate::kReinitialised) {
    report.tracks_restarted.push_back(o.robot);
    tracked.first_seen_s = t_s;
  }
  if (had_detection && result == TrackUpdate::kCorrected && t_s > previous_t_s) {
    const double dt_s = t_s - previous_t_s;
    tracked.vision.velocity_mps = (o.position_m - previous.position_m) / dt_s;
    tracked.vision.yaw_rate_radps = wrapAngle(o.heading_rad - previous.heading_rad) / dt_s;
  } else if (result != TrackUpdate::kCorrected) {
    // A (re)started track has one detection: no finite difference yet. A same-instant
    // second detection keeps the last difference.
    tracked.vision.velocity_mps = Vec2::Zero();
    tracked.vision.yaw_rate_radps = 0.0;
  }
  tracked.filtered = robotStateAt(track.filter, t_s);
  tracked.covariance = track.filter.positionVelocityCovariance();
  tracked.heading_covariance = track.filter.headingCovariance();
  tracked.last_seen_s = t_s;
}

void WorldModel::updateBall(double t_s, const std::vector<BallObservation>& balls,
                            const std::vector<bool>& usable, UpdateReport& report) {
  // Several ball candidates (a reflection, a second ball): follow the one nearest the
  // prediction while tracking, else start on the most confident.
  const bool tracking = !ball_filter_.lostAt(t_s);
  const Vec2 predicted = ball_filter_.positionAt(t_s);
  std::size_t best = balls.size();
  double best_score = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < balls.size(); ++i) {
    if (!usable[i]) continue;
    const double score = tracking ? (balls[i].position_m - predicted).norm() : -balls[i].confidence;
    if (score < best_score) {
      best_score = score;
      best = i;
    }
  }
  if (best == balls.size()) return;
  report.ball_used = accepted(ball_filter_.update(t_s, balls[best].position_m));
}

const TrackedRobot* WorldModel::robot(const RobotKey& key) const {
  const auto it = tracks_.find(key);
  if (it == tracks_.end() || !live(it->second.tracked.last_seen_s, params_.filter.max_coast_s)) {
    return nullptr;
  }
  return &it->second.tracked;
}

std::vector<TrackedRobot> WorldModel::robots() const {
  std::vector<TrackedRobot> result;
  result.reserve(tracks_.size());
  for (const auto& [key, track] : tracks_) {
    if (live(track.tracked.last_seen_s, params_.filter.max_coast_s)) {
      result.push_back(track.tracked);
    }
  }
  return result;
}

std::optional<TrackedBall> WorldModel::ball() const {
  if (!has_frame_ || ball_filter_.lostAt(latest_capture_s_)) return std::nullopt;
  TrackedBall ball;
  ball.last_seen_s = ball_filter_.lastUpdateTime();
  ball.position_m = ball_filter_.positionAt(ball.last_seen_s);
  ball.velocity_mps = ball_filter_.velocity();
  ball.covariance = ball_filter_.positionVelocityCovariance();
  return ball;
}

}  // namespace navbench::planner
