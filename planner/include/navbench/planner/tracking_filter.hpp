#pragma once
// Kalman filters that turn noisy, dropping vision detections into a robot's (or the ball's)
// position, velocity, heading and yaw rate with their uncertainty. Model and defaults:
// docs/trajectories.md "World model".

#include <Eigen/Core>

#include "navbench/common/types.hpp"
#include "navbench/planner/strategy.hpp"

namespace navbench::planner {

/// Robot filter parameters. The measurement noise defaults are the simulator's "realistic"
/// preset (reference.md "ER-Force realism presets": 1.3 mm, 0.01 rad, 2 % dropouts); the
/// process noise was tuned on bang-bang motion at 3 m/s^2 (docs/trajectories.md).
struct TrackingFilterParams {
  /// White-noise acceleration spectral density, m^2/s^3: how much the velocity may change
  /// unannounced. Larger follows manoeuvres faster, smaller smooths more.
  double accel_density_m2ps3 = 0.2;
  /// White-noise yaw-acceleration spectral density, rad^2/s^3.
  double yaw_accel_density_rad2ps3 = 10.0;
  /// Vision position noise (1 sigma, per axis), m.
  double position_sigma_m = 0.0013;
  /// Vision heading noise (1 sigma), rad.
  double heading_sigma_rad = 0.01;
  /// Prior on the velocity of a robot seen for the first time (1 sigma), m/s and rad/s.
  double initial_velocity_sigma_mps = 2.0;
  double initial_yaw_rate_sigma_radps = 5.0;
  /// A track with no detection for longer than this is lost; the next detection starts a
  /// new track, s. 30 frames at 60 Hz: with 2 % dropouts, never by chance.
  double max_coast_s = 0.5;
  /// A detection this far from the prediction, and more than gate_sigmas standard
  /// deviations of the innovation, restarts the track (a teleported robot), m / rad.
  double reinit_distance_m = 0.5;
  double reinit_heading_rad = 0.5;
  double gate_sigmas = 5.0;
};

/// Ball filter parameters. Noise defaults: the "realistic" preset (1.4 mm, 5 % dropouts).
struct BallFilterParams {
  /// Kicks and bounces restart the track (reinit_distance_m); between them the ball rolls
  /// with a steady deceleration, so this only needs to cover small deflections, m^2/s^3.
  double accel_density_m2ps3 = 1.0;
  double position_sigma_m = 0.0014;
  double initial_velocity_sigma_mps = 3.0;
  double max_coast_s = 0.5;
  /// A kicked ball jumps several cm from its prediction in one frame, m.
  double reinit_distance_m = 0.05;
  double gate_sigmas = 5.0;
};

/// What one update did with a detection.
enum class FilterUpdate {
  kInitialised,    ///< first detection: the track starts here, at rest
  kCorrected,      ///< predicted to the detection's time and corrected
  kReinitialised,  ///< the track was lost (coasted too long) or jumped; restarted here
  kOutOfOrder,     ///< older than the last update: ignored
  kNonFinite,      ///< NaN or infinite input: ignored
};
/// True when the detection was used (initialised, corrected or reinitialised).
inline bool accepted(FilterUpdate result) {
  return result == FilterUpdate::kInitialised || result == FilterUpdate::kCorrected ||
         result == FilterUpdate::kReinitialised;
}
const char* filterUpdateName(FilterUpdate result);

/// Constant-velocity Kalman filter on [x, y, vx, vy] with position measurements. Shared by
/// the robot and the ball filter; it does no gating or bookkeeping of its own.
class ConstantVelocityFilter {
 public:
  ConstantVelocityFilter() = default;
  ConstantVelocityFilter(double accel_density_m2ps3, double position_sigma_m,
                         double initial_velocity_sigma_mps);

  /// Starts at `position_m` at rest, with the velocity prior's uncertainty.
  void initialise(const Vec2& position_m);
  /// Advances the estimate by dt_s >= 0 at constant velocity, growing the covariance.
  void predict(double dt_s);
  /// Position innovation z - Hx and its covariance, for gating before correct().
  Vec2 innovation(const Vec2& position_m) const;
  Eigen::Matrix2d innovationCovariance() const;
  void correct(const Vec2& position_m);

