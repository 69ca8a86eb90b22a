#include "navbench/planner/tracking_filter.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

namespace navbench::planner {
namespace {

void requirePositive(double value, const char* name) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string("tracking filter: ") + name +
                                " must be finite and > 0, got " + std::to_string(value));
  }
}

void requireNonNegative(double value, const char* name) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    throw std::invalid_argument(std::string("tracking filter: ") + name +
                                " must be finite and >= 0, got " + std::to_string(value));
  }
}

// A jump is a restart only when it is both large in metres and implausible for the filter
// (many innovation sigmas): the first alone would restart a robot that merely coasted
// through a hard manoeuvre, the second alone a well-settled track on every kick of noise.
bool isJump(double distance, double normalised_squared, double min_distance, double sigmas) {
  return distance > min_distance && normalised_squared > sigmas * sigmas;
}

}  // namespace

const char* filterUpdateName(FilterUpdate result) {
  switch (result) {
    case FilterUpdate::kInitialised:
      return "initialised";
    case FilterUpdate::kCorrected:
      return "corrected";
    case FilterUpdate::kReinitialised:
      return "reinitialised";
    case FilterUpdate::kOutOfOrder:
      return "out of order";
    case FilterUpdate::kNonFinite:
      return "non-finite";
  }
  return "unknown";
}

// ---------------------------------------------------------------- ConstantVelocityFilter

ConstantVelocityFilter::ConstantVelocityFilter(double accel_density_m2ps3,
                                               double position_sigma_m,
                                               double initial_velocity_sigma_mps)
    : accel_density_m2ps3_(accel_density_m2ps3),
      position_variance_m2_(position_sigma_m * position_sigma_m),
      initial_velocity_variance_m2ps2_(initial_velocity_sigma_mps * initial_velocity_sigma_mps) {}

void ConstantVelocityFilter::initialise(const Vec2& position_m) {
  state_ << position_m, 0.0, 0.0;
  covariance_.setZero();
  covariance_.diagonal() << position_variance_m2_, position_variance_m2_,
      initial_velocity_variance_m2ps2_, initial_velocity_variance_m2ps2_;
}

void ConstantVelocityFilter::predict(double dt_s) {
  if (!(dt_s > 0.0)) return;
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = dt_s;
  f(1, 3) = dt_s;
  // Discretised continuous white-noise acceleration, per axis q * [dt^3/3 dt^2/2; dt^2/2 dt].
  const double q = accel_density_m2ps3_;
  Eigen::Matrix4d process = Eigen::Matrix4d::Zero();
  for (int axis = 0; axis < 2; ++axis) {
    process(axis, axis) = q * dt_s * dt_s * dt_s / 3.0;
    process(axis, axis + 2) = q * dt_s * dt_s / 2.0;
    process(axis + 2, axis) = process(axis, axis + 2);
    process(axis + 2, axis + 2) = q * dt_s;
  }
  state_ = f * state_;
  covariance_ = f * covariance_ * f.transpose() + process;
}

Vec2 ConstantVelocityFilter::innovation(const Vec2& position_m) const {
  return position_m - state_.head<2>();
}

Eigen::Matrix2d ConstantVelocityFilter::innovationCovariance() const {
  return covariance_.topLeftCorner<2, 2>() +
         position_variance_m2_ * Eigen::Matrix2d::Identity();
}

void ConstantVelocityFilter::correct(const Vec2& position_m) {
  const Eigen::Matrix2d s = innovationCovariance();
  const Eigen::Matrix<double, 4, 2> gain = covariance_.leftCols<2>() * s.inverse();
  state_ += gain * innovation(position_m);
  // Joseph form keeps the covariance symmetric and positive over long runs.
  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h(0, 0) = 1.0;
  h(1, 1) = 1.0;
  const Eigen::Matrix4d i_kh = Eigen::Matrix4d::Identity() - gain * h;
  covariance_ = i_kh * covariance_ * i_kh.transpose() +
                position_variance_m2_ * gain * gain.transpose();
}

// ---------------------------------------------------------------- HeadingFilter

