#include "navbench/referee/vision_filter.hpp"

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace navbench::referee {

namespace {

void requirePositive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("vision filter config: ") + field +
                                " must be a finite number > 0, got " + std::to_string(value));
  }
}

}  // namespace

void validate(const VisionFilterConfig& config) {
  requirePositive(config.measurement_sigma_m, "measurement_sigma_m");
  requirePositive(config.acceleration_sigma_mps2, "acceleration_sigma_mps2");
  requirePositive(config.initial_velocity_sigma_mps, "initial_velocity_sigma_mps");
  requirePositive(config.max_coast_s, "max_coast_s");
}

VisionFilter::VisionFilter(VisionFilterConfig config) : config_(config) { validate(config_); }

void VisionFilter::reset() {
  tracks_.clear();
  last_time_s_.reset();
}

VisionFilter::Axis VisionFilter::start(double measured_m) const {
  Axis axis;
  axis.p = measured_m;
  axis.v = 0.0;
  axis.pp = config_.measurement_sigma_m * config_.measurement_sigma_m;
  axis.vv = config_.initial_velocity_sigma_mps * config_.initial_velocity_sigma_mps;
  return axis;
}

void VisionFilter::predict(Axis& axis, double dt_s) const {
  if (dt_s <= 0.0) return;
  // x' = F x with F = [[1, dt], [0, 1]]; P' = F P F^T + Q, Q the discrete white-noise
  // acceleration model q * [[dt^4/4, dt^3/2], [dt^3/2, dt^2]].
  const double q = config_.acceleration_sigma_mps2 * config_.acceleration_sigma_mps2;
  const double dt2 = dt_s * dt_s;
  axis.p += dt_s * axis.v;
  const double pp = axis.pp + 2.0 * dt_s * axis.pv + dt2 * axis.vv + q * dt2 * dt2 / 4.0;
  const double pv = axis.pv + dt_s * axis.vv + q * dt2 * dt_s / 2.0;
  const double vv = axis.vv + q * dt2;
  axis.pp = pp;
  axis.pv = pv;
  axis.vv = vv;
}

void VisionFilter::correct(Axis& axis, double measured_m) const {
  const double r = config_.measurement_sigma_m * config_.measurement_sigma_m;
  const double s = axis.pp + r;
  const double k_p = axis.pp / s;
  const double k_v = axis.pv / s;
  const double innovation_m = measured_m - axis.p;
  axis.p += k_p * innovation_m;
  axis.v += k_v * innovation_m;
  // P' = (I - K H) P, written out for the symmetric 2x2 case
  const double pp = (1.0 - k_p) * axis.pp;
  const double pv = (1.0 - k_p) * axis.pv;
  const double vv = axis.vv - k_v * axis.pv;
  axis.pp = pp;
  axis.pv = pv;
  axis.vv = vv;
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
    const auto found = tracks_.find(detection.key);
    const bool lost = found != tracks_.end() &&
                      capture_time_s - found->second.last_seen_s > config_.max_coast_s;
    if (found == tracks_.end() || lost) {
      Track track;
      track.x = start(detection.position_m.x());
      track.y = start(detection.position_m.y());
      track.time_s = capture_time_s;
      track.last_seen_s = capture_time_s;
      tracks_[detection.key] = track;
      continue;
    }
    Track& track = found->second;
    const double dt_s = capture_time_s - track.time_s;
    predict(track.x, dt_s);
    predict(track.y, dt_s);
    correct(track.x, detection.position_m.x());
    correct(track.y, detection.position_m.y());
    track.time_s = capture_time_s;
    track.last_seen_s = capture_time_s;
  }

  out.frame.time_s = capture_time_s;
  if (ball_position_m && ball_position_m->allFinite()) out.frame.ball_position_m = ball_position_m;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    Track& track = it->second;
    if (capture_time_s - track.last_seen_s > config_.max_coast_s) {
      it = tracks_.erase(it);
      continue;
    }
    // a robot missed by this frame is coasted to the frame time (constant velocity)
    const double dt_s = capture_time_s - track.time_s;
    predict(track.x, dt_s);
    predict(track.y, dt_s);
    track.time_s = capture_time_s;
    RobotObservation robot;
    robot.key = it->first;
    robot.position_m = Vec2(track.x.p, track.y.p);
    robot.velocity_mps = Vec2(track.x.v, track.y.v);
    out.frame.robots.push_back(robot);
    ++it;
  }
  return out;
}

}  // namespace navbench::referee
