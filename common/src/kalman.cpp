#include "navbench/common/kalman.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace navbench {
namespace {

void require(bool ok, const char* field, const char* rule, double value) {
  if (!ok) {
    throw std::invalid_argument(std::string("kalman track: ") + field + " must be " + rule +
                                ", got " + std::to_string(value));
  }
}

void validateAxis(const KalmanAxisParams& axis, const char* process_noise,
                  const char* measurement_sigma, const char* initial_rate_sigma) {
  require(std::isfinite(axis.process_noise) && axis.process_noise >= 0.0, process_noise,
          "finite and >= 0", axis.process_noise);
  require(std::isfinite(axis.measurement_sigma) && axis.measurement_sigma > 0.0, measurement_sigma,
          "finite and > 0", axis.measurement_sigma);
  require(std::isfinite(axis.initial_rate_sigma) && axis.initial_rate_sigma > 0.0,
          initial_rate_sigma, "finite and > 0", axis.initial_rate_sigma);
}

// A jump is a restart only when it is both large in metres (radians) and implausible for
// the filter (many innovation sigmas): the first alone would restart a track that merely
// coasted through a hard manoeuvre, the second alone a well-settled track on every kick of
// noise.
bool isJump(double distance, double normalised_squared, double min_distance, double sigmas) {
  return distance > min_distance && normalised_squared > sigmas * sigmas;
}

}  // namespace

// ---------------------------------------------------------------- KalmanAxis

void KalmanAxis::initialise(double measured) {
  state_ << (params_.wrapped ? wrapAngle(measured) : measured), 0.0;
  covariance_ << params_.measurement_sigma * params_.measurement_sigma, 0.0, 0.0,
      params_.initial_rate_sigma * params_.initial_rate_sigma;
}

void KalmanAxis::predict(double dt_s) {
  if (!(dt_s > 0.0)) return;
  Eigen::Matrix2d f;
  f << 1.0, dt_s, 0.0, 1.0;
  const double dt2 = dt_s * dt_s;
  Eigen::Matrix2d process;
  if (params_.model == ProcessNoise::kWhiteAccelerationDensity) {
    const double q = params_.process_noise;
    process << q * dt2 * dt_s / 3.0, q * dt2 / 2.0, q * dt2 / 2.0, q * dt_s;
  } else {
    const double q = params_.process_noise * params_.process_noise;
    process << q * dt2 * dt2 / 4.0, q * dt2 * dt_s / 2.0, q * dt2 * dt_s / 2.0, q * dt2;
  }
  state_ = f * state_;
  if (params_.wrapped) state_(0) = wrapAngle(state_(0));
  covariance_ = f * covariance_ * f.transpose() + process;
}

double KalmanAxis::innovation(double measured) const {
  const double difference = measured - state_(0);
  return params_.wrapped ? wrapAngle(difference) : difference;
}

double KalmanAxis::innovationVariance() const {
  return covariance_(0, 0) + params_.measurement_sigma * params_.measurement_sigma;
}

void KalmanAxis::correct(double measured) {
  const double r = params_.measurement_sigma * params_.measurement_sigma;
  const Eigen::Vector2d gain = covariance_.col(0) / innovationVariance();
  state_ += gain * innovation(measured);
  if (params_.wrapped) state_(0) = wrapAngle(state_(0));
  // Joseph form keeps the covariance symmetric and positive over long runs.
  const Eigen::RowVector2d h(1.0, 0.0);
  const Eigen::Matrix2d i_kh = Eigen::Matrix2d::Identity() - gain * h;
  covariance_ = i_kh * covariance_ * i_kh.transpose() + r * gain * gain.transpose();
}

// ---------------------------------------------------------------- KalmanTrack

void validate(const KalmanTrackParams& params) {
  validateAxis(params.position, "position process_noise", "position measurement_sigma",
               "position initial_rate_sigma");
  if (params.heading) {
    validateAxis(*params.heading, "heading process_noise", "heading measurement_sigma",
                 "heading initial_rate_sigma");
  }
  require(std::isfinite(params.max_coast_s) && params.max_coast_s > 0.0, "max_coast_s",
          "finite and > 0", params.max_coast_s);
  // Infinity is allowed: it turns the gate off.
  require(params.reinit_distance_m >= 0.0, "reinit_distance_m", ">= 0", params.reinit_distance_m);
  require(params.reinit_heading_rad >= 0.0, "reinit_heading_rad", ">= 0",
          params.reinit_heading_rad);
  require(std::isfinite(params.gate_sigmas) && params.gate_sigmas > 0.0, "gate_sigmas",
          "finite and > 0", params.gate_sigmas);
}