HeadingFilter::HeadingFilter(double yaw_accel_density_rad2ps3, double heading_sigma_rad,
                             double initial_yaw_rate_sigma_radps)
    : yaw_accel_density_rad2ps3_(yaw_accel_density_rad2ps3),
      heading_variance_rad2_(heading_sigma_rad * heading_sigma_rad),
      initial_yaw_rate_variance_(initial_yaw_rate_sigma_radps * initial_yaw_rate_sigma_radps) {}

void HeadingFilter::initialise(double heading_rad) {
  state_ << wrapAngle(heading_rad), 0.0;
  covariance_ << heading_variance_rad2_, 0.0, 0.0, initial_yaw_rate_variance_;
}

void HeadingFilter::predict(double dt_s) {
  if (!(dt_s > 0.0)) return;
  Eigen::Matrix2d f;
  f << 1.0, dt_s, 0.0, 1.0;
  const double q = yaw_accel_density_rad2ps3_;
  Eigen::Matrix2d process;
  process << q * dt_s * dt_s * dt_s / 3.0, q * dt_s * dt_s / 2.0, q * dt_s * dt_s / 2.0,
      q * dt_s;
  state_ = f * state_;
  state_(0) = wrapAngle(state_(0));
  covariance_ = f * covariance_ * f.transpose() + process;
}

double HeadingFilter::innovation(double heading_rad) const {
  return wrapAngle(heading_rad - state_(0));
}

double HeadingFilter::innovationVariance() const {
  return covariance_(0, 0) + heading_variance_rad2_;
}

void HeadingFilter::correct(double heading_rad) {
  const Eigen::Vector2d gain = covariance_.col(0) / innovationVariance();
  state_ += gain * innovation(heading_rad);
  state_(0) = wrapAngle(state_(0));
  Eigen::RowVector2d h(1.0, 0.0);
  const Eigen::Matrix2d i_kh = Eigen::Matrix2d::Identity() - gain * h;
  covariance_ = i_kh * covariance_ * i_kh.transpose() +
                heading_variance_rad2_ * gain * gain.transpose();
}

// ---------------------------------------------------------------- RobotTrackingFilter

RobotTrackingFilter::RobotTrackingFilter(const TrackingFilterParams& params) : params_(params) {
  requireNonNegative(params.accel_density_m2ps3, "accel_density_m2ps3");
  requireNonNegative(params.yaw_accel_density_rad2ps3, "yaw_accel_density_rad2ps3");
  requirePositive(params.position_sigma_m, "position_sigma_m");
  requirePositive(params.heading_sigma_rad, "heading_sigma_rad");
  requirePositive(params.initial_velocity_sigma_mps, "initial_velocity_sigma_mps");
  requirePositive(params.initial_yaw_rate_sigma_radps, "initial_yaw_rate_sigma_radps");
  requirePositive(params.max_coast_s, "max_coast_s");
  requireNonNegative(params.reinit_distance_m, "reinit_distance_m");
  requireNonNegative(params.reinit_heading_rad, "reinit_heading_rad");
  requirePositive(params.gate_sigmas, "gate_sigmas");
  position_ = ConstantVelocityFilter(params.accel_density_m2ps3, params.position_sigma_m,
                                     params.initial_velocity_sigma_mps);
  heading_ = HeadingFilter(params.yaw_accel_density_rad2ps3, params.heading_sigma_rad,
                           params.initial_yaw_rate_sigma_radps);
}

void RobotTrackingFilter::restart(double capture_time_s, const Vec2& position_m,
                                  double heading_rad) {
  position_.initialise(position_m);
  heading_.initialise(heading_rad);
  last_update_s_ = capture_time_s;
  initialised_ = true;
}

