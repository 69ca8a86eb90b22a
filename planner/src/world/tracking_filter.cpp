#include "navbench/planner/tracking_filter.hpp"

namespace navbench::planner {
namespace {

// The part robots and the ball share: TrackingFilterParams and BallFilterParams name these
// fields alike.
template <typename Params>
KalmanTrackParams positionTrackParams(const Params& params) {
  KalmanTrackParams track;
  track.position =
      KalmanAxisParams{ProcessNoise::kWhiteAccelerationDensity, params.accel_density_m2ps3,
                       params.position_sigma_m, params.initial_velocity_sigma_mps, false};
  track.max_coast_s = params.max_coast_s;
  track.reinit_distance_m = params.reinit_distance_m;
  track.gate_sigmas = params.gate_sigmas;
  return track;
}

}  // namespace

KalmanTrackParams robotTrackParams(const TrackingFilterParams& params) {
  KalmanTrackParams track = positionTrackParams(params);
  track.heading =
      KalmanAxisParams{ProcessNoise::kWhiteAccelerationDensity, params.yaw_accel_density_rad2ps3,
                       params.heading_sigma_rad, params.initial_yaw_rate_sigma_radps, true};
  track.reinit_heading_rad = params.reinit_heading_rad;
  return track;
}

KalmanTrackParams ballTrackParams(const BallFilterParams& params) {
  return positionTrackParams(params);
}

RobotState robotStateAt(const KalmanTrack& track, double t_s) {
  RobotState state;
  state.position_m = track.positionAt(t_s);
  state.velocity_mps = track.velocity();
  state.heading_rad = track.headingAt(t_s);
  state.yaw_rate_radps = track.yawRate();
  return state;
}

}  // namespace navbench::planner
