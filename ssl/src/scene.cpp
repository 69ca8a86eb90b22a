#include "navbench/ssl/scene.hpp"

namespace navbench::ssl {

void Scene::update(const VisionFrame& frame) {
  seen_ = true;
  utime_ = frame.capture_utime;
  frame_number_ = frame.frame_number;
  for (const RobotSighting& robot : frame.robots) {
    robots_[RobotKey{robot.team, robot.id}] = Entry{frame.capture_utime, robot};
  }
  for (auto it = robots_.begin(); it != robots_.end();) {
    it = utime_ - it->second.utime > memory_us_ ? robots_.erase(it) : std::next(it);
  }
  ball_.reset();
  for (const BallSighting& ball : frame.balls) {
    if (!ball_ || ball.confidence > ball_->confidence) ball_ = ball;
  }
}

const RobotSighting* Scene::robot(const RobotKey& key) const {
  const auto it = robots_.find(key);
  return it == robots_.end() ? nullptr : &it->second.sighting;
}

std::map<RobotKey, RobotSighting> Scene::robots() const {
  std::map<RobotKey, RobotSighting> out;
  for (const auto& [key, entry] : robots_) out.emplace(key, entry.sighting);
  return out;
}

}  // namespace navbench::ssl
