#include "navbench/referee/vision_filter.hpp"

#include <cmath>
#include <set>

namespace navbench::referee {

VisionFilter::VisionFilter(VisionFilterConfig config) : config_(config) {
  params::check(config_, "vision filter config");
  track_params_.position =
      KalmanAxisParams{ProcessNoise::kPiecewiseAccelerationSigma, config_.acceleration_sigma_mps2,
                       config_.measurement_sigma_m, config_.initial_velocity_sigma_mps, false};
  track_params_.max_coast_s = config_.max_coast_s;
}

void VisionFilter::reset() {
  tracks_.clear();
  last_time_s_.reset();
}

FilteredFrame VisionFilter::update(double capture_time_s,
                                   const std::vector<VisionDetection>& detections,
                                   const std::optional<Vec2>& ball_position_m) {
  FilteredFrame out;
  if (!std::isfinite(capture_time_s)) {
    out.rejections.push_back(Rejection{RejectReason::kNonFiniteTime, std::nullopt});
    return out;
  }
  if (last_time_s_ && capture_time_s < *last_time_s_) {
    out.rejections.push_back(Rejection{RejectReason::kTimeWentBackwards, std::nullopt});
    return out;
  }
  last_time_s_ = capture_time_s;
  out.accepted = true;

  std::set<RobotKey> seen;
  for (const VisionDetection& detection : detections) {
    std::optional<RejectReason> reason;
    if (detection.key.id < 0) {
      reason = RejectReason::kNegativeRobotId;
    } else if (!detection.position_m.allFinite()) {
      reason = RejectReason::kNonFinitePosition;
    } else if (!seen.insert(detection.key).second) {
      // SSL-Vision can report a robot twice (two cameras); the first one is kept
      reason = RejectReason::kDuplicateRobot;
    }
    if (reason) {
      out.rejections.push_back(Rejection{*reason, detection.key});
      continue;
    }
    // A new robot, or one lost for longer than max_coast_s, starts at rest at its detection.
    tracks_.try_emplace(detection.key, track_params_)
        .first->second.update(capture_time_s, detection.position_m);
  }

  out.frame.time_s = capture_time_s;
  if (ball_position_m && ball_position_m->allFinite()) out.frame.ball_position_m = ball_position_m;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    if (it->second.lostAt(capture_time_s)) {
      it = tracks_.erase(it);
      continue;
    }
    // a robot missed by this frame is coasted to the frame time (constant velocity)
    RobotObservation robot;
    robot.key = it->first;
    robot.position_m = it->second.positionAt(capture_time_s);
    robot.velocity_mps = it->second.velocity();
    out.frame.robots.push_back(robot);
    ++it;
  }
  return out;
}

}  // namespace navbench::referee
