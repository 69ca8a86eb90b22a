#pragma once
// The planner's configuration of the common Kalman track (navbench/common/kalman.hpp) that
// turns noisy, dropping vision detections into a robot's (or the ball's) position, velocity,
// heading and yaw rate with their uncertainty. Model and defaults: docs/trajectories.md
// "World model".

#include "navbench/common/kalman.hpp"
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

/// The world model's robot and ball tracks: the common KalmanTrack (common/kalman.hpp) with
/// these parameters. Robots use white-noise acceleration densities and a heading axis; both
/// gate jumps.
KalmanTrackParams robotTrackParams(const TrackingFilterParams& params);
KalmanTrackParams ballTrackParams(const BallFilterParams& params);

/// A robot track's estimate extrapolated to t_s (KalmanTrack::positionAt and friends).
RobotState robotStateAt(const KalmanTrack& track, double t_s);

}  // namespace navbench::planner
