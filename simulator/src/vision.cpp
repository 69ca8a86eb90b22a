#include "navbench/sim/vision.hpp"

#include <algorithm>
#include <cmath>

namespace navbench::sim {

namespace {

// Frame times are computed as frame / rate; a capture time this close to a stored frame
// is that frame, so a latency of whole frames returns the stored state untouched.
constexpr double kTimeEpsilonS = 1e-9;

RobotState interpolate(const RobotState& a, const RobotState& b, double u) {
  RobotState out = a;
  out.position_m = a.position_m + u * (b.position_m - a.position_m);
  out.theta_rad = wrapAngle(a.theta_rad + u * wrapAngle(b.theta_rad - a.theta_rad));
  return out;
}

// The world between two recorded frames at fraction u of the way from a to b. A robot
// present in only one of them is shown as in the nearer frame.
std::vector<RobotState> interpolateRobots(const WorldState& a, const WorldState& b, double u) {
  std::vector<RobotState> out;
  out.reserve(std::max(a.robots.size(), b.robots.size()));
  auto ia = a.robots.begin();
  auto ib = b.robots.begin();
  while (ia != a.robots.end() || ib != b.robots.end()) {
    if (ib == b.robots.end() || (ia != a.robots.end() && ia->robot < ib->robot)) {
      if (u < 0.5) out.push_back(*ia);
      ++ia;
    } else if (ia == a.robots.end() || ib->robot < ia->robot) {
      if (u >= 0.5) out.push_back(*ib);
      ++ib;
    } else {
      out.push_back(interpolate(*ia, *ib, u));
      ++ia;
      ++ib;
    }
  }
  return out;
}

}  // namespace

VisionModel::VisionModel(const RealismConfig& realism, std::uint64_t seed) : rng_(seed) {
  setRealism(realism);
}

void VisionModel::setRealism(const RealismConfig& realism) {
  params::check(realism, "RealismConfig");  // the declared ranges and validate()
  realism_ = realism;
}

const RealismConfig& VisionModel::realism() const { return realism_; }

void VisionModel::clearHistory() { history_.clear(); }

std::optional<VisionFrame> VisionModel::observe(const WorldState& truth) {
  // Time running backwards means a new run: what was recorded no longer applies.
  if (!history_.empty() && truth.time_s < history_.back().time_s) history_.clear();
  history_.push_back(truth);

  const double capture_s = truth.time_s - realism_.latency_s;
  // Keep only the newest state at or before the capture time, and everything after it.
  while (history_.size() >= 2 && history_[1].time_s <= capture_s + kTimeEpsilonS) {
    history_.pop_front();
  }
  const WorldState& a = history_.front();
  if (a.time_s > capture_s + kTimeEpsilonS) return std::nullopt;
  const WorldState& b = history_.size() >= 2 ? history_[1] : a;
  double u = 0.0;
  if (b.time_s > a.time_s && capture_s - a.time_s > kTimeEpsilonS) {
    u = std::clamp((capture_s - a.time_s) / (b.time_s - a.time_s), 0.0, 1.0);
  }

  VisionFrame frame;
  frame.frame_number = next_frame_number_++;
  frame.sent_time_s = truth.time_s;
  frame.stamped_capture_time_s = truth.time_s - realism_.processing_s;
  frame.true_capture_time_s = capture_s;

  // Every object draws the same numbers whether or not it is dropped, so one object's
  // dropout never shifts the noise of the others.
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const std::vector<RobotState> robots = interpolateRobots(a, b, u);
  frame.robots.reserve(robots.size());
  for (const RobotState& r : robots) {
    const bool missing = uniform(rng_) < realism_.robot_missing_probability;
    const double nx = gauss(rng_);
    const double ny = gauss(rng_);
    const double na = gauss(rng_);
    if (missing) continue;
    RobotDetection d;
    d.robot = r.robot;
    d.position_m = r.position_m + realism_.robot_position_sigma_m * Vec2(nx, ny);
    d.theta_rad = wrapAngle(r.theta_rad + realism_.robot_angle_sigma_rad * na);
    frame.robots.push_back(d);
  }

  const bool ball_missing = uniform(rng_) < realism_.ball_missing_probability;
  const double bx = gauss(rng_);
  const double by = gauss(rng_);
  if (!ball_missing) {
    BallDetection d;
    d.position_m = a.ball.position_m + u * (b.ball.position_m - a.ball.position_m);
    d.position_m.x() += realism_.ball_position_sigma_m * bx;
    d.position_m.y() += realism_.ball_position_sigma_m * by;
    frame.balls.push_back(d);
  }
  return frame;
}

}  // namespace navbench::sim