KalmanTrack::KalmanTrack(const KalmanTrackParams& params) : params_(params) {
  validate(params_);
  x_ = KalmanAxis(params_.position);
  y_ = KalmanAxis(params_.position);
  if (params_.heading) heading_ = KalmanAxis(*params_.heading);
}

void KalmanTrack::restart(double capture_time_s, const Vec2& position_m, double heading_rad) {
  x_.initialise(position_m.x());
  y_.initialise(position_m.y());
  if (params_.heading) heading_.initialise(heading_rad);
  last_update_s_ = capture_time_s;
  initialised_ = true;
}

TrackUpdate KalmanTrack::update(double capture_time_s, const Vec2& position_m, double heading_rad) {
  const bool heading_finite = !params_.heading || std::isfinite(heading_rad);
  if (!std::isfinite(capture_time_s) || !position_m.allFinite() || !heading_finite) {
    return TrackUpdate::kNonFinite;
  }
  if (!initialised_) {
    restart(capture_time_s, position_m, heading_rad);
    return TrackUpdate::kInitialised;
  }
  if (capture_time_s < last_update_s_) return TrackUpdate::kOutOfOrder;
  if (lostAt(capture_time_s)) {
    restart(capture_time_s, position_m, heading_rad);
    return TrackUpdate::kReinitialised;
  }
  const double dt_s = capture_time_s - last_update_s_;
  // Predict into copies first: a jump restarts from the detection, not from the prediction.
  KalmanAxis x = x_;
  KalmanAxis y = y_;
  x.predict(dt_s);
  y.predict(dt_s);
  const Vec2 nu(x.innovation(position_m.x()), y.innovation(position_m.y()));
  const double nu_sq =
      nu.x() * nu.x() / x.innovationVariance() + nu.y() * nu.y() / y.innovationVariance();
  if (isJump(nu.norm(), nu_sq, params_.reinit_distance_m, params_.gate_sigmas)) {
    restart(capture_time_s, position_m, heading_rad);
    return TrackUpdate::kReinitialised;
  }
  x.correct(position_m.x());
  y.correct(position_m.y());
  x_ = x;
  y_ = y;
  last_update_s_ = capture_time_s;
  if (!params_.heading) return TrackUpdate::kCorrected;

  KalmanAxis heading = heading_;
  heading.predict(dt_s);
  const double nu_heading = heading.innovation(heading_rad);
  if (isJump(std::abs(nu_heading), nu_heading * nu_heading / heading.innovationVariance(),
             params_.reinit_heading_rad, params_.gate_sigmas)) {
    // Only the heading is implausible (e.g. a spin stopped while coasting): the position
    // track is fine, so keep it and restart the heading alone.
    heading_.initialise(heading_rad);
    return TrackUpdate::kReinitialised;
  }
  heading.correct(heading_rad);
  heading_ = heading;
  return TrackUpdate::kCorrected;
}

Vec2 KalmanTrack::positionAt(double t_s) const {
  if (!initialised_) return Vec2::Zero();
  return Vec2(x_.value(), y_.value()) + (t_s - last_update_s_) * velocity();
}

double KalmanTrack::headingAt(double t_s) const {
  if (!initialised_ || !params_.heading) return 0.0;
  return wrapAngle(heading_.value() + (t_s - last_update_s_) * heading_.rate());
}

Vec2 KalmanTrack::velocity() const {
  return initialised_ ? Vec2(x_.rate(), y_.rate()) : Vec2::Zero();
}

double KalmanTrack::yawRate() const {
  return initialised_ && params_.heading ? heading_.rate() : 0.0;
}

Eigen::Matrix4d KalmanTrack::positionVelocityCovariance() const {
  // [x, y, vx, vy]: the axes are independent, so the cross-axis blocks are zero.
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Matrix2d& p = (axis == 0 ? x_ : y_).covariance();
    covariance(axis, axis) = p(0, 0);
    covariance(axis, axis + 2) = p(0, 1);
    covariance(axis + 2, axis) = p(1, 0);
    covariance(axis + 2, axis + 2) = p(1, 1);
  }
  return covariance;
}

bool KalmanTrack::lostAt(double t_s) const {
  return !initialised_ || t_s - last_update_s_ > params_.max_coast_s;
}

}  // namespace navbench
