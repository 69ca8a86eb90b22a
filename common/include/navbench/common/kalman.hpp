#pragma once
// The one constant-velocity Kalman filter of navbench: everything tracked from vision (the
// planner's robots and ball, the referee's robots) is a KalmanTrack configured by its user.
// Model, lifecycle and the planner's defaults: docs/trajectories.md "World model"; the
// referee's configuration: docs/referee.md "Truth and vision input".

#include <Eigen/Core>
#include <limits>
#include <optional>

#include "navbench/common/types.hpp"

namespace navbench {

/// How the unknown acceleration enters the constant-velocity model of one axis.
enum class ProcessNoise {
  /// Continuous white-noise acceleration of spectral density q (unit^2/s^3):
  /// Q = q [dt^3/3, dt^2/2; dt^2/2, dt]. A prediction split in two gives the same result.
  kWhiteAccelerationDensity,
  /// An acceleration held constant over each prediction, of standard deviation sigma
  /// (unit/s^2): Q = sigma^2 [dt^4/4, dt^3/2; dt^3/2, dt^2].
  kPiecewiseAccelerationSigma,
};

/// One measured coordinate (x, y or heading). The unit is the coordinate's: m or rad.
struct KalmanAxisParams {
  ProcessNoise model = ProcessNoise::kWhiteAccelerationDensity;
  /// q (unit^2/s^3) or sigma (unit/s^2), as `model` says; >= 0.
  double process_noise = 0.0;
  /// Measurement noise (1 sigma), unit; > 0.
  double measurement_sigma = 0.0;
  /// Prior on the rate of a newly started axis (1 sigma), unit/s; > 0.
  double initial_rate_sigma = 0.0;
  /// An angle: innovations are wrapped to (-pi, pi] and the value is kept wrapped, so a
  /// heading crossing +-pi is a small step, not a 2 pi jump.
  bool wrapped = false;
};

/// Kalman filter on [value, rate] with value measurements, e.g. [x, vx] or [theta, omega].
/// The x and y axes of a position are independent (diagonal noise, separate priors), so a
/// 2D position is two of these.
class KalmanAxis {
 public:
  KalmanAxis() = default;
  explicit KalmanAxis(const KalmanAxisParams& params) : params_(params) {}

  /// Starts at `measured` at rest, with the rate prior's uncertainty.
  void initialise(double measured);
  /// Advances the estimate by dt_s at constant rate, growing the covariance; dt_s <= 0 is
  /// a no-op.
  void predict(double dt_s);
  /// z - value (wrapped for an angle) and its variance, for gating before correct().
  double innovation(double measured) const;
  double innovationVariance() const;
  void correct(double measured);

  double value() const { return state_(0); }
  double rate() const { return state_(1); }
  const Eigen::Matrix2d& covariance() const { return covariance_; }

 private:
  KalmanAxisParams params_;
  Eigen::Vector2d state_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Zero();
};

/// A tracked object: position (x and y axes), optionally heading, and its lifecycle.
struct KalmanTrackParams {
  /// Used for both x and y, m.
  KalmanAxisParams position;
  /// Set for robots; a track without it ignores headings.
  std::optional<KalmanAxisParams> heading;
  /// A track with no detection for longer than this is lost; the next detection starts a
  /// new track, s; > 0.
  double max_coast_s = 0.5;
  /// A detection both this far from the prediction and more than gate_sigmas standard
  /// deviations of the innovation restarts the track (a teleport, a kick), m / rad.
  /// Infinity turns the gate off.
  double reinit_distance_m = std::numeric_limits<double>::infinity();
  double reinit_heading_rad = std::numeric_limits<double>::infinity();
  double gate_sigmas = 5.0;
};

/// Throws std::invalid_argument naming the bad field and value.
void validate(const KalmanTrackParams& params);

/// What one update did with a detection.
enum class TrackUpdate {
  kInitialised,    ///< first detection: the track starts here, at rest
  kCorrected,      ///< predicted to the detection's time and corrected
  kReinitialised,  ///< the track was lost (coasted too long) or jumped; restarted here
  kOutOfOrder,     ///< older than the last update: ignored
  kNonFinite,      ///< NaN or infinite input: ignored
};
/// True when the detection was used (initialised, corrected or reinitialised).
inline bool accepted(TrackUpdate result) {
  return result == TrackUpdate::kInitialised || result == TrackUpdate::kCorrected ||
         result == TrackUpdate::kReinitialised;
}

class KalmanTrack {
 public:
  /// Throws std::invalid_argument for bad params (see validate).
  explicit KalmanTrack(const KalmanTrackParams& params);

  /// Predicts to capture_time_s, then corrects with the detection. The first call
  /// initialises; an older time or a non-finite value is ignored (never throws). A detection
  /// more than max_coast_s after the last one, or far outside the prediction, restarts the
  /// track; a heading jump alone restarts only the heading. An equal time fuses a second
  /// detection of the same instant. `heading_rad` is ignored by a track without heading.
  TrackUpdate update(double capture_time_s, const Vec2& position_m, double heading_rad = 0.0);

  /// The estimate extrapolated at constant velocity (yaw rate) from the last update to t_s
  /// (also backwards), m (rad, wrapped). All zero before the first update; the heading and
  /// yaw rate are zero for a track without heading.
  Vec2 positionAt(double t_s) const;
  double headingAt(double t_s) const;
  /// At the last update, m/s and rad/s.
  Vec2 velocity() const;
  double yawRate() const;
  /// Covariance of [x, y, vx, vy] at the last update, SI units squared.
  Eigen::Matrix4d positionVelocityCovariance() const;
  /// Covariance of [theta, omega] at the last update (zero without heading).
  Eigen::Matrix2d headingCovariance() const { return heading_.covariance(); }

  double lastUpdateTime() const { return last_update_s_; }
  bool initialised() const { return initialised_; }
  /// True before the first update, or when t_s is more than max_coast_s after the last.
  bool lostAt(double t_s) const;
  const KalmanTrackParams& params() const { return params_; }
  void reset() { initialised_ = false; }

 private:
  void restart(double capture_time_s, const Vec2& position_m, double heading_rad);

  KalmanTrackParams params_;
  KalmanAxis x_;
  KalmanAxis y_;
  KalmanAxis heading_;
  double last_update_s_ = 0.0;
  bool initialised_ = false;
};

}  // namespace navbench
