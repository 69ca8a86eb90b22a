#pragma once
// SSL-Vision-like sensor: noisy, delayed detections with dropouts, seeded.

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "navbench/sim/config.hpp"
#include "navbench/sim/world.hpp"

namespace navbench::sim {

struct RobotDetection {
  RobotKey robot;
  Vec2 position_m = Vec2::Zero();
  double theta_rad = 0.0;
  double confidence = 1.0;
};

struct BallDetection {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double confidence = 1.0;
};

struct VisionFrame {
  std::int64_t frame_number = 0;
  // sim time the frame is published, s
  double sent_time_s = 0.0;
  // what the frame claims: sent_time_s - processing_s
  double stamped_capture_time_s = 0.0;
  // when the shown state really was, sent_time_s - latency_s (not on the bus)
  double true_capture_time_s = 0.0;
  std::vector<RobotDetection> robots;
  std::vector<BallDetection> balls;
};

class VisionModel {
 public:
  VisionModel(const RealismConfig& realism, std::uint64_t seed);

  void setRealism(const RealismConfig& realism);
  const RealismConfig& realism() const;

  // Feed every frame's true state, in time order. Returns the frame to publish now:
  // the world as it was latency_s ago (linearly interpolated between recorded states),
  // with noise and dropouts. Empty until latency_s of history exists.
  std::optional<VisionFrame> observe(const WorldState& truth);

  // Forget history (after a world reset / teleport).
  void clearHistory();

 private:
  RealismConfig realism_;
  std::mt19937_64 rng_;
  std::deque<WorldState> history_;
  std::int64_t next_frame_number_ = 0;
};

}  // namespace navbench::sim