  Vec2 position() const { return state_.head<2>(); }
  Vec2 velocity() const { return state_.tail<2>(); }
  const Eigen::Matrix4d& covariance() const { return covariance_; }

 private:
  double accel_density_m2ps3_ = 0.0;
  double position_variance_m2_ = 0.0;
  double initial_velocity_variance_m2ps2_ = 0.0;
  Eigen::Vector4d state_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d covariance_ = Eigen::Matrix4d::Zero();
};

/// Constant-rate Kalman filter on [theta, omega] with heading measurements. The innovation
/// is wrapped to (-pi, pi], so a heading crossing +-pi is a small step, not a 2 pi jump;
/// theta is kept wrapped.
class HeadingFilter {
 public:
  HeadingFilter() = default;
  HeadingFilter(double yaw_accel_density_rad2ps3, double heading_sigma_rad,
                double initial_yaw_rate_sigma_radps);

  void initialise(double heading_rad);
  void predict(double dt_s);
  double innovation(double heading_rad) const;  ///< wrapped, rad
  double innovationVariance() const;            ///< rad^2
  void correct(double heading_rad);

  double heading() const { return state_(0); }
  double yawRate() const { return state_(1); }
  const Eigen::Matrix2d& covariance() const { return covariance_; }

 private:
  double yaw_accel_density_rad2ps3_ = 0.0;
  double heading_variance_rad2_ = 0.0;
  double initial_yaw_rate_variance_ = 0.0;
  Eigen::Vector2d state_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Zero();
};

/// One robot's tracker: a ConstantVelocityFilter for position/velocity plus a HeadingFilter
/// for heading/yaw rate, fed with one detection at a time.
class RobotTrackingFilter {
 public:
  /// Throws std::invalid_argument on a non-positive noise, sigma or max_coast_s.
  explicit RobotTrackingFilter(const TrackingFilterParams& params = {});

  /// Predicts to capture_time_s, then corrects with the detection. The first call
  /// initialises; an older time or a non-finite value is ignored (never throws). A detection
  /// more than max_coast_s after the last one, or far outside the prediction, restarts the
  /// track. An equal time fuses a second detection of the same instant.
  FilterUpdate update(double capture_time_s, const Vec2& position_m, double heading_rad);

  /// The estimate extrapolated at constant velocity and yaw rate from the last update to
  /// t_s (also backwards). All zero before the first update.
  RobotState stateAt(double t_s) const;
  /// Covariance of [x, y, vx, vy] at the last update, SI units squared.
  Eigen::Matrix4d positionVelocityCovariance() const { return position_.covariance(); }
  /// Covariance of [theta, omega] at the last update.
  Eigen::Matrix2d headingCovariance() const { return heading_.covariance(); }

  double lastUpdateTime() const { return last_update_s_; }
  bool initialised() const { return initialised_; }
  /// True before the first update, or when t_s is more than max_coast_s after the last.
  bool lostAt(double t_s) const;
  const TrackingFilterParams& params() const { return params_; }
  void reset() { initialised_ = false; }

 private:
  void restart(double capture_time_s, const Vec2& position_m, double heading_rad);

  TrackingFilterParams params_;
  ConstantVelocityFilter position_;
  HeadingFilter heading_;
  double last_update_s_ = 0.0;
  bool initialised_ = false;
};

/// The ball's tracker: a ConstantVelocityFilter with the same lifecycle as a robot's.
class BallTrackingFilter {
 public:
  /// Throws std::invalid_argument on a non-positive noise, sigma or max_coast_s.
  explicit BallTrackingFilter(const BallFilterParams& params = {});

  FilterUpdate update(double capture_time_s, const Vec2& position_m);
  Vec2 positionAt(double t_s) const;
  Vec2 velocity() const { return filter_.velocity(); }
  Eigen::Matrix4d positionVelocityCovariance() const { return filter_.covariance(); }

  double lastUpdateTime() const { return last_update_s_; }
  bool initialised() const { return initialised_; }
  bool lostAt(double t_s) const;
  const BallFilterParams& params() const { return params_; }
  void reset() { initialised_ = false; }

 private:
  BallFilterParams params_;
  ConstantVelocityFilter filter_;
  double last_update_s_ = 0.0;
  bool initialised_ = false;
};

}  // namespace navbench::planner
