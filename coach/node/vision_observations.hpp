#pragma once
// The coach's robot observations from VISION, for runs without SIM_TRUTH (an external
// simulator, --tick vision): each robot's latest detection, and its velocity as the
// displacement over the detections of the last window_s. Settling and arrival need only a
// position good to centimetres and a speed good to a few cm/s; the displacement over
// 0.2 s of 2 mm noise is good to about 0.015 m/s.

#include <cstdint>
#include <deque>
#include <map>
#include <vector>

#include "navbench/coach/coach.hpp"
#include "nbmsg/vision_frame_t.hpp"

namespace navbench::coachnode {

struct VisionObservationsConfig {
  double window_s = 0.2;  // velocity over the detections of this last stretch of time
  double forget_s = 0.5;  // a robot not detected for this long is not observed
};

class VisionObservations {
 public:
  explicit VisionObservations(VisionObservationsConfig config = {}) : config_(config) {}

  /// One checked VISION frame (node::checkVision); at the frame's capture time. A robot
  /// listed twice keeps its first detection; a frame older than a robot's last detection
  /// leaves that robot as it is.
  void add(const nbmsg::vision_frame_t& frame);

  /// The robots detected within forget_s before `utime` (us of sim time).
  std::vector<coach::RobotObservation> at(std::int64_t utime) const;

 private:
  struct Sample {
    double t_s;
    Vec2 position_m;
  };
  VisionObservationsConfig config_;
  std::map<RobotKey, std::deque<Sample>> seen_;
};

}  // namespace navbench::coachnode
