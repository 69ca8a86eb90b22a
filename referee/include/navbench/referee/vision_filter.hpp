#pragma once
// The referee's own tracker for VISION input: the common constant-velocity Kalman track
// (navbench/common/kalman.hpp) per robot, as a real autoref estimates velocities from
// noisy, dropped, delayed detections. See docs/referee.md, "Truth and vision input".

#include <map>
#include <optional>
#include <vector>

#include "navbench/common/kalman.hpp"
#include "navbench/common/params.hpp"
#include "navbench/common/types.hpp"
#include "navbench/referee/frame.hpp"

namespace navbench::referee {

// Each field's unit, range and reason are in declare() (docs/parameters.md).
struct VisionFilterConfig {
  double measurement_sigma_m = 0.002;
  double acceleration_sigma_mps2 = 10.0;
  double initial_velocity_sigma_mps = 3.0;
  double max_coast_s = 0.1;

  template <class V>
  void declare(V& v) {
    v.number("measurement_sigma_m", measurement_sigma_m, "m", params::above(0.0),
             "standard deviation of a detected position: SSL-Vision-like noise is ~1.3 mm, a "
             "little more keeps the filter honest about quantisation and interpolation");
    v.number("acceleration_sigma_mps2", acceleration_sigma_mps2, "m/s^2", params::above(0.0),
             "white-noise acceleration of the motion model: robots accelerate at ~3 m/s^2, "
             "but a crash stops them within a frame, and 10 lets the estimate follow in ~3 "
             "frames");
    v.number("initial_velocity_sigma_mps", initial_velocity_sigma_mps, "m/s", params::above(0.0),
             "velocity uncertainty of a newly seen robot (anything up to vmax)");
    v.number("max_coast_s", max_coast_s, "s", params::above(0.0),
             "a tracked robot missing from frames is predicted this long, then forgotten");
  }
};

struct VisionDetection {
  RobotKey key;
  // field frame, m
  Vec2 position_m = Vec2::Zero();
};

struct FilteredFrame {
  // false when the whole frame was rejected (non-finite or earlier capture time)
  bool accepted = false;
  // the tracked robots at the capture time, with filtered positions and velocities
  RefereeFrame frame;
  std::vector<Rejection> rejections;
};

class VisionFilter {
 public:
  // Throws params::Error (a std::invalid_argument) naming a field out of its range.
  explicit VisionFilter(VisionFilterConfig config = {});

  // One vision frame, in capture-time order. Detections with a negative id or a
  // non-finite position, and repeats of a key within the frame, are rejected; the frame
  // is rejected whole if its time is not finite or earlier than the previous frame's.
  FilteredFrame update(double capture_time_s, const std::vector<VisionDetection>& detections,
                       const std::optional<Vec2>& ball_position_m = std::nullopt);

  void reset();
  std::size_t trackCount() const { return tracks_.size(); }

 private:
  VisionFilterConfig config_;
  // The common Kalman track, configured from config_: piecewise-constant acceleration, no
  // heading, no jump gate (a crash is a stop the referee must see, not a restart).
  KalmanTrackParams track_params_;
  std::map<RobotKey, KalmanTrack> tracks_;
  std::optional<double> last_time_s_;
};

}  // namespace navbench::referee