FilterUpdate RobotTrackingFilter::update(double capture_time_s, const Vec2& position_m,
                                         double heading_rad) {
  if (!std::isfinite(capture_time_s) || !position_m.allFinite() || !std::isfinite(heading_rad)) {
    return FilterUpdate::kNonFinite;
  }
  if (!initialised_) {
    restart(capture_time_s, position_m, heading_rad);
    return FilterUpdate::kInitialised;
  }
  if (capture_time_s < last_update_s_) return FilterUpdate::kOutOfOrder;
  if (lostAt(capture_time_s)) {
    restart(capture_time_s, position_m, heading_rad);
    return FilterUpdate::kReinitialised;
  }
  const double dt_s = capture_time_s - last_update_s_;
  // Predict into copies first: a jump restarts from the detection, not from the prediction.
  ConstantVelocityFilter position = position_;
  HeadingFilter heading = heading_;
  position.predict(dt_s);
  heading.predict(dt_s);
  const Vec2 nu = position.innovation(position_m);
  const double nu_sq = nu.dot(position.innovationCovariance().inverse() * nu);
  if (isJump(nu.norm(), nu_sq, params_.reinit_distance_m, params_.gate_sigmas)) {
    restart(capture_time_s, position_m, heading_rad);
    return FilterUpdate::kReinitialised;
  }
  const double nu_heading = heading.innovation(heading_rad);
  if (isJump(std::abs(nu_heading), nu_heading * nu_heading / heading.innovationVariance(),
             params_.reinit_heading_rad, params_.gate_sigmas)) {
    // Only the heading is implausible (e.g. a spin stopped while coasting): the position
    // track is fine, so keep it and restart the heading alone.
    position.correct(position_m);
    position_ = position;
    heading_.initialise(heading_rad);
    last_update_s_ = capture_time_s;
    return FilterUpdate::kReinitialised;
  }
  position.correct(position_m);
  heading.correct(heading_rad);
  position_ = position;
  heading_ = heading;
  last_update_s_ = capture_time_s;
  return FilterUpdate::kCorrected;
}

RobotState RobotTrackingFilter::stateAt(double t_s) const {
  RobotState state;
  if (!initialised_) return state;
  const double dt_s = t_s - last_update_s_;
  state.velocity_mps = position_.velocity();
  state.position_m = position_.position() + dt_s * state.velocity_mps;
  state.yaw_rate_radps = heading_.yawRate();
  state.heading_rad = wrapAngle(heading_.heading() + dt_s * state.yaw_rate_radps);
  return state;
}

bool RobotTrackingFilter::lostAt(double t_s) const {
  return !initialised_ || t_s - last_update_s_ > params_.max_coast_s;
}

// ---------------------------------------------------------------- BallTrackingFilter

BallTrackingFilter::BallTrackingFilter(const BallFilterParams& params) : params_(params) {
  requireNonNegative(params.accel_density_m2ps3, "ball accel_density_m2ps3");
  requirePositive(params.position_sigma_m, "ball position_sigma_m");
  requirePositive(params.initial_velocity_sigma_mps, "ball initial_velocity_sigma_mps");
  requirePositive(params.max_coast_s, "ball max_coast_s");
  requireNonNegative(params.reinit_distance_m, "ball reinit_distance_m");
  requirePositive(params.gate_sigmas, "ball gate_sigmas");
  filter_ = ConstantVelocityFilter(params.accel_density_m2ps3, params.position_sigma_m,
                                   params.initial_velocity_sigma_mps);
}

FilterUpdate BallTrackingFilter::update(double capture_time_s, const Vec2& position_m) {
  if (!std::isfinite(capture_time_s) || !position_m.allFinite()) return FilterUpdate::kNonFinite;
  const auto restart = [&](FilterUpdate result) {
    filter_.initialise(position_m);
    last_update_s_ = capture_time_s;
    initialised_ = true;
    return result;
  };
  if (!initialised_) return restart(FilterUpdate::kInitialised);
  if (capture_time_s < last_update_s_) return FilterUpdate::kOutOfOrder;
  if (lostAt(capture_time_s)) return restart(FilterUpdate::kReinitialised);
  ConstantVelocityFilter filter = filter_;
  filter.predict(capture_time_s - last_update_s_);
  const Vec2 nu = filter.innovation(position_m);
  const double nu_sq = nu.dot(filter.innovationCovariance().inverse() * nu);
  if (isJump(nu.norm(), nu_sq, params_.reinit_distance_m, params_.gate_sigmas)) {
    return restart(FilterUpdate::kReinitialised);
  }
  filter.correct(position_m);
  filter_ = filter;
  last_update_s_ = capture_time_s;
  return FilterUpdate::kCorrected;
}

Vec2 BallTrackingFilter::positionAt(double t_s) const {
  if (!initialised_) return Vec2::Zero();
  return filter_.position() + (t_s - last_update_s_) * filter_.velocity();
}

bool BallTrackingFilter::lostAt(double t_s) const {
  return !initialised_ || t_s - last_update_s_ > params_.max_coast_s;
}

}  // namespace navbench::planner
