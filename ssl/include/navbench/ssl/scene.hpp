#pragma once
// What the gateway last saw of the field, from navbench's own vision frames: which robots
// are on it (for "unknown robot" answers), their last pose (for a field-frame rotation, a
// partial teleport, dribbler contact) and the ball.

#include <cstdint>
#include <map>
#include <optional>

#include "navbench/ssl/types.hpp"

namespace navbench::ssl {

class Scene {
 public:
  /// A robot counts as on the field while it was seen within `memory_s` of sim time before
  /// the latest frame (vision may miss a robot for a frame or two).
  explicit Scene(double memory_s = 1.0) : memory_us_(secondsToUtime(memory_s)) {}

  void update(const VisionFrame& frame);

  bool seen() const { return seen_; }
  std::int64_t utime() const { return utime_; }
  std::int64_t frameNumber() const { return frame_number_; }

  /// The robot's latest sighting, or nullptr when it is not on the field.
  const RobotSighting* robot(const RobotKey& key) const;
  /// The latest frame's most confident ball, or nullptr.
  const BallSighting* ball() const { return ball_ ? &*ball_ : nullptr; }
  /// Every robot on the field, by key.
  std::map<RobotKey, RobotSighting> robots() const;

 private:
  struct Entry {
    std::int64_t utime;
    RobotSighting sighting;
  };
  std::int64_t memory_us_;
  bool seen_ = false;
  std::int64_t utime_ = 0;
  std::int64_t frame_number_ = 0;
  std::map<RobotKey, Entry> robots_;
  std::optional<BallSighting> ball_;
};

}  // namespace navbench::ssl
