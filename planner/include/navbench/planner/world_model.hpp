#pragma once
// The planner's picture of the field: one tracking filter per robot seen on vision plus one
// for the ball, fed frame by frame. Bad detections are values in the update report, never
// exceptions, so the node can print one line each and keep running.

#include <Eigen/Core>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "navbench/common/types.hpp"
#include "navbench/planner/strategy.hpp"
#include "navbench/planner/tracking_filter.hpp"

namespace navbench::planner {

struct RobotObservation {
  RobotKey robot;
  Vec2 position_m = Vec2::Zero();
  double heading_rad = 0.0;
  double confidence = 1.0;
};

struct BallObservation {
  Vec2 position_m = Vec2::Zero();
  double confidence = 1.0;
};

struct TrackedRobot {
  RobotKey robot;
  /// Last raw detection; velocity and yaw rate are finite differences of the last two
  /// detections of this track (zero after its first one, and after a restart on a jump).
  /// The thesis's TBB plans from this.
  RobotState vision;
  /// Filter estimate at the last detection's capture time (last_seen_s).
  RobotState filtered;
  /// Covariance of [x, y, vx, vy] and of [theta, omega] at last_seen_s, SI units squared.
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  Eigen::Matrix2d heading_covariance = Eigen::Matrix2d::Zero();
  /// Capture time of the last detection, s.
  double last_seen_s = 0.0;
  /// Capture time of the first detection of this track (after any restart), s.
  double first_seen_s = 0.0;

  /// `filtered` extrapolated at constant velocity and yaw rate to t_s.
  RobotState filteredAt(double t_s) const;
};

struct TrackedBall {
  Vec2 position_m = Vec2::Zero();  ///< filter estimate at last_seen_s
  Vec2 velocity_mps = Vec2::Zero();
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  double last_seen_s = 0.0;

  Vec2 positionAt(double t_s) const { return position_m + (t_s - last_seen_s) * velocity_mps; }
};

struct WorldModelParams {
  TrackingFilterParams filter;
  BallFilterParams ball_filter;
  /// Detections below this confidence are dropped (reported as kLowConfidence).
  double min_confidence = 0.1;
  /// SSL robot ids are 0..15 (one pattern per id); anything else is a malformed detection.
  int max_robot_id = 15;
};

enum class RejectReason {
  kNonFiniteTime,    ///< the frame's capture time is NaN or infinite
  kOutOfOrderFrame,  ///< the frame is older than the latest one
  kNonFinite,        ///< a NaN or infinite position, heading or confidence
  kLowConfidence,    ///< confidence < min_confidence
  kBadRobotId,       ///< id outside 0..max_robot_id
  kDuplicate,        ///< the same robot twice in one frame; the more confident one is kept
};
const char* rejectReasonName(RejectReason reason);

struct RejectedObservation {
  bool is_ball = false;
  std::size_t index = 0;  ///< position in the robots (or balls) vector given to update
  RobotKey robot;         ///< meaningful when !is_ball
  RejectReason reason = RejectReason::kNonFinite;
  std::string message;  ///< one line, e.g. "robot blue 3: non-finite position (nan, 0.2)"
};

struct UpdateReport {
  /// The whole frame was ignored (non-finite or out-of-order capture time).
  bool frame_ignored = false;
  std::size_t robots_used = 0;
  bool ball_used = false;
  std::vector<RejectedObservation> rejected;
  std::vector<RobotKey> tracks_started;    ///< first seen, or seen again after being lost
  std::vector<RobotKey> tracks_restarted;  ///< jumped (teleported) and restarted
  std::vector<RobotKey> tracks_lost;       ///< coasted longer than max_coast_s; dropped

  /// Rejections other than kLowConfidence and kDuplicate, i.e. ones worth reporting as bad
  /// input.
  std::size_t badInputCount() const;
};

class WorldModel {
 public:
  /// Throws std::invalid_argument on invalid parameters (misuse).
  explicit WorldModel(const WorldModelParams& params = {});

  /// One vision frame; all detections share its capture time. Never throws for bad data:
  /// every unused observation is listed in the report with its reason.
  UpdateReport update(double capture_time_s, const std::vector<RobotObservation>& robots,
                      const std::vector<BallObservation>& balls);

  /// nullptr if never seen or lost. The pointer is valid until the next update or reset.
  const TrackedRobot* robot(const RobotKey& key) const;
  /// Live tracks, sorted by key.
  std::vector<TrackedRobot> robots() const;
  std::optional<TrackedBall> ball() const;
  /// Capture time of the latest accepted frame, s (0 before the first).
  double latestCaptureTime() const { return latest_capture_s_; }
  const WorldModelParams& params() const { return params_; }
  void reset();

 private:
  struct Track {
    KalmanTrack filter;
    TrackedRobot tracked;
  };
  bool live(double last_seen_s, double max_coast_s) const;
  /// The most confident valid detection of each robot (index into `robots`); reports the rest.
  std::map<RobotKey, std::size_t> chooseRobots(const std::vector<RobotObservation>& robots,
                                               UpdateReport& report) const;
  /// Which balls are valid and confident enough; reports the rest.
  std::vector<bool> usableBalls(const std::vector<BallObservation>& balls,
                                UpdateReport& report) const;
  void dropLostTracks(UpdateReport& report);
  void updateRobot(double t_s, const RobotObservation& observation, UpdateReport& report);
  void updateBall(double t_s, const std::vector<BallObservation>& balls,
                  const std::vector<bool>& usable, UpdateReport& report);

  WorldModelParams params_;
  std::map<RobotKey, Track> tracks_;
  KalmanTrack ball_filter_;
  double latest_capture_s_ = 0.0;
  bool has_frame_ = false;
};

}  // namespace navbench::planner
